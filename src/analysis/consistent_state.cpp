#include "consistent_state.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "evaluation_error.hpp"

namespace gravelsim {
namespace {

using SparseLu = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;

// C[rows, cols] as a square sparse matrix.
Eigen::SparseMatrix<double> submatrix(const LinearDae& dae, const std::vector<int>& rows, const std::vector<int>& cols) {
    std::vector<int> row_slot(dae.size(), -1);
    for (std::size_t k = 0; k < rows.size(); ++k) row_slot[static_cast<std::size_t>(rows[k])] = static_cast<int>(k);
    std::vector<Eigen::Triplet<double>> triplets;
    const auto& starts = dae.column_starts();
    const auto& row_index = dae.row_indices();
    const auto& c = dae.c_values();
    for (std::size_t k = 0; k < cols.size(); ++k) {
        const auto j = static_cast<std::size_t>(cols[k]);
        for (int s = starts[j]; s < starts[j + 1]; ++s) {
            int r = row_slot[static_cast<std::size_t>(row_index[static_cast<std::size_t>(s)])];
            if (r >= 0 && c[static_cast<std::size_t>(s)] != 0.0) triplets.emplace_back(r, static_cast<int>(k), c[static_cast<std::size_t>(s)]);
        }
    }
    const auto n = static_cast<Eigen::Index>(rows.size());
    Eigen::SparseMatrix<double> m(n, n);
    m.setFromTriplets(triplets.begin(), triplets.end());
    m.makeCompressed();
    return m;
}

void factorise(SparseLu& lu, const Eigen::SparseMatrix<double>& m, const char* what) {
    if (m.rows() == 0) return;
    lu.compute(m);
    if (lu.info() != Eigen::Success)
        throw SimulationError(fmt::format("the transient analysis could not factorise {} ({}x{})", what, m.rows(), m.cols()));
}

// A particular solution u of C u = r on the pivot block of C (zero off its
// pivot columns); r must lie in C's range.
class PivotSolve {
public:
    PivotSolve(const LinearDae& dae, const RankStructure& c) : rows_(c.pivot_rows), cols_(c.pivot_cols) {
        base_ = submatrix(dae, rows_, cols_);
        factorise(lu_, base_, "the capacitance/inductance block");
        rhs_.resize(static_cast<Eigen::Index>(rows_.size()));
        row_slot_.assign(dae.size(), -1);
        col_slot_.assign(dae.size(), -1);
        for (std::size_t k = 0; k < rows_.size(); ++k) row_slot_[static_cast<std::size_t>(rows_[k])] = static_cast<int>(k);
        for (std::size_t k = 0; k < cols_.size(); ++k) col_slot_[static_cast<std::size_t>(cols_[k])] = static_cast<int>(k);
    }
    // The block's position of (row, col), or (-1, -1) outside it.
    [[nodiscard]] std::pair<int, int> slot(int row, int col) const {
        const int r = row_slot_[static_cast<std::size_t>(row)], c = col_slot_[static_cast<std::size_t>(col)];
        return r >= 0 && c >= 0 ? std::pair{r, c} : std::pair{-1, -1};
    }
    // The block with `extra` added (the capacitances of nonlinear charges at a state), factorised.
    void refactor(const std::vector<Eigen::Triplet<double>>& extra) {
        if (rows_.empty()) return;
        Eigen::SparseMatrix<double> add(base_.rows(), base_.cols());
        add.setFromTriplets(extra.begin(), extra.end());
        Eigen::SparseMatrix<double> m = base_ + add;
        m.makeCompressed();
        factorise(lu_, m, "the capacitance/inductance block");
    }
    void solve(std::span<const double> r, std::span<double> u) {
        std::fill(u.begin(), u.end(), 0.0);
        if (rows_.empty()) return;
        for (std::size_t k = 0; k < rows_.size(); ++k) rhs_[static_cast<Eigen::Index>(k)] = r[static_cast<std::size_t>(rows_[k])];
        Eigen::VectorXd x = lu_.solve(rhs_);
        for (std::size_t k = 0; k < cols_.size(); ++k) u[static_cast<std::size_t>(cols_[k])] = x[static_cast<Eigen::Index>(k)];
    }

private:
    std::vector<int> rows_, cols_;
    std::vector<int> row_slot_, col_slot_;
    Eigen::SparseMatrix<double> base_;
    SparseLu lu_;
    Eigen::VectorXd rhs_;
};

// Newton on the nonlinear algebraic equations: at most this many iterates,
// converged once an update is below `newton_relative` of every unknown it
// moves, or once the equations hold to `newton_rounding` of their terms.
constexpr int max_newton_iterations = 60;
constexpr double newton_relative = 1e-11;
constexpr double newton_absolute = 1e-300;
constexpr double newton_rounding = 1e-13;
// Updates within this many floors that have not shrunk for this many
// iterations are converged as far as the rounding lets them.
constexpr double newton_stall_factor = 1e4;
constexpr int newton_stall_iterations = 3;

// A nonlinear network's consistent state and rates, solved each from the
// other: at most this many rounds, done once no rate moves by more than
// `rate_settled` of itself.
constexpr int max_rate_rounds = 8;
constexpr double rate_settled = 1e-10;

// The nonlinear algebraic block is factorised densely up to this size.
constexpr std::size_t dense_block_limit = 40;

// r = f - G z over every row.
void residual_of(const LinearDae& dae, std::span<const double> f, std::span<const double> z, std::span<double> r) {
    const auto& starts = dae.row_starts();
    const auto& columns = dae.row_columns();
    const auto& g = dae.row_g();
    for (std::size_t i = 0; i < dae.size(); ++i) {
        double v = f[i];
        for (int k = starts[i]; k < starts[i + 1]; ++k)
            v -= g[static_cast<std::size_t>(k)] * z[static_cast<std::size_t>(columns[static_cast<std::size_t>(k)])];
        r[i] = v;
    }
}

}  // namespace

struct ConsistentState::Factorised {
    SparseLu m;
    // Where the increment's Jacobian reaches M = W^T (G + dDelta/dz) V:
    // per increment entry, the (l, q) entries of M it adds to and the
    // factor w_l[row] v_q[col]; M's own entries; M(z) factorised.
    std::vector<std::vector<std::tuple<int, int, double>>> m_images;
    std::vector<Eigen::Triplet<double>> m_entries;
    SparseLu m_linearised;
    // Small blocks factorise faster densely than through SparseLU's bookkeeping.
    Eigen::PartialPivLU<Eigen::MatrixXd> m_dense;
    bool m_analysed = false;
    bool m_varies = false;
    std::vector<double> m_factored_at, c_factored_at;  // the increment's Jacobian M and C were factorised at
    // Per increment entry, its place in C's pivot block (rates only), or (-1, -1).
    std::vector<std::pair<int, int>> c_images;
    bool c_varies = false;
    std::unique_ptr<PivotSolve> rates;
    std::unique_ptr<PivotSolve> original_c;  // C of the MNA equations, for charges and impulses
    SparseLu original_m;                     // M of the MNA equations on its pivot block
    std::vector<int> original_m_rows, original_m_cols;
};

ConsistentState::ConsistentState(const MnaSystem& system, const TransientForm& form, EquationIncrement* increment)
    : system_(system), form_(form), increment_(increment), sources_(system, form), w_(form.structure().w()),
      v_(form.structure().v()), factorised_(std::make_unique<Factorised>()), f_(form.size(), 0.0) {
    const DaeStructure& s = form.structure();
    Eigen::SparseMatrix<double> m = s.m;
    m.makeCompressed();
    factorise(factorised_->m, m, "the algebraic equations");
    factorised_->rates = std::make_unique<PivotSolve>(form.dae(), s.c);
    b_.resize(static_cast<Eigen::Index>(w_.size()));
    if (increment_ != nullptr) {
        map_increment();
        const std::size_t n = form.size();
        newton_ = std::make_unique<Newton>(Newton{.rhs = std::vector<double>(n), .before = std::vector<double>(n),
                                                  .scale = std::vector<double>(n), .at_rest = std::vector<double>(n, 0.0)});
    }

    // The impulse responses of the original network, one per hidden constraint.
    const DaeStructure& o = form.original_structure();
    const LinearDae& dae0 = form.base();
    const std::size_t n0 = system.size();
    factorised_->original_c = std::make_unique<PivotSolve>(dae0, o.c);
    if (form.hidden().empty()) return;
    {
        // The pivot block of the original M, for project_original.
        auto& rows_m = factorised_->original_m_rows;
        auto& cols_m = factorised_->original_m_cols;
        rows_m = o.m_rank.pivot_rows;
        cols_m = o.m_rank.pivot_cols;
        std::vector<int> row_slot(static_cast<std::size_t>(o.m.rows()), -1), col_slot(static_cast<std::size_t>(o.m.cols()), -1);
        for (std::size_t k = 0; k < rows_m.size(); ++k) row_slot[static_cast<std::size_t>(rows_m[k])] = static_cast<int>(k);
        for (std::size_t k = 0; k < cols_m.size(); ++k) col_slot[static_cast<std::size_t>(cols_m[k])] = static_cast<int>(k);
        std::vector<Eigen::Triplet<double>> triplets;
        for (Eigen::Index k = 0; k < o.m.outerSize(); ++k)
            for (Eigen::SparseMatrix<double>::InnerIterator it(o.m, k); it; ++it) {
                int r = row_slot[static_cast<std::size_t>(it.row())], c = col_slot[static_cast<std::size_t>(it.col())];
                if (r >= 0 && c >= 0) triplets.emplace_back(r, c, it.value());
            }
        const auto size = static_cast<Eigen::Index>(rows_m.size());
        Eigen::SparseMatrix<double> block(size, size);
        block.setFromTriplets(triplets.begin(), triplets.end());
        block.makeCompressed();
        factorise(factorised_->original_m, block, "the network's algebraic equations");
    }
    PivotSolve& c0 = *factorised_->original_c;
    std::vector<double> rhs(n0), u(n0);
    const auto& starts = dae0.column_starts();
    const auto& rows = dae0.row_indices();
    const auto& g = dae0.g_values();
    for (const SparseVec& y : o.m_rank.right_null) {
        std::fill(rhs.begin(), rhs.end(), 0.0);
        for (const auto& [q, yq] : y) {
            for (const auto& [j, vj] : o.v()[static_cast<std::size_t>(q)]) {
                for (int k = starts[static_cast<std::size_t>(j)]; k < starts[static_cast<std::size_t>(j) + 1]; ++k)
                    rhs[static_cast<std::size_t>(rows[static_cast<std::size_t>(k)])] -= g[static_cast<std::size_t>(k)] * yq * vj;
            }
        }
        c0.solve(rhs, u);
        impulse_response_.emplace_back(Eigen::Map<Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(n0)));
    }
    const auto& hidden = form.hidden();
    Eigen::MatrixXd s_matrix(static_cast<Eigen::Index>(hidden.size()), static_cast<Eigen::Index>(impulse_response_.size()));
    for (std::size_t p = 0; p < hidden.size(); ++p)
        for (std::size_t q = 0; q < impulse_response_.size(); ++q) {
            double sum = 0.0;
            for (const auto& [j, h] : hidden[p].row) sum += h * impulse_response_[q][j];
            s_matrix(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(q)) = sum;
        }
    impulse_lu_.compute(s_matrix);
    if (!impulse_lu_.isInvertible()) impulse_response_.clear();  // no impulse restores them: project only
}

