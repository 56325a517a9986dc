#include "newton_operating_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/mna/nonlinear_dae.hpp"
#include "singular_culprits.hpp"

namespace gravelsim {
namespace {

// ngspice's dynamic gmin stepping starts here.
constexpr double first_gmin = 1e-3;
// A stage whose Newton fails is retried with the step towards the target shrunk this many times.
constexpr int max_retreats = 8;

struct Outcome {
    bool converged = false;
    bool singular = false;  // the last Jacobian could not be factorised
    std::vector<double> x;
    std::vector<double> residual;
    std::vector<double> update;  // the last Newton update
};

class NewtonSolver {
public:
    NewtonSolver(const MnaSystem& system, NonlinearDae* shared, const std::vector<NodeInitialCondition>& held,
                 double hold_resistance = 0.0, std::span<const SweptSource> swept = {})
        : system_(system), swept_(swept), hold_conductance_(hold_resistance > 0.0 ? 1.0 / hold_resistance : 0.0), owned_(shared == nullptr ? std::make_unique<NonlinearDae>(system) : nullptr),
          dae_(shared != nullptr ? *shared : *owned_), options_(system.circuit().analysis.options) {
        const std::size_t n = dae_.size();
        matrix_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
        std::vector<Eigen::Triplet<double>> zeros;
        for (std::size_t j = 0; j < n; ++j) {
            for (int s = dae_.column_starts()[j]; s < dae_.column_starts()[j + 1]; ++s) {
                zeros.emplace_back(dae_.row_indices()[static_cast<std::size_t>(s)], static_cast<int>(j), 0.0);
            }
            // The diagonal carries gmin stepping's conductance on node rows.
            zeros.emplace_back(static_cast<int>(j), static_cast<int>(j), 0.0);
        }
        matrix_.setFromTriplets(zeros.begin(), zeros.end());
        matrix_.makeCompressed();
        lu_.analyzePattern(matrix_);
        values_.assign(dae_.nonzeros(), 0.0);
        nodes_.resize(n);
        for (std::size_t i = 0; i < n; ++i) nodes_[i] = system.circuit().is_node(static_cast<Unknown>(i));
        held_.assign(n, std::nullopt);
        for (const auto& ic : held) held_[static_cast<std::size_t>(ic.node)] = ic.value;
    }

    // Newton on F(x) + g_shunt x_nodes = scale B(t), from x.
    Outcome iterate(double t, std::vector<double> x, double g_shunt, double scale, long max_iterations) {
        const std::size_t n = dae_.size();
        Outcome out;
        out.residual.assign(n, 0.0);
        out.update.assign(n, 0.0);
        Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
        for (long it = 0; it < max_iterations; ++it) {
            if (!evaluate(t, x, g_shunt, scale, out.residual)) break;
            fill_matrix(g_shunt);
            lu_.factorize(matrix_);
            if (lu_.info() != Eigen::Success) {
                out.singular = true;
                break;
            }
            for (std::size_t i = 0; i < n; ++i) rhs[static_cast<Eigen::Index>(i)] = -out.residual[i];
            Eigen::VectorXd dx = lu_.solve(rhs);
            const bool limited = limit(x, dx);
            const Step step = damp(t, x, dx, g_shunt, scale, out.residual);
            if (step == Step::none) break;
            // A shortened update (a junction limited, a backtracked step) says
            // nothing of convergence: SPICE counts a limited device as not converged.
            bool small = !limited && step == Step::full;
            std::vector<double> next(n);
            for (std::size_t i = 0; i < n; ++i) {
                const double d = dx[static_cast<Eigen::Index>(i)];
                next[i] = x[i] + d;
                out.update[i] = d;
                const double tol = options_.reltol * std::max(std::abs(x[i]), std::abs(next[i])) + absolute_tol(i);
                if (!(std::abs(d) <= tol)) small = false;
            }
            x = std::move(next);
            // ngspice needs one iteration past a converged update on a nonlinear network.
            if (small && it > 0) {
                out.converged = evaluate(t, x, g_shunt, scale, out.residual);
                if (out.converged) polish(t, x, g_shunt, scale, out.residual);
                break;
            }
        }
        out.x = std::move(x);
        return out;
    }

    [[nodiscard]] double absolute_tol(std::size_t i) const { return nodes_[i] ? options_.vntol : options_.abstol; }
    [[nodiscard]] const SolverOptions& options() const { return options_; }
    [[nodiscard]] std::size_t size() const { return dae_.size(); }
    [[nodiscard]] const MnaSystem& system() const { return system_; }
    [[nodiscard]] NonlinearDae& dae() { return dae_; }
    // The Jacobian last filled (for naming a singular one's culprits).
    [[nodiscard]] const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }

