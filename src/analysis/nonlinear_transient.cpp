// The transient of a network with nonlinear elements: IDAS integrates the
// MNA equations G x + C x' + F_nl(x, t) = B(t) themselves, with the exact
// Jacobian G + dF_nl/dx + c_j C on the NonlinearDae's fixed pattern (dense
// for small networks, KLU above), started from the Newton operating point
// and restarted at every source corner. The structural analysis of the
// linear path (transient_form) is not applied: a network must be index 1
// as written (no capacitor loop through voltage sources, no inductor cutset
// of current sources).
#include <algorithm>
#include <deque>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>

#include <Eigen/SparseLU>
#include <fmt/format.h>
#include <idas/idas.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/mna/nonlinear_dae.hpp"
#include "gravelsim/analysis/signal_history.hpp"
#include "gravelsim/sundials/guarded_klu.hpp"
#include "gravelsim/sundials/handles.hpp"
#include "gravelsim/sundials/serial_kernels.hpp"
#include "newton_operating_point.hpp"
#include "transient_runs.hpp"
#include "transient_support.hpp"

namespace gravelsim {
namespace {

using sundials::check;

// As on the linear path (ida_transient.cpp): IDA's rtol is reltol * 1e-4.
constexpr double ida_rtol_per_reltol = 1e-4;
// Dense LU below this many unknowns, KLU above.
constexpr std::size_t dense_size_limit = 60;
// An algebraic unknown's absolute tolerance in IDAS's Newton test, in units
// of vntol or abstol, where the error test leaves it out (as ida_transient.cpp).
constexpr double newton_slack = 1e3;
// IDAS refreshes the Jacobian once c_j = alpha/h has moved by this fraction
// since the last one (its default 0.25). A refresh is one load and one KLU
// refactor; with c_j up to 25 % stale, one step in four of the cubic chain
// needed a second Newton iteration, i.e. a second residual and solve
// (tools/bench --case cubic1k: 6839 -> 5300 residuals for ~5300 steps).
constexpr double jacobian_cj_window = 0.1;

struct CallbackState {
    NonlinearDae& dae;
    const Circuit& circuit;
    const DelayedSignals* history;  // the delay lines' past, for probes and quadratures
    std::vector<double> scratch;  // a residual the Jacobian callback evaluates to load the elements
    std::vector<double> values;   // Jacobian values on the pattern
    std::vector<sunindextype> sparse_starts;
    std::vector<sunindextype> sparse_rows;
    std::string failure;
    std::string ida_message;
    // Root functions read the algebraic unknowns solved exactly at t (IDAS's
    // interpolant of an unknown outside its error test is too coarse to
    // time a switch by); empty where they are in the error test.
    std::function<void(double, std::span<double>, std::span<const double>)> project;
    std::vector<double> root_x;
};

SourceContext at_time(double t, const DelayedSignals* history = nullptr) {
    SourceContext ctx;
    ctx.t = t;
    ctx.history = history;
    return ctx;
}

// No-throw trampolines: a non-finite element value is recoverable (IDAS
// retries with a shorter step), anything else ends the run.
int residual_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    const auto n = state->dae.size();
    try {
        state->dae.residual(at_time(t), {N_VGetArrayPointer(y), n}, {N_VGetArrayPointer(yp), n},
                            {N_VGetArrayPointer(r), n}, 1.0, false);
        return 0;
    } catch (const NonlinearNetworkError& e) {
        state->failure = e.what();
        return 1;
    } catch (const std::exception& e) {
        state->failure = e.what();
    } catch (...) {
        state->failure = "unknown exception in the residual";
    }
    return -1;
}

int quadrature_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector q, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    try {
        const auto n = state->dae.size();
        SolutionView view{t, {N_VGetArrayPointer(y), n}, {N_VGetArrayPointer(yp), n}, {}};
        const auto& integrands = state->circuit.integrands;
        double* out = N_VGetArrayPointer(q);
        for (std::size_t i = 0; i < integrands.size(); ++i) out[i] = integrands[i]->value(view, at_time(t, state->history));
        return 0;
    } catch (const std::exception& e) {
        state->failure = e.what();
    } catch (...) {
        state->failure = "unknown exception in a quadrature";
    }
    return -1;
}

// Loads the elements at (t, y) and fills G + dF_nl/dx + cj C.
bool load_jacobian(CallbackState& state, sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp) {
    const auto n = state.dae.size();
    try {
        state.dae.residual(at_time(t), {N_VGetArrayPointer(y), n}, {N_VGetArrayPointer(yp), n}, state.scratch);
    } catch (const std::exception& e) {
        state.failure = e.what();
        return false;
    }
    state.dae.jacobian(cj, state.values);
    return true;
}

int dense_jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix jac,
                            void* user, N_Vector, N_Vector, N_Vector) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    if (!load_jacobian(*state, t, cj, y, yp)) return 1;
    const NonlinearDae& dae = state->dae;
    SUNMatZero(jac);
    for (std::size_t j = 0; j < dae.size(); ++j) {
        sunrealtype* column = SUNDenseMatrix_Column(jac, static_cast<sunindextype>(j));
        for (int s = dae.column_starts()[j]; s < dae.column_starts()[j + 1]; ++s) {
            const auto slot = static_cast<std::size_t>(s);
            column[dae.row_indices()[slot]] = state->values[slot];
        }
    }
    return 0;
}