ConsistentState::~ConsistentState() = default;

void ConsistentState::map_increment() {
    Factorised& f = *factorised_;
    const std::size_t n = form_.size();
    std::vector<std::vector<std::pair<int, double>>> w_of_row(n), v_of_col(n);
    for (std::size_t l = 0; l < w_.size(); ++l)
        for (const auto& [i, wi] : w_[l]) w_of_row[static_cast<std::size_t>(i)].emplace_back(static_cast<int>(l), wi);
    for (std::size_t q = 0; q < v_.size(); ++q)
        for (const auto& [j, vj] : v_[q]) v_of_col[static_cast<std::size_t>(j)].emplace_back(static_cast<int>(q), vj);
    const auto& entries = increment_->entries();
    f.m_images.assign(entries.size(), {});
    f.c_images.assign(entries.size(), {-1, -1});
    for (std::size_t e = 0; e < entries.size(); ++e) {
        const auto& entry = entries[e];
        if (entry.rate) {
            f.c_images[e] = f.rates->slot(entry.row, entry.col);
            f.c_varies = f.c_varies || f.c_images[e].first >= 0;
            continue;
        }
        for (const auto& [l, wl] : w_of_row[static_cast<std::size_t>(entry.row)])
            for (const auto& [q, vq] : v_of_col[static_cast<std::size_t>(entry.col)]) f.m_images[e].emplace_back(l, q, wl * vq);
        f.m_varies = f.m_varies || !f.m_images[e].empty();
    }
    const DaeStructure& s = form_.structure();
    for (Eigen::Index k = 0; k < s.m.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(s.m, k); it; ++it)
            f.m_entries.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
}

