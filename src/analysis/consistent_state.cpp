#include "consistent_state.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"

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
        factorise(lu_, submatrix(dae, rows_, cols_), "the capacitance/inductance block");
        rhs_.resize(static_cast<Eigen::Index>(rows_.size()));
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
    SparseLu lu_;
    Eigen::VectorXd rhs_;
};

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
    std::unique_ptr<PivotSolve> rates;
    std::unique_ptr<PivotSolve> original_c;  // C of the MNA equations, for charges and impulses
    SparseLu original_m;                     // M of the MNA equations on its pivot block
    std::vector<int> original_m_rows, original_m_cols;
};

ConsistentState::ConsistentState(const MnaSystem& system, const TransientForm& form)
    : system_(system), form_(form), sources_(system, form), w_(form.structure().w()), v_(form.structure().v()),
      factorised_(std::make_unique<Factorised>()), f_(form.size(), 0.0) {
    const DaeStructure& s = form.structure();
    Eigen::SparseMatrix<double> m = s.m;
    m.makeCompressed();
    factorise(factorised_->m, m, "the algebraic equations");
    factorised_->rates = std::make_unique<PivotSolve>(form.dae(), s.c);
    b_.resize(static_cast<Eigen::Index>(w_.size()));

    // The impulse responses of the original network, one per hidden constraint.
    const DaeStructure& o = form.original_structure();
    const LinearDae& dae0 = system.dae();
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

void ConsistentState::correct(std::span<const double> rhs, std::span<double> values) {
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
    Eigen::VectorXd c = factorised_->m.solve(b_);
    for (std::size_t q = 0; q < v_.size(); ++q)
        for (const auto& [j, vj] : v_[q]) values[static_cast<std::size_t>(j)] += vj * c[static_cast<Eigen::Index>(q)];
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

bool ConsistentState::second_rates(double t, const DelayedSignals* history, std::span<const double> zdot,
                                   std::span<double> zddot) {
    try {
        sources_.evaluate(t, history, 1, f_);
        std::vector<double> r(zdot.size());
        residual_of(form_.dae(), f_, zdot, r);
        factorised_->rates->solve(r, zddot);
        if (!w_.empty()) {
            sources_.evaluate(t, history, 2, f_);
            correct(f_, zddot);
        }
        return true;
    } catch (const std::domain_error&) {
        return false;
    }
}

void ConsistentState::project(double t, const DelayedSignals* history, std::span<double> z) {
    if (w_.empty()) return;
    sources_.evaluate(t, history, 0, f_);
    correct(f_, z);
}

void ConsistentState::project_rates(double t, const DelayedSignals* history, std::span<double> zdot) {
    if (w_.empty()) return;
    sources_.evaluate(t, history, 1, f_);
    correct(f_, zdot);
}

void ConsistentState::apply_jump(double t, const DelayedSignals* history, std::span<double> x) {
    const auto& hidden = form_.hidden();
    Eigen::VectorXd b(static_cast<Eigen::Index>(hidden.size()));
    for (std::size_t p = 0; p < hidden.size(); ++p) {
        double v = sources_.combine(hidden[p].rhs, t, history, 0);
        for (const auto& [j, h] : hidden[p].row) v -= h * x[static_cast<std::size_t>(j)];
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
    const LinearDae& dae0 = system_.dae();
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

std::vector<int> ConsistentState::restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                                          std::span<double> z, std::span<double> zdot, std::span<const double> charges) {
    const std::size_t n0 = form_.original_size();
    const LinearDae& dae0 = system_.dae();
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
    project_original(t, history, mna);
    // Then the form's unknowns, made consistent with its own equations.
    form_.from_original(x, z);
    project(t, history, z);
    // z' from the differential equations C z' = f - G z, then its V-part
    // from the differentiated algebraic ones.
    sources_.evaluate(t, history, 0, f_);
    std::vector<double> r(z.size());
    residual_of(form_.dae(), f_, z, r);
    factorised_->rates->solve(r, zdot);
    project_rates(t, history, zdot);
    // A charge or flux (a row of C x) that moved is a jump of a state; the
    // algebraic unknowns, and the common mode of a floating capacitor, move
    // freely and are not reported.
    form_.to_original(z, x);
    std::vector<int> jumped;
    const auto& starts = dae0.row_starts();
    const auto& columns = dae0.row_columns();
    const auto& c = dae0.row_c();
    for (std::size_t i = 0; i < n0; ++i) {
        double change = 0.0, scale = 0.0;
        for (int k = starts[i]; k < starts[i + 1]; ++k) {
            const auto j = static_cast<std::size_t>(columns[static_cast<std::size_t>(k)]);
            const double ck = c[static_cast<std::size_t>(k)];
            change += ck * (x[j] - before[j]);
            scale += std::abs(ck) * (std::abs(x[j]) + std::abs(before[j]));
        }
        if (std::abs(change) > 1e-9 * scale) jumped.push_back(static_cast<int>(i));
    }
    return jumped;
}

}  // namespace gravelsim