int sparse_jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix jac,
                             void* user, N_Vector, N_Vector, N_Vector) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    if (!load_jacobian(*state, t, cj, y, yp)) return 1;
    std::copy(state->sparse_starts.begin(), state->sparse_starts.end(), SUNSparseMatrix_IndexPointers(jac));
    std::copy(state->sparse_rows.begin(), state->sparse_rows.end(), SUNSparseMatrix_IndexValues(jac));
    std::copy(state->values.begin(), state->values.end(), SUNSparseMatrix_Data(jac));
    return 0;
}

int root_callback(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype* g, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    try {
        const auto n = state->dae.size();
        std::span<const double> x(N_VGetArrayPointer(y), n);
        if (state->project) {
            state->root_x.assign(x.begin(), x.end());
            state->project(t, state->root_x, {N_VGetArrayPointer(yp), n});
            x = state->root_x;
        }
        state->dae.roots(t, x, {g, state->dae.root_count()});
        return 0;
    } catch (const std::exception& e) {
        state->failure = e.what();
    } catch (...) {
        state->failure = "unknown exception in a root function";
    }
    return -1;
}

void error_handler(int, const char* module, const char* function, char* message, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    state->ida_message = fmt::format("{} in {}: {}", module, function, message);
}

// The algebraic part of the equations: the rows without a derivative and
// the unknowns without one. Where the two are equally many and the block
// regular, the algebraic unknowns follow from the states at any instant:
// they are left out of IDAS's error test (a current through 100 ohm from a
// node with a 1 nF charge asked for 1e-12 A of a value its inputs give to
// 1e-8 A, and cost 150000 steps instead of 700), and every output row
// solves them exactly from the interpolated states instead.
class AlgebraicBlock {
public:
    explicit AlgebraicBlock(NonlinearDae& dae) : dae_(dae), n_(dae.size()), column_(n_, -1), row_(n_, -1) {
        const std::vector<bool>& has_rate = dae.differential_rows();
        for (std::size_t i = 0; i < n_; ++i) {
            if (dae.differential()[i] == 0.0) column_[i] = columns_++;
            if (!has_rate[i]) row_[i] = rows_++;
        }
    }

    [[nodiscard]] bool empty() const { return columns_ == 0; }
    [[nodiscard]] bool square() const { return columns_ == rows_; }
    [[nodiscard]] bool algebraic(std::size_t i) const { return column_[i] >= 0; }

    // The algebraic unknowns' rates given the states' (xdot's differential
    // entries): the algebraic rows differentiated in time, J_aa x_a' =
    // -(dr/dt + J_ad x_d'). False where the block is not square and regular.
    bool rates(double t, std::span<const double> x, std::span<double> xdot) {
        if (empty()) return true;
        if (!square()) return false;
        std::vector<double> rate(n_);
        dae_.residual_rate(t, x, rate);
        std::vector<double> rhs(static_cast<std::size_t>(columns_), 0.0);
        for (std::size_t i = 0; i < n_; ++i)
            if (row_[i] >= 0) rhs[static_cast<std::size_t>(row_[i])] = -rate[i];
        if (!factor(xdot, rhs)) return false;
        return solve(rhs, xdot, false);
    }

    // The algebraic unknowns at t from the states in x, by Newton on the
    // algebraic rows (which hold no derivative, so xdot does not matter there).
    bool project(double t, std::span<double> x, std::span<const double> xdot) {
        if (empty()) return true;
        if (!square()) return false;
        std::vector<double> r(n_), rhs(static_cast<std::size_t>(columns_));
        SourceContext ctx;
        ctx.t = t;
        for (int iteration = 0; iteration < max_iterations; ++iteration) {
            dae_.residual(ctx, x, xdot, r);
            for (std::size_t i = 0; i < n_; ++i)
                if (row_[i] >= 0) rhs[static_cast<std::size_t>(row_[i])] = -r[i];
            if (!factor({}, rhs)) return false;
            double largest = 0.0, size = 0.0;
            std::vector<double> before(x.begin(), x.end());
            if (!solve(rhs, x, true)) return false;
            for (std::size_t i = 0; i < n_; ++i) {
                if (column_[i] < 0) continue;
                largest = std::max(largest, std::abs(x[i] - before[i]));
                size = std::max(size, std::abs(x[i]));
            }
            if (largest <= 1e-13 * size) break;
        }
        return true;
    }

private:
    static constexpr int max_iterations = 4;