void ConsistentState::refactor_linearised() {
    Factorised& f = *factorised_;
    const auto values = increment_->values();
    if (f.m_varies && !std::equal(values.begin(), values.end(), f.m_factored_at.begin(), f.m_factored_at.end())) {
        // The same increment as last time (a law that is linear where it
        // is, a tyre off the ground) leaves M's factors as they are.
        f.m_factored_at.clear();
        std::vector<Eigen::Triplet<double>> triplets = f.m_entries;
        for (std::size_t e = 0; e < f.m_images.size(); ++e)
            for (const auto& [l, q, factor] : f.m_images[e]) triplets.emplace_back(l, q, factor * values[e]);
        const auto k = static_cast<Eigen::Index>(w_.size());
        if (w_.size() <= dense_block_limit) {
            Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(k, k);
            for (const auto& e : triplets) dense(e.row(), e.col()) += e.value();
            f.m_dense.compute(dense);
            const double pivot = f.m_dense.matrixLU().diagonal().cwiseAbs().minCoeff();
            if (!(pivot > 0.0) || !std::isfinite(pivot))
                throw RecoverableEvaluationError("the algebraic equations are singular at this state");
        } else {
            Eigen::SparseMatrix<double> m(k, static_cast<Eigen::Index>(v_.size()));
            m.setFromTriplets(triplets.begin(), triplets.end());
            m.makeCompressed();
            if (!f.m_analysed) {
                f.m_linearised.analyzePattern(m);
                f.m_analysed = true;
            }
            f.m_linearised.factorize(m);
            if (f.m_linearised.info() != Eigen::Success)
                throw RecoverableEvaluationError("the algebraic equations are singular at this state");
        }
        f.m_factored_at.assign(values.begin(), values.end());
    }
    if (f.c_varies && !std::equal(values.begin(), values.end(), f.c_factored_at.begin(), f.c_factored_at.end())) {
        f.c_factored_at.clear();
        std::vector<Eigen::Triplet<double>> extra;
        for (std::size_t e = 0; e < f.c_images.size(); ++e)
            if (f.c_images[e].first >= 0) extra.emplace_back(f.c_images[e].first, f.c_images[e].second, values[e]);
        f.rates->refactor(extra);
        f.c_factored_at.assign(values.begin(), values.end());
    }
}