    // Whether the Jacobian is singular at a point where no law sits at a
    // symmetric point of its own (v^2 has no slope at 0): a network that
    // leaves an unknown undetermined, rather than one Newton could not solve.
    bool singular_everywhere() {
        std::vector<double> x(size()), r(size());
        for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.1 * std::sin(1.7 * static_cast<double>(i + 1) + 0.3);
        if (!evaluate(0.0, x, 0.0, 1.0, r)) return false;
        fill_matrix(0.0);
        lu_.factorize(matrix_);
        return lu_.info() != Eigen::Success;
    }

private:
    // The elements' own step limiting (a diode's pnjlim) on x + dx; true if it shortened dx.
    bool limit(const std::vector<double>& x, Eigen::VectorXd& dx) {
        std::vector<double> next(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) next[i] = x[i] + dx[static_cast<Eigen::Index>(i)];
        const std::vector<double> unlimited = next;
        dae_.limit_update(x, next);
        // A hard hold fixes its node: no junction's limiting moves it.
        for (std::size_t i = 0; i < x.size(); ++i)
            if (held_[i] && hold_conductance_ == 0.0) next[i] = unlimited[i];
        if (next == unlimited) return false;
        for (std::size_t i = 0; i < x.size(); ++i) dx[static_cast<Eigen::Index>(i)] = next[i] - x[i];
        return true;
    }

    // Backtracking: a full Newton update that leaves F non-finite or
    // larger (an exponential far past its knee: 1 A into a bare junction
    // asks for 240 V from 0 V) is halved until it is finite and decreases
    // the residual. Element limiting (a diode's pnjlim) comes on top of this.
    // Where no halving decreases it, the largest finite update stands (as
    // SPICE's undamped Newton would take it); false where none is finite.
    enum class Step { none, full, damped };
    Step damp(double t, const std::vector<double>& x, Eigen::VectorXd& dx, double g_shunt, double scale,
              const std::vector<double>& r) {
        const auto norm = [](const std::vector<double>& v) {
            double m = 0.0;
            for (double e : v) m = std::max(m, std::abs(e));
            return m;
        };
        const double before = norm(r);
        std::vector<double> trial(x.size()), r_trial(x.size());
        std::optional<Eigen::VectorXd> largest_finite;
        int largest_halving = 0;
        for (int halving = 0; halving < max_halvings; ++halving) {
            for (std::size_t i = 0; i < x.size(); ++i) trial[i] = x[i] + dx[static_cast<Eigen::Index>(i)];
            if (evaluate(t, trial, g_shunt, scale, r_trial)) {
                if (norm(r_trial) <= before) return halving == 0 ? Step::full : Step::damped;
                if (!largest_finite) {
                    largest_finite = dx;
                    largest_halving = halving;
                }
            }
            dx *= 0.5;
        }
        if (!largest_finite) return Step::none;
        dx = *largest_finite;
        return largest_halving == 0 ? Step::full : Step::damped;
    }
    static constexpr int max_halvings = 40;

    // Newton converges quadratically here: two more updates (while they
    // shrink) take x from within the tolerances to rounding, for the cost
    // of two solves, so the operating point AC linearises at is exact.
    void polish(double t, std::vector<double>& x, double g_shunt, double scale, std::vector<double>& r) {
        const std::size_t n = dae_.size();
        Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
        double last = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 2; ++k) {
            fill_matrix(g_shunt);
            lu_.factorize(matrix_);
            if (lu_.info() != Eigen::Success) return;
            for (std::size_t i = 0; i < n; ++i) rhs[static_cast<Eigen::Index>(i)] = -r[i];
            Eigen::VectorXd dx = lu_.solve(rhs);
            const double size = dx.lpNorm<Eigen::Infinity>();
            if (!(size < last) || !dx.allFinite()) return;
            last = size;
            std::vector<double> next(x);
            for (std::size_t i = 0; i < n; ++i) next[i] += dx[static_cast<Eigen::Index>(i)];
            std::vector<double> r_next(n);
            if (!evaluate(t, next, g_shunt, scale, r_next)) return;
            x = std::move(next);
            r = std::move(r_next);
        }
    }

    // The residual with gmin stepping's shunts; false where F is not finite there.
    bool evaluate(double t, const std::vector<double>& x, double g_shunt, double scale, std::vector<double>& r) {
        SourceContext ctx;
        ctx.t = t;
        ctx.operating_point = true;
        ctx.swept = swept_;
        try {
            dae_.residual(ctx, x, {}, r, scale);
        } catch (const NonlinearNetworkError& e) {
            last_failure_ = e.what();
            return false;
        }
        for (std::size_t i = 0; i < r.size(); ++i) {
            if (held_[i] && hold_conductance_ > 0.0) {
                r[i] += hold_conductance_ * (x[i] - scale * *held_[i]) + (nodes_[i] ? g_shunt * x[i] : 0.0);
            } else if (held_[i]) {
                r[i] = x[i] - scale * *held_[i];
            } else if (nodes_[i]) {
                r[i] += g_shunt * x[i];
            }
        }
        return true;
    }