    // J_aa from the Jacobian loaded last; with `xdot`, J_ad x_d' moved into rhs.
    bool factor(std::span<const double> xdot, std::vector<double>& rhs) {
        values_.resize(dae_.nonzeros());
        dae_.jacobian(0.0, values_);
        std::vector<Eigen::Triplet<double>>& entries = entries_;
        entries.clear();
        const auto& starts = dae_.column_starts();
        const auto& rows = dae_.row_indices();
        for (std::size_t j = 0; j < n_; ++j) {
            for (int s = starts[j]; s < starts[j + 1]; ++s) {
                const auto slot = static_cast<std::size_t>(s);
                const int r = row_[static_cast<std::size_t>(rows[slot])];
                if (r < 0) continue;
                if (column_[j] >= 0) entries.emplace_back(r, column_[j], values_[slot]);
                else if (!xdot.empty()) rhs[static_cast<std::size_t>(r)] -= values_[slot] * xdot[j];
            }
        }
        // The same block as last time (its linear part, or a nonlinear one
        // that has not moved): its factors still hold. Every output row
        // projects, so this is most calls on a network with a few nonlinear parts.
        std::vector<double>& now = entry_values_;
        now.resize(entries.size());
        for (std::size_t e = 0; e < entries.size(); ++e) now[e] = entries[e].value();
        if (factored_ && now == factored_values_) return true;
        factored_ = false;
        Eigen::SparseMatrix<double> a(columns_, columns_);
        a.setFromTriplets(entries.begin(), entries.end());
        // The block's pattern is the DAE's, fixed for the run (explicit zeros
        // kept): its ordering is computed once, for every output row and root.
        if (!analysed_) {
            lu_.analyzePattern(a);
            analysed_ = true;
        }
        lu_.factorize(a);
        if (lu_.info() != Eigen::Success) return false;
        factored_values_ = now;
        factored_ = true;
        return true;
    }

    // x_a (+)= J_aa^-1 rhs.
    bool solve(const std::vector<double>& rhs, std::span<double> out, bool add) {
        Eigen::VectorXd solution = lu_.solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), columns_));
        if (lu_.info() != Eigen::Success || !solution.allFinite()) return false;
        for (std::size_t j = 0; j < n_; ++j) {
            if (column_[j] < 0) continue;
            out[j] = add ? out[j] + solution[column_[j]] : solution[column_[j]];
        }
        return true;
    }

    NonlinearDae& dae_;
    std::size_t n_;
    std::vector<int> column_, row_;
    int columns_ = 0, rows_ = 0;
    std::vector<double> values_;
    std::vector<Eigen::Triplet<double>> entries_;
    std::vector<double> entry_values_, factored_values_;
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
    bool analysed_ = false;
    bool factored_ = false;
};

class NonlinearRun {
public:
    NonlinearRun(const MnaSystem& system, const AnalysisSpec& spec)
        : sys_(system), spec_(spec), tran_(*spec.tran), dae_(system), n_(dae_.size()),
          quadratures_(system.circuit().integrands.size()), y_(n_, ctx_), yp_(n_, ctx_), out_(n_, ctx_),
          out_rate_(n_, ctx_), id_(n_, ctx_), atol_(n_, ctx_), q_(std::max<std::size_t>(quadratures_, 1), ctx_),
          q_out_(std::max<std::size_t>(quadratures_, 1), ctx_), ida_(ctx_),
          state_{dae_, system.circuit(), &history_, std::vector<double>(n_), std::vector<double>(dae_.nonzeros()), {}, {}, {},
                 {}, {}, {}} {
        // The delay lines' sensed signals are kept from the accepted steps.
        for (const auto& e : system.circuit().elements())
            if (auto d = e->delay_spec()) history_.add_channel(*e, *d->sense, d->delay);
        if (!history_.empty()) dae_.set_history(&history_);
    }

    TransientStats execute(const TransientStart& start, TransientSink& sink, const StopRequest* stop) {
        begin(start, output_grid(tran_), sink, stop);
        advance(sink, stop);
        return finish();
    }