void ConsistentState::subtract_increment_product(std::span<const double> values, std::span<double> rhs) const {
    const auto& entries = increment_->entries();
    const auto jacobian = increment_->values();
    for (std::size_t e = 0; e < entries.size(); ++e)
        if (!entries[e].rate) rhs[static_cast<std::size_t>(entries[e].row)] -= jacobian[e] * values[static_cast<std::size_t>(entries[e].col)];
}

bool ConsistentState::holds_to_rounding(std::span<const double> rhs, std::span<const double> magnitude,
                                        std::span<const double> z) const {
    const LinearDae& dae = form_.dae();
    const auto& starts = dae.row_starts();
    const auto& columns = dae.row_columns();
    const auto& g = dae.row_g();
    for (const SparseVec& w : w_) {
        double sum = 0.0, size = 0.0;
        for (const auto& [i, wi] : w) {
            const auto row = static_cast<std::size_t>(i);
            double r = rhs[row], terms = std::abs(f_[row]) + magnitude[row];
            for (int k = starts[row]; k < starts[row + 1]; ++k) {
                const double term = g[static_cast<std::size_t>(k)] * z[static_cast<std::size_t>(columns[static_cast<std::size_t>(k)])];
                r -= term;
                terms += std::abs(term);
            }
            sum += wi * r;
            size += std::abs(wi) * terms;
        }
        if (!(std::abs(sum) <= newton_rounding * size)) return false;
    }
    return true;
}