    void fill_matrix(double g_shunt) {
        dae_.jacobian(0.0, values_);
        // matrix_'s pattern is the DAE's plus the diagonal: walk both in column order.
        const std::size_t n = dae_.size();
        double* out = matrix_.valuePtr();
        const int* outer = matrix_.outerIndexPtr();
        const int* inner = matrix_.innerIndexPtr();
        for (std::size_t j = 0; j < n; ++j) {
            int s = dae_.column_starts()[j];
            const int end = dae_.column_starts()[j + 1];
            for (int k = outer[j]; k < outer[j + 1]; ++k) {
                double v = 0.0;
                if (s < end && dae_.row_indices()[static_cast<std::size_t>(s)] == inner[k]) {
                    v = values_[static_cast<std::size_t>(s)];
                    ++s;
                }
                const auto row = static_cast<std::size_t>(inner[k]);
                if (held_[row] && hold_conductance_ > 0.0) {
                    if (row == j) v += hold_conductance_ + (nodes_[j] ? g_shunt : 0.0);
                } else if (held_[row]) {
                    v = row == j ? 1.0 : 0.0;
                } else if (row == j && nodes_[j]) {
                    v += g_shunt;
                }
                out[k] = v;
            }
        }
    }

    const MnaSystem& system_;
    std::span<const SweptSource> swept_;
    // A soft hold's Norton conductance (0: the holds replace their node's row).
    double hold_conductance_;
    std::unique_ptr<NonlinearDae> owned_;
    NonlinearDae& dae_;
    const SolverOptions& options_;
    Eigen::SparseMatrix<double> matrix_;
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
    std::vector<double> values_;
    std::vector<bool> nodes_;
    // A .ic hold replaces its node's KCL row by v = value (scaled with the
    // sources while they are stepped, as ngspice's CKTsrcFact scales it): the
    // limit of ngspice's 1e10 S Norton hold, whose current is whatever that
    // row's residual leaves.
    std::vector<std::optional<double>> held_;

public:
    std::string last_failure_;
};

std::string failure_message(NewtonSolver& solver, const Outcome& last) {
    if (last.singular && solver.singular_everywhere()) {
        // Nothing failed to converge: the network leaves something undetermined at DC.
        return fmt::format("the DC operating point is singular; the network does not determine {}",
                           singular_culprits(solver.matrix(), solver.system().circuit()));
    }
    const bool moved = std::any_of(last.update.begin(), last.update.end(), [](double d) { return d != 0.0; });
    if (!moved && !solver.last_failure_.empty()) {
        // Not one Newton update could be taken: the equations are not finite where the iteration starts.
        return fmt::format("the DC operating point cannot be computed: {} (sqrt or log of a negative value, or an "
                           "overflowing exp?)",
                           solver.last_failure_);
    }
    // The unknowns whose updates were furthest outside their tolerance.
    const std::size_t n = solver.size();
    std::vector<std::pair<double, std::size_t>> worst;
    for (std::size_t i = 0; i < n; ++i) {
        const double tol = solver.options().reltol * std::abs(last.x.empty() ? 0.0 : last.x[i]) + solver.absolute_tol(i);
        const double ratio = last.update.empty() ? 0.0 : std::abs(last.update[i]) / tol;
        worst.emplace_back(std::isfinite(ratio) ? ratio : 1e300, i);
    }
    std::sort(worst.begin(), worst.end(), std::greater<>());
    std::string list;
    for (std::size_t k = 0; k < std::min<std::size_t>(3, worst.size()); ++k) {
        const std::size_t i = worst[k].second;
        if (k > 0) list += ", ";
        list += fmt::format("{} = {:g} (last update {:g}, residual {:g})",
                            solver.system().circuit().unknown_name(static_cast<Unknown>(i)),
                            last.x.empty() ? 0.0 : last.x[i], last.update.empty() ? 0.0 : last.update[i],
                            last.residual.empty() ? 0.0 : last.residual[i]);
    }
    std::string reason = solver.last_failure_.empty() ? "" : fmt::format("; {}", solver.last_failure_);
    return fmt::format(
        "the DC operating point did not converge: Newton ({} iterations), gmin stepping and source stepping all "
        "failed{}; least converged: {}",
        solver.options().itl1, reason, list);
}