    // Co-simulation, as the linear path's (ida_transient.cpp): rows where the
    // caller asks, and with `stop_at_rows` no step past the last one asked.
    void begin_stepped(const TransientStart& start, TransientSink& sink, bool stop_at_rows) {
        stop_at_rows_ = stop_at_rows;
        begin(start, {0.0}, sink, nullptr);
    }
    void advance_to(double t, TransientSink& sink) {
        grid_.push_back(t);
        advance(sink, nullptr);
    }
    void restart_on_next_advance() { restart_due_ = true; }
    [[nodiscard]] double last_row_time() const { return grid_.empty() ? 0.0 : grid_.back(); }

private:
    void begin(const TransientStart& start, std::vector<double> grid, TransientSink& sink, const StopRequest* stop) {
        grid_ = std::move(grid);
        breakpoints_ = sys_.breakpoints(0.0, tran_.tstop);
        std::copy(start.x.begin(), start.x.end(), y_.data().begin());
        if (tran_.uic) states_from_charges(start);
        if (!dae_.modes().empty() && !tran_.uic) {
            // The switches' states at the operating point, settled on this run's own equations.
            const std::vector<double> x0 = solve_newton_operating_point(sys_, 0.0, start.x, &dae_, spec_.initial_conditions);
            std::copy(x0.begin(), x0.end(), y_.data().begin());
        }
        std::fill(yp_.data().begin(), yp_.data().end(), 0.0);
        std::copy(dae_.differential().begin(), dae_.differential().end(), id_.data().begin());
        record_history(0.0);

        // IDA clones its work vectors from y and y': they carry the max norm.
        // An RMS norm over thousands of unknowns lets the few that move most
        // (a wave front in a chain) take sqrt(n / moving) times their own
        // tolerance per step: the 1000-mass cubic chain's front arrived
        // 8.6e-3 of its peak off, 4.8e-4 with the max norm (tools/bench).
        sundials::use_max_error_norm(y_.get());
        sundials::use_max_error_norm(yp_.get());
        void* mem = ida_.get();
        check(IDASetErrHandlerFn(mem, error_handler, &state_), "IDASetErrHandlerFn");
        check(IDAInit(mem, residual_callback, 0.0, y_.get(), yp_.get()), "IDAInit");
        check(IDASetUserData(mem, &state_), "IDASetUserData");
        const double rtol = spec_.options.reltol * ida_rtol_per_reltol;
        // Algebraic unknowns are projected at every output row; only IDAS's
        // Newton test sees them, with a tolerance it can meet (as on the linear path).
        suppress_algebraic_ = !algebraic_.empty() && algebraic_.square() && algebraic_.rates(0.0, y_.data(), yp_.data());
        auto atol = atol_.data();
        for (std::size_t i = 0; i < n_; ++i) {
            atol[i] = sys_.circuit().is_node(static_cast<Unknown>(i)) ? spec_.options.vntol : spec_.options.abstol;
            if (suppress_algebraic_ && algebraic_.algebraic(i)) atol[i] *= newton_slack;
        }
        check(IDASVtolerances(mem, rtol, atol_.get()), "IDASVtolerances");
        check(IDASetId(mem, id_.get()), "IDASetId");
        if (suppress_algebraic_) check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
        make_linear_solver();
        check(IDASetLinearSolver(mem, solver_->get(), matrix_->get()), "IDASetLinearSolver");
        check(IDASetJacFn(mem, dense_ ? dense_jacobian_callback : sparse_jacobian_callback), "IDASetJacFn");
        check(IDASetDeltaCjLSetup(mem, jacobian_cj_window), "IDASetDeltaCjLSetup");
        max_steps_ = step_budget(sys_, spec_, output_grid(tran_).size(), breakpoints_.size());
        check(IDASetMaxNumSteps(mem, max_steps_), "IDASetMaxNumSteps");
        // A step longer than the shortest delay would need delayed values
        // from inside the step itself, which the history does not have yet.
        double max_step = tran_.tmax.value_or(0.0);
        if (!history_.empty()) max_step = max_step > 0 ? std::min(max_step, history_.shortest_delay()) : history_.shortest_delay();
        if (max_step > 0) check(IDASetMaxStep(mem, max_step), "IDASetMaxStep");
        if (dae_.root_count() > 0) {
            if (suppress_algebraic_) {
                state_.project = [this](double t, std::span<double> x, std::span<const double> xdot) {
                    algebraic_.project(t, x, xdot);
                };
            }
            check(IDARootInit(mem, static_cast<int>(dae_.root_count()), root_callback), "IDARootInit");
            roots_found_.assign(dae_.root_count(), 0);
        }
        if (quadratures_ > 0) {
            check(IDAQuadInit(mem, quadrature_callback, q_.get()), "IDAQuadInit");
            check(IDAQuadSStolerances(mem, rtol, 1e-3 * spec_.options.vntol), "IDAQuadSStolerances");
            check(IDASetQuadErrCon(mem, SUNTRUE), "IDASetQuadErrCon");
        }
        std::size_t& next_break = next_break_;
        set_stop(0.0, next_break);
        // The row at t = 0 is the operating point, holds and all (as ngspice
        // prints it); the integration starts from the released state.
        const bool held = !tran_.uic && !spec_.initial_conditions.empty();
        const std::vector<double> held_point = held ? std::vector<double>(y_.data().begin(), y_.data().end())
                                                    : std::vector<double>{};
        const std::vector<double> at_rest(held ? n_ : 0, 0.0);
        // Under UIC, and where .ic holds are released at t = 0 (a held node
        // without a capacitor follows the network from then on, as in ngspice).
        if (tran_.uic || !spec_.initial_conditions.empty()) {
            // The states as given; the algebraic unknowns and every rate from them.
            calculate_initial_rates(std::min(1e-3 * tran_.tstep, 0.5 * next_stop(next_break)));
            if (!dae_.modes().empty()) dae_.settle_modes(0.0, y_.data());
        }
        make_consistent(0.0, 0.0);
        set_stop(0.0, next_break);
        if (stop != nullptr) stop->note_span(tran_.tstop);
        throw_if_stopped(stop, 0.0);
        while (next_row_ < grid_.size() && grid_[next_row_] <= 0.0) {
            if (held) {
                emit(sink, 0.0, held_point, at_rest, 0.0);
            } else {
                emit(sink, 0.0, y_.data(), yp_.data(), 0.0);
            }
        }

    }