bool ConsistentState::newton_project(double t, std::span<double> z, std::span<const double> zdot) {
    const std::size_t n = form_.size();
    // The workspace lives with the object: projections run at every output row and root.
    Newton& w = *newton_;
    std::vector<double>& rhs = w.rhs;
    std::vector<double>& before = w.before;
    const std::span<const double> rates = zdot.empty() ? std::span<const double>(w.at_rest) : zdot;
    // An unknown converges to the rounding of the values it took on the way.
    std::vector<double>& scale = w.scale;
    for (std::size_t i = 0; i < n; ++i) scale[i] = std::abs(z[i]);
    double last_worst = std::numeric_limits<double>::infinity();
    int stalled = 0;
    for (int iteration = 0; iteration < max_newton_iterations; ++iteration) {
        increment_->evaluate(t, z, rates, factorised_->m_varies);
        const auto delta = increment_->delta();
        for (std::size_t i = 0; i < n; ++i) rhs[i] = f_[i] - delta[i];
        // The equations hold as well as their terms' rounding lets them: a
        // force that is the small difference of kilonewtons (a tyre off the
        // ground) moves at random below that, and no update is smaller.
        const bool holds = iteration > 0 && holds_to_rounding(rhs, increment_->magnitude(), z);
        if (factorised_->m_varies) refactor_linearised();
        std::copy(z.begin(), z.end(), before.begin());
        correct(rhs, z, factorised_->m_varies);
        increment_->limit(before, z);
        bool converged = true, within_stall = true;
        double worst = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite(z[i])) return false;
            scale[i] = std::max(scale[i], std::abs(z[i]));
            const double floor = newton_floor_.empty() ? newton_absolute : newton_floor_[i];
            const double step = std::abs(z[i] - before[i]);
            const double allowed = newton_relative * scale[i] + floor;
            if (step > allowed) converged = false;
            if (step > newton_stall_factor * allowed) within_stall = false;
            worst = std::max(worst, step / allowed);
        }
        // Where the increment does not reach M, the algebraic unknowns it
        // is solved for do not change the increment: one update is exact.
        if (converged || holds || !factorised_->m_varies) return true;
        // Updates a little above the floor that stop shrinking are the
        // rounding of an ill-conditioned block (three source currents of a
        // floating bridge, each 1e-15 A off their sum's rounding).
        stalled = worst >= 0.5 * last_worst ? stalled + 1 : 0;
        last_worst = worst;
        if (within_stall && stalled >= newton_stall_iterations) return true;
    }
    return false;
}


void ConsistentState::correct(std::span<const double> rhs, std::span<double> values, bool linearised) {
    if (w_.empty()) return;
    const LinearDae& dae = form_.dae();
    const auto& starts = dae.row_starts();
    const auto& columns = dae.row_columns();
    const auto& g = dae.row_g();
    for (std::size_t l = 0; l < w_.size(); ++l) {
        double sum = 0.0;
        for (const auto& [i, wi] : w_[l]) {
            double r = rhs[static_cast<std::size_t>(i)];
            for (int k = starts[static_cast<std::size_t>(i)]; k < starts[static_cast<std::size_t>(i) + 1]; ++k)
                r -= g[static_cast<std::size_t>(k)] * values[static_cast<std::size_t>(columns[static_cast<std::size_t>(k)])];
            sum += wi * r;
        }
        b_[static_cast<Eigen::Index>(l)] = sum;
    }
    Eigen::VectorXd c;
    if (!linearised || !factorised_->m_varies) c = factorised_->m.solve(b_);
    else if (w_.size() <= dense_block_limit) c = factorised_->m_dense.solve(b_);
    else c = factorised_->m_linearised.solve(b_);
    for (std::size_t q = 0; q < v_.size(); ++q)
        for (const auto& [j, vj] : v_[q]) values[static_cast<std::size_t>(j)] += vj * c[static_cast<Eigen::Index>(q)];
}

std::vector<bool> ConsistentState::projected_unknowns() const {
    std::vector<bool> moved(form_.size(), false);
    for (const auto& column : v_)
        for (const auto& [j, vj] : column) moved[static_cast<std::size_t>(j)] = true;
    return moved;
}