// gmin stepping: converge with a large shunt, then shrink it towards
// gmin, each stage started from the last; a failed stage retreats halfway.
std::optional<std::vector<double>> gmin_stepping(NewtonSolver& solver, double t, std::vector<double> x,
                                                 Outcome& last) {
    const SolverOptions& o = solver.options();
    double g = first_gmin;
    Outcome stage = solver.iterate(t, x, g, 1.0, o.itl1);
    last = stage;
    if (!stage.converged) return std::nullopt;
    x = stage.x;
    double factor = 10.0;
    long stages = 0;
    const long max_stages = 4 * std::max<long>(o.gmin_steps, 1) * (max_retreats + 1);
    while (g > o.gmin && stages++ < max_stages) {
        const double next = std::max(g / factor, o.gmin);
        stage = solver.iterate(t, x, next == o.gmin ? 0.0 : next, 1.0, o.itl1);
        last = stage;
        if (stage.converged) {
            x = stage.x;
            g = next;
            continue;
        }
        factor = std::sqrt(factor);
        if (factor < 1.0001) return std::nullopt;
    }
    if (g > o.gmin) return std::nullopt;
    return x;
}

// Source stepping: the sources ramp from 0 to their values, each step
// started from the last; a failed step is halved.
std::optional<std::vector<double>> source_stepping(NewtonSolver& solver, double t, std::vector<double> x,
                                                   Outcome& last) {
    const SolverOptions& o = solver.options();
    double scale = 0.0;
    double step = 1.0 / static_cast<double>(std::max<long>(o.src_steps, 1));
    Outcome stage = solver.iterate(t, x, 0.0, 0.0, o.itl1);
    last = stage;
    if (!stage.converged) return std::nullopt;
    x = stage.x;
    int halvings = 0;
    while (scale < 1.0) {
        const double next = std::min(1.0, scale + step);
        stage = solver.iterate(t, x, 0.0, next, o.itl1);
        last = stage;
        if (stage.converged) {
            x = stage.x;
            scale = next;
            step = std::min(step * 1.5, 1.0);
            continue;
        }
        step /= 2;
        if (++halvings > 30) return std::nullopt;
    }
    return x;
}

}  // namespace

namespace {

std::vector<double> solve_once(NewtonSolver& solver, double t, std::vector<double> guess) {
    guess.resize(solver.size(), 0.0);
    Outcome last = solver.iterate(t, guess, 0.0, 1.0, solver.options().itl1);
    if (last.converged) return last.x;
    if (auto x = gmin_stepping(solver, t, guess, last)) return *x;
    std::vector<double> from_nothing(solver.size(), 0.0);
    solver.dae().initial_guess(from_nothing);
    if (auto x = source_stepping(solver, t, std::move(from_nothing), last)) return *x;
    throw SimulationError(failure_message(solver, last));
}

// A network of switches settles in at most one pass per mode, in practice a few.
constexpr int max_mode_passes = 20;

}  // namespace

std::vector<double> solve_newton_operating_point(const MnaSystem& system, double t, std::vector<double> guess,
                                                 NonlinearDae* dae, const std::vector<NodeInitialCondition>& held,
                                                 double hold_resistance, std::span<const SweptSource> swept) try {
    NewtonSolver solver(system, dae, held, hold_resistance, swept);
    if (guess.empty()) {
        guess.assign(solver.size(), 0.0);
        solver.dae().initial_guess(guess);
        // As ngspice: the operating point first with the .nodeset nodes held
        // too, then released from there (a guess alone could still fall into
        // another of several operating points).
        const auto& nodesets = system.circuit().analysis.nodesets;
        if (!nodesets.empty()) {
            for (const auto& n : nodesets) guess[static_cast<std::size_t>(n.node)] = n.value;
            std::vector<NodeInitialCondition> pinned = nodesets;
            pinned.insert(pinned.end(), held.begin(), held.end());
            NewtonSolver pinned_solver(system, dae, pinned, 0.0, swept);
            try {
                guess = solve_once(pinned_solver, t, guess);
            } catch (const SimulationError&) {
                // Unsolvable with the nodesets held: they stay a plain starting guess.
            }
        }
    }
    for (const auto& ic : held) guess[static_cast<std::size_t>(ic.node)] = ic.value;
    std::vector<double> x = solve_once(solver, t, std::move(guess));
    for (int pass = 0; pass < max_mode_passes; ++pass) {
        if (!solver.dae().settle_modes(t, x)) return x;
        x = solve_once(solver, t, x);
    }
    throw SimulationError(fmt::format(
        "the DC operating point did not settle: the switches' states keep changing after {} solutions (a switch "
        "that controls itself through the network without hysteresis?)",
        max_mode_passes));
} catch (const NonlinearNetworkError& e) {
    throw SimulationError(e.what());
}

}  // namespace gravelsim