    void advance(TransientSink& sink, const StopRequest* stop) {
        void* mem = ida_.get();
        // Rows asked for after the step that covers them (co-simulation).
        emit_covered(sink);
        while (next_row_ < grid_.size()) {
            if (event_due_) {
                event_due_ = false;
                check(IDAGetRootInfo(mem, roots_found_.data()), "IDAGetRootInfo");
                remember_event(reached_);
                if (dae_.cross_roots(roots_found_)) restart_after_event(reached_, next_break_);
            } else if (restart_due_) {
                restart_due_ = false;
                restart_here();
            }
            if (stop_at_rows_) stop_at_row();
            double reached = 0.0;
            const int flag = IDASolve(mem, tran_.tstop, &reached, y_.get(), yp_.get(), IDA_ONE_STEP);
            if (flag < 0) fail(flag, "IDASolve");
            reached_ = reached;
            last_step_at_corner_ = flag == IDA_TSTOP_RETURN && stop_is_corner_;
            record_history(reached);
            emit_covered(sink);
            if (++steps_taken_ > max_steps_) {
                std::string reason = fmt::format("it needs more than {} steps ({})", max_steps_,
                                                 spec_.options.max_steps_given ? ".options maxsteps"
                                                                               : "the run's step budget; .options maxsteps raises it");
                if (stats_events_ > 0) reason += fmt::format("; {} switching events located so far", stats_events_);
                reason += recurring_events_hint(reached);
                throw SimulationError(fmt::format("transient analysis stopped at t = {:.9g} s: {}", reached, reason),
                                      reached, reason);
            }
            step_done(stop, reached);
            // The event's or the corner's restart, once more rows are asked for.
            if (flag == IDA_ROOT_RETURN) event_due_ = true;
            else if (last_step_at_corner_) restart_due_ = true;
        }
    }

    TransientStats finish() {
        accumulate_stats();
        if (!dense_) note_repivots(sundials::klu_guard_stats(solver_->get()), stats_);
        if (stats_events_ > 0)
            stats_.notes.push_back(fmt::format("{} switching event{} located, the integrator restarted at each", stats_events_,
                                               stats_events_ == 1 ? "" : "s"));
        return stats_;
    }

    void emit_covered(TransientSink& sink) {
        const double last_row = last_step_at_corner_ ? reached_ + corner_tolerance(tran_.tstop) : reached_;
        while (next_row_ < grid_.size() && grid_[next_row_] <= last_row) emit_interpolated(sink, grid_[next_row_], reached_);
    }

    // A source corner (or the inputs' change) at the time reached: restart at
    // low order from a consistent state, the kink not smeared.
    void restart_here() {
        void* mem = ida_.get();
        const double reached = reached_;
        accumulate_stats();
        next_break_ = next_corner_after(breakpoints_, next_break_, reached, tran_.tstop);
        check(IDAReInit(mem, reached, y_.get(), yp_.get()), "IDAReInit");
        if (quadratures_ > 0) {
            double tq = 0.0;
            check(IDAGetQuad(mem, &tq, q_.get()), "IDAGetQuad");
            check(IDAQuadReInit(mem, q_.get()), "IDAQuadReInit");
        }
        // Fresh pivots after the restart: KLU's refactor reuses old ones.
        if (!dense_) sundials::klu_repivot_next(solver_->get(), matrix_->get());
        // The sources' slopes from after the corner (ida_transient.cpp: rounding
        // can put the corner itself inside the piece before it).
        make_consistent(reached, right_of_corner(reached, next_stop(next_break_)));
        set_stop(reached, next_break_);
    }

    // With rows where the sources may change, no step may cross the last row asked for.
    void stop_at_row() {
        const double row = grid_.back();
        if (row <= reached_) return;
        const double corner = next_stop(next_break_);
        const double target = std::min(row, corner);
        if (target == stop_time_) return;
        check(IDASetStopTime(ida_.get(), target), "IDASetStopTime");
        stop_time_ = target;
        stop_is_corner_ = target == corner;
    }

private:
    // Under UIC the states start from the charges the elements give (C x0 and
    // each IC=, a stop's gap): C restricted to the states, solved for them.
    void states_from_charges(const TransientStart& start) {
        const LinearDae& linear = sys_.dae();
        std::vector<int> column(n_, -1), row(n_, -1);
        int columns = 0, rows = 0;
        for (std::size_t j = 0; j < n_; ++j)
            if (dae_.differential()[j] != 0.0) column[j] = columns++;
        for (std::size_t i = 0; i < n_; ++i)
            if (dae_.differential_rows()[i]) row[i] = rows++;
        std::vector<Eigen::Triplet<double>> entries;
        for (std::size_t j = 0; j < n_; ++j) {
            for (int s = linear.column_starts()[j]; s < linear.column_starts()[j + 1]; ++s) {
                const auto slot = static_cast<std::size_t>(s);
                const int i = linear.row_indices()[slot];
                const double c = linear.c_values()[slot];
                if (c != 0.0 && row[static_cast<std::size_t>(i)] >= 0 && column[j] >= 0)
                    entries.emplace_back(row[static_cast<std::size_t>(i)], column[j], c);
            }
        }
        const std::string refusal =
            "'.tran ... uic' in this network: its states are not determined by their initial charges (a nonlinear "
            "charge, such as a diode's CJO or TT, or capacitors that share their charge); start from the "
            "operating point instead";
        if (columns != rows || columns == 0) throw SimulationError(refusal);
        Eigen::SparseMatrix<double> c(rows, columns);
        c.setFromTriplets(entries.begin(), entries.end());
        Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
        lu.compute(c);
        if (lu.info() != Eigen::Success) throw SimulationError(refusal);
        Eigen::VectorXd charge(rows);
        for (std::size_t i = 0; i < n_; ++i)
            if (row[i] >= 0) charge[row[i]] = start.charges.empty() ? 0.0 : start.charges[i];
        const Eigen::VectorXd states = lu.solve(charge);
        if (lu.info() != Eigen::Success || !states.allFinite()) throw SimulationError(refusal);
        auto y = y_.data();
        for (std::size_t j = 0; j < n_; ++j)
            if (column[j] >= 0) y[j] = states[column[j]];
    }