std::vector<std::vector<std::pair<int, double>>> ConsistentState::influence(std::size_t max_entries) const {
    const std::size_t n = form_.size();
    const std::size_t k = w_.size();
    if (k == 0 || k * n > max_entries) return {};
    // X = M^{-1} W^T G, column by column of W^T G.
    const LinearDae& dae = form_.dae();
    Eigen::MatrixXd wg = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(n));
    const auto& starts = dae.row_starts();
    const auto& columns = dae.row_columns();
    const auto& g = dae.row_g();
    for (std::size_t l = 0; l < k; ++l)
        for (const auto& [i, wi] : w_[l])
            for (int s = starts[static_cast<std::size_t>(i)]; s < starts[static_cast<std::size_t>(i) + 1]; ++s)
                wg(static_cast<Eigen::Index>(l), columns[static_cast<std::size_t>(s)]) += wi * g[static_cast<std::size_t>(s)];
    Eigen::MatrixXd x = factorised_->m.solve(wg);
    // Pi_ij = delta_ij - sum_q V_q[i] X_qj, for the rows i that V touches.
    std::vector<std::vector<std::pair<int, double>>> out(n);
    std::vector<std::pair<int, std::vector<std::pair<int, double>>>> rows;  // i -> (q, V_q[i])
    std::vector<std::vector<std::pair<int, double>>> by_row(n);
    for (std::size_t q = 0; q < v_.size(); ++q)
        for (const auto& [i, vi] : v_[q]) by_row[static_cast<std::size_t>(i)].emplace_back(static_cast<int>(q), vi);
    for (std::size_t i = 0; i < n; ++i) {
        if (by_row[i].empty()) continue;
        for (std::size_t j = 0; j < n; ++j) {
            double pi = i == j ? 1.0 : 0.0;
            for (const auto& [q, vi] : by_row[i]) pi -= vi * x(q, static_cast<Eigen::Index>(j));
            if (i != j && std::abs(pi) > 1e-14) out[j].emplace_back(static_cast<int>(i), std::abs(pi));
        }
    }
    return out;
}

bool ConsistentState::second_rates(double t, const DelayedSignals* history, std::span<const double> z,
                                   std::span<const double> zdot, std::span<double> zddot) {
    try {
        sources_.evaluate(t, history, 1, f_);
        std::vector<double> r(zdot.size());
        residual_of(form_.dae(), f_, zdot, r);
        if (increment_ != nullptr) {
            // The equations linearised at z (their second derivatives left out: a first step's estimate).
            std::vector<double> rate(zdot.size());
            increment_->rate(t, z, rate);
            for (std::size_t i = 0; i < r.size(); ++i) r[i] -= rate[i];
            increment_->evaluate(t, z, zdot, true);
            subtract_increment_product(zdot, r);
            refactor_linearised();
        }
        factorised_->rates->solve(r, zddot);
        if (!w_.empty()) {
            sources_.evaluate(t, history, 2, f_);
            if (increment_ != nullptr) subtract_increment_product(zddot, f_);
            correct(f_, zddot, increment_ != nullptr);
        }
        return true;
    } catch (const std::domain_error&) {
        return false;
    } catch (const RecoverableEvaluationError&) {
        return false;
    }
}

bool ConsistentState::project(double t, const DelayedSignals* history, std::span<double> z,
                              std::span<const double> zdot) {
    if (w_.empty()) return true;
    sources_.evaluate(t, history, 0, f_);
    if (increment_ == nullptr) {
        correct(f_, z);
        return true;
    }
    try {
        return newton_project(t, z, zdot);
    } catch (const RecoverableEvaluationError&) {
        return false;
    }
}

void ConsistentState::project_rates(double t, const DelayedSignals* history, std::span<const double> z,
                                    std::span<double> zdot) {
    if (w_.empty()) return;
    sources_.evaluate(t, history, 1, f_);
    if (increment_ == nullptr) {
        correct(f_, zdot);
        return;
    }
    std::vector<double>& rate = newton_->rhs;
    increment_->rate(t, z, rate);
    for (std::size_t i = 0; i < rate.size(); ++i) f_[i] -= rate[i];
    increment_->evaluate(t, z, zdot, true);
    refactor_linearised();
    subtract_increment_product(zdot, f_);
    correct(f_, zdot, true);
}