    // The last few events, to tell a run that crawls because its events
    // recur without end (a sliding mode) from one that is merely long.
    static constexpr std::size_t recent_event_count = 50;
    void remember_event(double t) {
        for (std::size_t k = 0; k < roots_found_.size(); ++k)
            if (roots_found_[k] != 0) last_event_owner_ = dae_.root_owner(k).name();
        recent_events_.push_back(t);
        if (recent_events_.size() > recent_event_count) recent_events_.pop_front();
    }
    std::string recurring_events_hint(double t) const {
        if (recent_events_.size() < recent_event_count) return {};
        const double span = recent_events_.back() - recent_events_.front();
        if (!(span <= 1e-6 * std::max(tran_.tstop, t))) return {};
        return fmt::format(
            "; the last {} switching events (the latest of '{}') all fell within {:.3g} s before it: a law that "
            "switches on a quantity its own switch drives back (a sliding mode, such as on-off control switched "
            "exactly where a velocity is zero) makes its events recur without end; spread the switch over a small "
            "band (u2() of the quantity over a tolerance) or use a continuous law",
            recent_events_.size(), last_event_owner_, span);
    }

    // A switch changed state at t: the states carry on, the algebraic
    // unknowns jump to the new network's values, and IDAS restarts at low
    // order with a fresh factorisation.
    void restart_after_event(double t, std::size_t& next_break) {
        accumulate_stats();
        ++stats_events_;
        // An event on a source corner (a B source's kink where a PULSE
        // ends) is that corner's restart too.
        next_break = next_corner_after(breakpoints_, next_break, t, tran_.tstop);
        if (quadratures_ > 0) {
            double tq = 0.0;
            check(IDAGetQuad(ida_.get(), &tq, q_.get()), "IDAGetQuad");
        }
        // The states' rates change with the network (a capacitor the switch
        // now charges): IDACalcIC solves them with the algebraic unknowns.
        if (!dense_) sundials::klu_repivot_next(solver_->get(), matrix_->get());
        if (suppress_algebraic_ && !algebraic_.project(t, y_.data(), yp_.data()))
            throw SimulationError(fmt::format("transient analysis failed at t = {:.9g} s: no consistent state after "
                                              "the switching there",
                                              t));
        check(IDAReInit(ida_.get(), t, y_.get(), yp_.get()), "IDAReInit");
        set_stop(t, next_break);
        const int flag = IDACalcIC(ida_.get(), IDA_YA_YDP_INIT, t + std::min(1e-3 * tran_.tstep, 0.5 * (next_stop(next_break) - t)));
        if (flag < 0) fail(flag, "IDACalcIC");
        check(IDAGetConsistentIC(ida_.get(), y_.get(), yp_.get()), "IDAGetConsistentIC");
        if (algebraic_.rates(t, y_.data(), yp_.data())) check(IDAReInit(ida_.get(), t, y_.get(), yp_.get()), "IDAReInit");
        record_history(t);
        if (quadratures_ > 0) check(IDAQuadReInit(ida_.get(), q_.get()), "IDAQuadReInit");
        set_stop(t, next_break);
    }

    // IDACalcIC measures its Newton corrections of the rates times the
    // horizon it is given, in the unknowns' tolerances. Rates of 1e25 V/s
    // (a diode started at 2 V: 3e19 A into 1 uF) leave the residual's
    // rounding there far above them at any usual horizon, so a failure is
    // retried with the horizon shortened, from the same start.
    void calculate_initial_rates(double horizon) {
        const std::vector<double> y0(y_.data().begin(), y_.data().end());
        const std::vector<double> yp0(yp_.data().begin(), yp_.data().end());
        const double shortest = 1e-12 * horizon;
        int flag = IDACalcIC(ida_.get(), IDA_YA_YDP_INIT, horizon);
        while (flag == IDA_CONV_FAIL && horizon > shortest) {
            horizon *= 1e-3;
            std::copy(y0.begin(), y0.end(), y_.data().begin());
            std::copy(yp0.begin(), yp0.end(), yp_.data().begin());
            check(IDAReInit(ida_.get(), 0.0, y_.get(), yp_.get()), "IDAReInit");
            flag = IDACalcIC(ida_.get(), IDA_YA_YDP_INIT, horizon);
        }
        if (flag < 0) fail(flag, "IDACalcIC");
        check(IDAGetConsistentIC(ida_.get(), y_.get(), yp_.get()), "IDAGetConsistentIC");
    }

    double next_stop(std::size_t next_break) const {
        return next_break < breakpoints_.size() ? breakpoints_[next_break] : tran_.tstop;
    }

    void make_linear_solver() {
        const auto n = static_cast<sunindextype>(n_);
        dense_ = spec_.options.solver == SolverChoice::dense ||
                 (spec_.options.solver == SolverChoice::automatic && n_ <= dense_size_limit);
        if (dense_) {
            matrix_ = std::make_unique<sundials::Matrix>(SUNDenseMatrix(n, n, ctx_.get()));
            solver_ = std::make_unique<sundials::LinearSolver>(SUNLinSol_Dense(y_.get(), matrix_->get(), ctx_.get()));
            stats_.linear_solver = "dense";
            return;
        }
        const auto nnz = static_cast<sunindextype>(std::max<std::size_t>(dae_.nonzeros(), 1));
        matrix_ = std::make_unique<sundials::Matrix>(SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx_.get()));
        state_.sparse_starts.assign(dae_.column_starts().begin(), dae_.column_starts().end());
        state_.sparse_rows.assign(dae_.row_indices().begin(), dae_.row_indices().end());
        solver_ = sundials::make_guarded_klu(y_.get(), matrix_->get(), ctx_.get());
        stats_.linear_solver = "klu";
    }

    // The operating point with x' = 0 satisfies the equations at t = 0,
    // and the state a step reaches a corner with satisfies them there (the
    // sources are continuous; only their slopes change), so a start needs no
    // IDACalcIC: only the algebraic unknowns' rates, which the error test's
    // predictor reads (a 1 kHz source behind a resistor would otherwise
    // fail its first steps), are made those of the sources.
    // rates_at: where the algebraic unknowns' rates read the sources' slopes.
    void make_consistent(double t, double rates_at) {
        if (algebraic_.rates(rates_at, y_.data(), yp_.data())) {
            record_history(t);
            check(IDAReInit(ida_.get(), t, y_.get(), yp_.get()), "IDAReInit");
            structure_hint_.clear();
            return;
        }
        structure_hint_ =
            "; the start's algebraic equations did not determine the algebraic unknowns' rates (if a capacitor is "
            "across voltage sources, or an inductor in series with current sources, the network is index 2, which "
            "the nonlinear path does not reduce yet)";
    }

    void set_stop(double t, std::size_t next_break) {
        const double stop = next_break < breakpoints_.size() ? breakpoints_[next_break] : tran_.tstop;
        if (stop > t) check(IDASetStopTime(ida_.get(), stop), "IDASetStopTime");
        stop_time_ = stop > t ? stop : -1.0;
        stop_is_corner_ = true;
    }

    void emit(TransientSink& sink, double t, std::span<const double> x, std::span<const double> xdot,
              double /*reached*/) {
        std::span<const double> integrals(q_.data().data(), quadratures_);
        SolutionView view{t, x, sink.needs_rates() ? xdot : std::span<const double>{}, integrals};
        sink.row(view, at_time(t, &history_));
        ++next_row_;
        ++stats_.rows;
    }

    void record_history(double t) {
        if (!history_.empty()) history_.record(t, y_.data(), yp_.data());
    }

    void emit_interpolated(TransientSink& sink, double t, double reached) {
        const double at = std::min(t, reached);
        check(IDAGetDky(ida_.get(), at, 0, out_.get()), "IDAGetDky");
        check(IDAGetDky(ida_.get(), at, 1, out_rate_.get()), "IDAGetDky");
        if (suppress_algebraic_) {
            if (!algebraic_.project(at, out_.data(), out_rate_.data()))
                throw SimulationError(fmt::format("transient analysis failed at t = {:.9g} s: the algebraic equations "
                                                  "have no solution near the integrated state",
                                                  at));
            if (sink.needs_rates()) algebraic_.rates(at, out_.data(), out_rate_.data());
        }
        std::span<const double> rates;
        if (sink.needs_rates()) rates = out_rate_.data();
        std::span<const double> integrals;
        if (quadratures_ > 0) {
            check(IDAGetQuadDky(ida_.get(), at, 0, q_out_.get()), "IDAGetQuadDky");
            integrals = std::span<const double>(q_out_.data().data(), quadratures_);
        }
        SolutionView view{t, out_.data(), rates, integrals};
        sink.row(view, at_time(t, &history_));
        ++next_row_;
        ++stats_.rows;
    }

    void accumulate_stats() {
        long v = 0;
        if (IDAGetNumSteps(ida_.get(), &v) >= 0) stats_.steps += v;
        if (IDAGetNumResEvals(ida_.get(), &v) >= 0) stats_.residual_evaluations += v;
        if (IDAGetNumJacEvals(ida_.get(), &v) >= 0) stats_.jacobian_evaluations += v;
        if (IDAGetNumErrTestFails(ida_.get(), &v) >= 0) stats_.error_test_failures += v;
        if (IDAGetNumNonlinSolvConvFails(ida_.get(), &v) >= 0) stats_.nonlinear_failures += v;
    }

    static std::string flag_name(int flag) {
        const char* name = IDAGetReturnFlagName(flag);
        std::string text = name != nullptr ? name : "unknown";
        std::free(const_cast<char*>(name));
        return text;
    }

    [[noreturn]] void fail(int flag, const char* call) {
        double t = 0.0;
        IDAGetCurrentTime(ida_.get(), &t);
        std::string detail = !state_.failure.empty() ? state_.failure : state_.ida_message;
        std::string cause = fmt::format("{} returned {}{}{}; {}{}", call, flag_name(flag), detail.empty() ? "" : " (",
                                        detail.empty() ? "" : detail + ")", worst_unknowns(), structure_hint_);
        throw SimulationError(fmt::format("transient analysis failed at t = {:.9g} s: {}", t, cause), t, cause);
    }

    std::string worst_unknowns() {
        sundials::Vector weights(n_, ctx_), errors(n_, ctx_);
        if (IDAGetErrWeights(ida_.get(), weights.get()) < 0 || IDAGetEstLocalErrors(ida_.get(), errors.get()) < 0)
            return "no error estimates available";
        std::vector<std::size_t> order(n_);
        std::iota(order.begin(), order.end(), 0);
        auto w = weights.data();
        auto e = errors.data();
        auto score = [&](std::size_t i) { return std::abs(w[i] * e[i]); };
        std::sort(order.begin(), order.end(), [&](auto a, auto b) { return score(a) > score(b); });
        std::string names;
        for (std::size_t k = 0; k < std::min<std::size_t>(3, n_); ++k)
            names += (k ? ", " : "") + sys_.circuit().unknown_name(static_cast<Unknown>(order[k]));
        return "largest local errors in " + names;
    }

    const MnaSystem& sys_;
    const AnalysisSpec& spec_;
    const TranSpec& tran_;
    NonlinearDae dae_;
    std::size_t n_;
    std::size_t quadratures_;
    sundials::Context ctx_;
    sundials::Vector y_, yp_, out_, out_rate_, id_, atol_, q_, q_out_;
    sundials::IdaMemory ida_;
    CallbackState state_;
    std::unique_ptr<sundials::Matrix> matrix_;
    std::unique_ptr<sundials::LinearSolver> solver_;
    bool dense_ = true;
    std::vector<double> grid_;
    std::vector<double> breakpoints_;
    std::size_t next_row_ = 0;
    std::size_t next_break_ = 0;
    long steps_taken_ = 0;
    double reached_ = 0.0;  // where IDA's last step ended
    bool last_step_at_corner_ = false;
    bool stop_at_rows_ = false;
    bool restart_due_ = false;
    bool event_due_ = false;
    // The stop time IDA has (set_stop's or stop_at_row's), and whether it is a source corner.
    double stop_time_ = -1.0;
    bool stop_is_corner_ = true;
    long max_steps_ = 0;
    std::string structure_hint_;  // why a start could not be made fully consistent
    AlgebraicBlock algebraic_{dae_};
    bool suppress_algebraic_ = false;
    std::vector<int> roots_found_;
    long stats_events_ = 0;
    SignalHistory history_;
    std::deque<double> recent_events_;
    std::string last_event_owner_;
    TransientStats stats_;
};