// What the laws add to the MNA rows at x beyond their linearisation: a
// constraint through a law is violated by the law, not by its tangent
// (a capacitor across a B source would otherwise jump at every corner
// away from the linearisation point). Empty on a linear network, and
// where the form's rows are sums of the MNA rows or a law cannot be read.
std::span<const double> ConsistentState::law_residuals(double t, std::span<const double> x) {
    if (increment_ == nullptr || form_.transformed()) return {};
    std::vector<double> z(form_.size(), 0.0), at_rest(form_.size(), 0.0);
    std::copy(x.begin(), x.end(), z.begin());
    try {
        increment_->evaluate(t, z, at_rest, false);
    } catch (const RecoverableEvaluationError&) {
        return {};
    }
    return increment_->delta().first(x.size());
}

void ConsistentState::apply_jump(double t, const DelayedSignals* history, std::span<double> x) {
    const auto& hidden = form_.hidden();
    Eigen::VectorXd b(static_cast<Eigen::Index>(hidden.size()));
    const std::span<const double> laws = law_residuals(t, x);
    for (std::size_t p = 0; p < hidden.size(); ++p) {
        double v = sources_.combine(hidden[p].rhs, t, history, 0);
        for (const auto& [j, h] : hidden[p].row) v -= h * x[static_cast<std::size_t>(j)];
        if (!laws.empty())
            for (const auto& [i, w] : hidden[p].weights) v -= w * laws[static_cast<std::size_t>(i)];
        b[static_cast<Eigen::Index>(p)] = v;
    }
    Eigen::VectorXd mu = impulse_lu_.solve(b);
    for (std::size_t q = 0; q < impulse_response_.size(); ++q)
        for (std::size_t j = 0; j < x.size(); ++j) x[j] += mu[static_cast<Eigen::Index>(q)] * impulse_response_[q][static_cast<Eigen::Index>(j)];
}

void ConsistentState::project_original(double t, const DelayedSignals* history, std::span<double> x) {
    const auto& rows_m = factorised_->original_m_rows;
    if (rows_m.empty()) return;
    const DaeStructure& o = form_.original_structure();
    const LinearDae& dae0 = form_.base();
    std::vector<double> f0(dae0.size());
    sources_.mna(t, history, 0, f0);
    const auto& starts = dae0.row_starts();
    const auto& columns = dae0.row_columns();
    const auto& g = dae0.row_g();
    Eigen::VectorXd b(static_cast<Eigen::Index>(rows_m.size()));
    for (std::size_t k = 0; k < rows_m.size(); ++k) {
        double sum = 0.0;
        for (const auto& [i, wi] : o.w()[static_cast<std::size_t>(rows_m[k])]) {
            double r = f0[static_cast<std::size_t>(i)];
            for (int s = starts[static_cast<std::size_t>(i)]; s < starts[static_cast<std::size_t>(i) + 1]; ++s)
                r -= g[static_cast<std::size_t>(s)] * x[static_cast<std::size_t>(columns[static_cast<std::size_t>(s)])];
            sum += wi * r;
        }
        b[static_cast<Eigen::Index>(k)] = sum;
    }
    Eigen::VectorXd a = factorised_->original_m.solve(b);
    const auto& cols_m = factorised_->original_m_cols;
    for (std::size_t k = 0; k < cols_m.size(); ++k)
        for (const auto& [j, vj] : o.v()[static_cast<std::size_t>(cols_m[k])]) x[static_cast<std::size_t>(j)] += vj * a[static_cast<Eigen::Index>(k)];
}

void ConsistentState::consistent_rates(double t, const DelayedSignals* history, std::span<double> z,
                                       std::span<double> zdot, std::span<const double> rates_read) {
    if (!project(t, history, z, rates_read))
        throw SimulationError(fmt::format("no consistent state at t = {:.9g} s: Newton's method on the network's "
                                          "algebraic equations did not converge there",
                                          t));
    // z' from the differential equations C z' = f - G z, then its V-part
    // from the differentiated algebraic ones.
    sources_.evaluate(t, history, 0, f_);
    std::vector<double> r(z.size());
    residual_of(form_.dae(), f_, z, r);
    if (increment_ != nullptr) {
        std::vector<double> at_rest(z.size(), 0.0);
        increment_->evaluate(t, z, at_rest, true);
        const auto delta = increment_->delta();
        for (std::size_t i = 0; i < r.size(); ++i) r[i] -= delta[i];
        refactor_linearised();
    }
    factorised_->rates->solve(r, zdot);
    project_rates(t, history, z, zdot);
}