class SteppedNonlinear final : public SteppedTransient {
public:
    SteppedNonlinear(const MnaSystem& system, const AnalysisSpec& spec, const TransientStart& start,
                     TransientSink& sink, bool stop_at_rows)
        : run_(system, spec), sink_(sink) {
        run_.begin_stepped(start, sink, stop_at_rows);
    }
    double time() const override { return run_.last_row_time(); }
    void advance_to(double t) override { run_.advance_to(t, sink_); }
    void sources_changed() override { run_.restart_on_next_advance(); }

private:
    NonlinearRun run_;
    TransientSink& sink_;
};

}  // namespace

std::unique_ptr<SteppedTransient> start_stepped_nonlinear(const MnaSystem& system, const AnalysisSpec& spec,
                                                          const TransientStart& start, TransientSink& sink,
                                                          bool stop_at_rows) {
    try {
        return std::make_unique<SteppedNonlinear>(system, spec, start, sink, stop_at_rows);
    } catch (const NonlinearNetworkError& e) {
        throw SimulationError(std::string("transient analysis: ") + e.what());
    }
}

TransientStats integrate_nonlinear(const MnaSystem& system, const AnalysisSpec& spec, const TransientStart& start,
                                   TransientSink& sink, const StopRequest* stop) {
    try {
        NonlinearRun run(system, spec);
        return run.execute(start, sink, stop);
    } catch (const NonlinearNetworkError& e) {
        throw SimulationError(std::string("transient analysis: ") + e.what());
    }
}

}  // namespace gravelsim