std::vector<int> ConsistentState::restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                                          std::span<double> z, std::span<double> zdot, std::span<const double> charges) {
    const std::size_t n0 = form_.original_size();
    const LinearDae& dae0 = form_.base();
    // The MNA unknowns first: given charges, an impulse's jump, the
    // original algebraic equations.
    std::vector<double> x(form_.size(), 0.0);
    std::copy(x_before.begin(), x_before.end(), x.begin());
    std::span<double> mna(x.data(), n0);
    if (!charges.empty()) {
        // x += u with C u = charges - C x: the charges given, the rest unchanged.
        std::vector<double> missing(charges.begin(), charges.end()), u(n0);
        const auto& starts = dae0.column_starts();
        const auto& rows = dae0.row_indices();
        const auto& c = dae0.c_values();
        for (std::size_t j = 0; j < n0; ++j)
            for (int s = starts[j]; s < starts[j + 1]; ++s)
                missing[static_cast<std::size_t>(rows[static_cast<std::size_t>(s)])] -= c[static_cast<std::size_t>(s)] * mna[j];
        factorised_->original_c->solve(missing, u);
        for (std::size_t j = 0; j < n0; ++j) mna[j] += u[j];
    }
    std::vector<double> before(mna.begin(), mna.end());
    if (!impulse_response_.empty()) apply_jump(t, history, mna);
    // A nonlinear network's own algebraic unknowns are a better start for
    // its Newton projection than the linearised network's solution, unless
    // a jump moved the states they follow.
    if (increment_ == nullptr || mna_moved(before, mna)) project_original(t, history, mna);
    // Then the form's unknowns, made consistent with its own equations.
    form_.from_original(x, z);
    consistent_rates(t, history, z, zdot, {});
    // A nonlinear network's algebraic equations can read the states' rates
    // (a junction's charge beside a capacitor): the state and its rates are
    // made consistent together, each from the other in turn.
    if (increment_ != nullptr) {
        std::vector<double> last(zdot.begin(), zdot.end());
        for (int round = 0; round < max_rate_rounds; ++round) {
            consistent_rates(t, history, z, zdot, last);
            bool settled = true;
            for (std::size_t i = 0; i < zdot.size(); ++i)
                if (std::abs(zdot[i] - last[i]) > rate_settled * (std::abs(zdot[i]) + std::abs(last[i])) + 1e-300) settled = false;
            std::copy(zdot.begin(), zdot.end(), last.begin());
            if (settled) break;
        }
    }
    // A charge or flux (a row of C x) that moved is a jump of a state; the
    // algebraic unknowns, and the common mode of a floating capacitor, move
    // freely and are not reported.
    form_.to_original(z, x);
    std::vector<int> jumped;
    const auto& starts = dae0.row_starts();
    const auto& columns = dae0.row_columns();
    const auto& c = dae0.row_c();
    for (std::size_t i = 0; i < n0; ++i) {
        // A nonlinear network's Newton floors bound what rounding moves (a
        // PULSE at 1.3e-14 V where its fall ends at 0 is no jump).
        double change = 0.0, scale = 0.0, floor = 0.0;
        for (int k = starts[i]; k < starts[i + 1]; ++k) {
            const auto j = static_cast<std::size_t>(columns[static_cast<std::size_t>(k)]);
            const double ck = c[static_cast<std::size_t>(k)];
            change += ck * (x[j] - before[j]);
            scale += std::abs(ck) * (std::abs(x[j]) + std::abs(before[j]));
            if (j < newton_floor_.size()) floor += std::abs(ck) * newton_floor_[j];
        }
        if (std::abs(change) > 1e-9 * scale + floor) jumped.push_back(static_cast<int>(i));
    }
    return jumped;
}

}  // namespace gravelsim
