// The one transient driver: SUNDIALS IDAS integrates a TransientProblem
// (index 1 by construction), started and restarted at every source corner
// and state event from states the problem makes consistent, with every
// output row projected onto the network's algebraic equations. Linear and
// nonlinear networks differ only in their problem (transient_problem.hpp).
#include "ida_driver.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>

#include <fmt/format.h>
#include <idas/idas.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "gravelsim/analysis/signal_history.hpp"
#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/sundials/guarded_klu.hpp"
#include "gravelsim/sundials/handles.hpp"
#include "gravelsim/sundials/limited_newton.hpp"
#include "gravelsim/sundials/serial_kernels.hpp"
#include "peak_tolerance.hpp"
#include "sliding_watch.hpp"

namespace gravelsim {
namespace {

using sundials::check;

// ngspice's reltol bounds each step's truncation error while ngspice also
// caps steps at TSTEP; IDA's rtol bounds the local error of variable-order
// BDF with unbounded steps, which lets phase error build up over hundreds of
// forcing periods. Measured on the half-car network (10 s at 80 Hz), IDA
// needs rtol = reltol * 1e-4 to beat ngspice's accuracy at the same options
// (8e-5 against 2e-4 of the peak), for only ~2x the steps of rtol = reltol.
constexpr double ida_rtol_per_reltol = 1e-4;

// An algebraic unknown's absolute tolerance in IDAS's Newton test, in units
// of vntol or abstol.
constexpr double newton_slack = 1e3;

// How much finer than its own relative tolerance a state may have to be
// resolved for the algebraic unknowns derived from it (a current that is
// the small difference of two node voltages needs it).
constexpr double influence_reach = 1e-3;

// The share of an algebraic unknown's own tolerance that each step may use
// of it through the states it is derived from: its error accumulates over
// the steps (a current through a capacitor, the small difference of two
// node voltages over 3.7 kohm, drifted 1.6e-3 of its peak at 1: difftest
// seed 21257).
constexpr double influence_share = 0.1;

// The influence of the states on the algebraic unknowns is kept for
// networks where it has at most this many entries (a dense k x n map).
constexpr std::size_t max_influence_entries = 2'000'000;

// How far below vntol and abstol a Newton iteration of the problem solves.
constexpr double newton_floor_share = 1e-6;

// Dense LU beats KLU's bookkeeping on tiny systems; above this, sparsity wins.
constexpr std::size_t dense_size_limit = 60;

// IDAS refreshes the Jacobian once c_j = alpha/h has moved by this fraction
// since the last one (its default 0.25) where the Jacobian depends on the
// state. A refresh is one load and one KLU refactor; with c_j up to 25 %
// stale, one step in four of the cubic chain needed a second Newton
// iteration (tools/bench --case cubic1k: 6839 -> 5300 residuals for ~5300
// steps).
constexpr double nonlinear_cj_window = 0.1;

// A nonlinear network's corrector takes at most this many Newton iterations
// per Jacobian (IDAS's default is 4).
constexpr int nonlinear_max_iterations = 8;

// The last few events, to tell a run that crawls because its events recur
// without end (a sliding mode) from one that is merely long.
constexpr std::size_t recent_event_count = 50;

// State shared with the C callbacks through IDA's user-data pointer.
struct CallbackState {
    TransientProblem& problem;
    const SignalHistory* history;
    const Circuit& circuit;
    OriginalView& original;
    std::string failure{};      // message of an exception caught in a callback
    std::string ida_message{};  // the last message IDA's error handler produced
    std::vector<sunindextype> sparse_starts{};
    std::vector<sunindextype> sparse_rows{};
    std::vector<double> values{};  // the Jacobian on the pattern (dense solver)
    std::vector<double> root_z{};  // a projected state, for the root functions
    bool roots_read_projected = true;  // else the roots read IDAS's state as it is
    // Where the last residual was evaluated (IDAS's own vector): the current
    // Newton iterate when the corrector limits its update.
    const double* last_y = nullptr;
    // The source corner IDA is stepping to, and where the sources' slopes
    // before it are read: a step that ends on the corner must see the old
    // slopes there, not the new ones rounding may give at the corner itself
    // (the step before a PULSE edge failed its error test eight times).
    double corner = std::numeric_limits<double>::infinity();
    double corner_reach = 0.0;
    double left_of_corner = 0.0;
    // The error weights' tolerances: they change during the run (each
    // unknown's absolute tolerance follows its peak), which IDASVtolerances
    // cannot do once stepping has begun in SUNDIALS 6.4, so the weights
    // come from weights_callback.
    double rtol = 0;
    std::vector<double> atol{};
    // For each state j, the algebraic unknowns i the output projection
    // derives from it and |dx_i/dx_j|: j's error weight is at least that
    // times i's, so every algebraic unknown is as accurate as its own
    // tolerance asks even where it is a small difference of states.
    std::vector<std::vector<std::pair<int, double>>> influence{};
    // What the influence asks of an algebraic unknown i: its tolerance, but
    // never below peak_tolerance rtol of its peak (SPICE's 1 pA abstol on a
    // 15 mA current, passed on through a gain of 50, asked 2e-14 V of a
    // 0.3 V node); and of a state never below influence_reach rtol of its
    // size, which a Newton solve's rounding can still beat (a tolerance of
    // 64 ulp froze a run at steps of 1e-24 s).
    std::vector<double> influence_floor{};
    std::vector<double> rounding_floor{};
    // The absolute accuracy each unknown's value stands for (atol is what
    // IDAS sees: for an algebraic unknown, only its Newton test does, and
    // the rows are projected exactly anyway, so there it is looser).
    std::vector<double> accuracy{};
};

// Callbacks are no-throw trampolines: an exception is kept and reported as an
// unrecoverable failure (-1), never allowed to unwind through C frames; a
// point where an element cannot be evaluated is recoverable (1): IDAS
// retries with a shorter step.
template <typename Body>
int guarded(CallbackState& state, const char* what, Body&& body) noexcept {
    try {
        body();
        return 0;
    } catch (const RecoverableEvaluationError& e) {
        state.failure = e.what();
        return 1;
    } catch (const std::exception& e) {
        state.failure = e.what();
    } catch (...) {
        state.failure = fmt::format("unknown exception in {}", what);
    }
    return -1;
}

int residual_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    return guarded(*state, "the residual", [&] {
        const auto n = state->problem.size();
        state->last_y = N_VGetArrayPointer(y);
        std::span<const double> z(N_VGetArrayPointer(y), n), zdot(N_VGetArrayPointer(yp), n);
        std::span<double> out(N_VGetArrayPointer(r), n);
        if (std::abs(t - state->corner) <= state->corner_reach) {
            state->problem.read_derivatives_at(state->left_of_corner);
            state->problem.residual(t, state->history, z, zdot, out);
            state->problem.read_derivatives_at(std::nullopt);
        } else {
            state->problem.residual(t, state->history, z, zdot, out);
        }
    });
}

int quadrature_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector q, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    return guarded(*state, "a quadrature", [&] {
        const auto n = state->problem.size();
        std::span<const double> z(N_VGetArrayPointer(y), n);
        const auto& integrands = state->circuit.integrands;
        SolutionView view{t, state->original.values(z), state->original.rates(z, {N_VGetArrayPointer(yp), n}), {}};
        SourceContext ctx{t, state->history};
        double* out = N_VGetArrayPointer(q);
        for (std::size_t i = 0; i < integrands.size(); ++i) out[i] = integrands[i]->value(view, ctx);
    });
}

// Root functions read the algebraic unknowns solved exactly at t: IDAS's
// interpolant of an unknown outside its error test is too coarse to time a
// switch by.
int root_callback(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype* g, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    return guarded(*state, "a root function", [&] {
        const auto n = state->problem.size();
        state->root_z.assign(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n);
        // Where the projection fails (a trial state far off the network), the
        // interpolant itself is the best estimate there is.
        if (state->roots_read_projected &&
            !state->problem.project(t, state->history, state->root_z, {N_VGetArrayPointer(yp), n}))
            state->root_z.assign(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n);
        state->problem.roots(t, state->root_z, {g, state->problem.root_count()});
    });
}

// w_i = 1 / (rtol |y_i| + atol_i), as IDA's own vector tolerances.
int weights_callback(N_Vector y, N_Vector ewt, void* user) noexcept {
    const auto* state = static_cast<const CallbackState*>(user);
    const double* values = N_VGetArrayPointer(y);
    double* weights = N_VGetArrayPointer(ewt);
    for (std::size_t i = 0; i < state->atol.size(); ++i) {
        const double tolerance = state->rtol * std::abs(values[i]) + state->atol[i];
        if (!(tolerance > 0.0)) return -1;
        weights[i] = 1.0 / tolerance;
    }
    for (std::size_t j = 0; j < state->influence.size(); ++j) {
        if (state->influence[j].empty()) continue;
        double asked = weights[j];
        for (const auto& [i, gain] : state->influence[j]) {
            const auto k = static_cast<std::size_t>(i);
            const double own = state->rtol * std::abs(values[k]) + state->accuracy[k];
            asked = std::max(asked, gain / (influence_share * std::max(own, state->influence_floor[k])));
        }
        const double feasible = 1.0 / std::max(state->rounding_floor[j], influence_reach * state->rtol * std::abs(values[j]));
        weights[j] = std::max(weights[j], std::min(asked, feasible));
    }
    return 0;
}

int dense_jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix jac,
                            void* user, N_Vector, N_Vector, N_Vector) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    return guarded(*state, "the Jacobian", [&] {
        TransientProblem& problem = state->problem;
        const auto n = problem.size();
        state->values.resize(problem.nonzeros());
        problem.jacobian(t, cj, {N_VGetArrayPointer(y), n}, {N_VGetArrayPointer(yp), n}, state->values);
        const auto& starts = problem.column_starts();
        const auto& rows = problem.row_indices();
        SUNMatZero(jac);
        for (std::size_t j = 0; j < n; ++j) {
            sunrealtype* column = SUNDenseMatrix_Column(jac, static_cast<sunindextype>(j));
            for (int s = starts[j]; s < starts[j + 1]; ++s) {
                const auto slot = static_cast<std::size_t>(s);
                column[rows[slot]] = state->values[slot];
            }
        }
    });
}

// The pattern is fixed for the run, so KLU keeps its symbolic analysis;
// only the values change.
int sparse_jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix jac,
                             void* user, N_Vector, N_Vector, N_Vector) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    return guarded(*state, "the Jacobian", [&] {
        TransientProblem& problem = state->problem;
        const auto n = problem.size();
        // IDA zeroes the matrix, pattern included, before calling us.
        std::copy(state->sparse_starts.begin(), state->sparse_starts.end(), SUNSparseMatrix_IndexPointers(jac));
        std::copy(state->sparse_rows.begin(), state->sparse_rows.end(), SUNSparseMatrix_IndexValues(jac));
        problem.jacobian(t, cj, {N_VGetArrayPointer(y), n}, {N_VGetArrayPointer(yp), n},
                         {SUNSparseMatrix_Data(jac), problem.nonzeros()});
    });
}

void error_handler(int, const char* module, const char* function, char* message, void* user) noexcept {
    auto* state = static_cast<CallbackState*>(user);
    state->ida_message = fmt::format("{} in {}: {}", module, function, message);
}

struct LinearSolverSetup {
    std::unique_ptr<sundials::Matrix> matrix;
    std::unique_ptr<sundials::LinearSolver> solver;
    std::string name;
};

LinearSolverSetup make_linear_solver(const TransientProblem& problem, SolverChoice choice, sundials::Vector& y,
                                     const sundials::Context& ctx, CallbackState& state) {
    const auto n = static_cast<sunindextype>(problem.size());
    bool dense = choice == SolverChoice::dense ||
                 (choice == SolverChoice::automatic && problem.size() <= dense_size_limit);
    LinearSolverSetup setup;
    if (dense) {
        setup.matrix = std::make_unique<sundials::Matrix>(SUNDenseMatrix(n, n, ctx.get()));
        setup.solver = std::make_unique<sundials::LinearSolver>(SUNLinSol_Dense(y.get(), setup.matrix->get(), ctx.get()));
        setup.name = "dense";
        return setup;
    }
    const auto nnz = static_cast<sunindextype>(std::max<std::size_t>(problem.nonzeros(), 1));
    setup.matrix = std::make_unique<sundials::Matrix>(SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx.get()));
    state.sparse_starts.assign(problem.column_starts().begin(), problem.column_starts().end());
    state.sparse_rows.assign(problem.row_indices().begin(), problem.row_indices().end());
    setup.solver = sundials::make_guarded_klu(y.get(), setup.matrix->get(), ctx.get());
    setup.name = "klu";
    return setup;
}

class Driver {
public:
    Driver(const MnaSystem& sys, TransientProblem& problem, const AnalysisSpec& spec, const DriverSettings& settings)
        : sys_(sys), problem_(problem), form_(problem.form()), spec_(spec), settings_(settings), tran_(*spec.tran),
          n_(problem.size()), n0_(problem.original_size()), quadratures_(sys.circuit().integrands.size()),
          y_(n_, ctx_), yp_(n_, ctx_), out_(n_, ctx_), out_rate_(n_, ctx_), id_(n_, ctx_),
          q_(std::max<std::size_t>(quadratures_, 1), ctx_), q_out_(std::max<std::size_t>(quadratures_, 1), ctx_),
          ida_(ctx_), original_(form_),
          state_{.problem = problem, .history = &history_, .circuit = sys.circuit(), .original = original_} {
        state_.roots_read_projected = problem.roots_read_projected();
        for (const auto& e : sys.circuit().elements()) {
            if (auto d = e->delay_spec()) history_.add_channel(*e, *d->sense, d->delay);
        }
    }

    TransientStats execute(const TransientStart& start, TransientSink& sink, const StopRequest* stop) {
        begin(start, output_grid(tran_), sink, stop);
        advance(sink, stop);
        return finish();
    }

    // Co-simulation: rows only where the caller asks for them (advance_to),
    // and with `stop_at_rows` no step past the last one asked, because the
    // sources (inputs set from outside) may change there.
    void begin_stepped(const TransientStart& start, TransientSink& sink, bool stop_at_rows) {
        stop_at_rows_ = stop_at_rows;
        begin(start, {start.time}, sink, nullptr);
    }
    void advance_to(double t, TransientSink& sink) {
        grid_.push_back(t);
        advance(sink, nullptr);
    }
    void restart_on_next_advance() { restart_due_ = true; }
    [[nodiscard]] double last_row_time() const { return grid_.empty() ? 0.0 : grid_.back(); }

private:
    void begin(const TransientStart& start, std::vector<double> grid, TransientSink& sink, const StopRequest* stop) {
        const std::vector<double>& x0 = start.x;
        const double t0 = start.time;
        grid_ = std::move(grid);
        breakpoints_ = sys_.breakpoints(0.0, tran_.tstop);
        stop_is_source_corner_ = corner_at_stop(sys_, tran_.tstop);
        // A resumed run's first row is its state reached, not an operating point at rest.
        if (t0 == 0.0) held_row_ = operating_point_row(spec_, start);
        set_newton_floor();
        // Delayed sources read the initial state while it is made consistent.
        if (!history_.empty()) {
            if (t0 != 0.0)
                throw SimulationError("a network with delay lines cannot resume after its values change: the new run "
                                      "would not have the delayed signals' history");
            history_.record(0.0, x0, std::vector<double>(n0_, 0.0));
        }
        restart(t0, x0, start.charges);
        record_history(t0, y_.data(), yp_.data());
        previous_restart_ = t0;

        // IDA clones its work vectors from y and y': they carry the norm.
        if (settings_.max_norm) {
            sundials::use_max_error_norm(y_.get());
            sundials::use_max_error_norm(yp_.get());
        }
        void* mem = ida_.get();
        check(IDASetErrHandlerFn(mem, error_handler, &state_), "IDASetErrHandlerFn");
        check(IDAInit(mem, residual_callback, t0, y_.get(), yp_.get()), "IDAInit");
        check(IDASetUserData(mem, &state_), "IDASetUserData");
        rtol_ = spec_.options.reltol * ida_rtol_per_reltol;
        state_.influence = problem_.influence(max_influence_entries);
        // A dummy derivative is a rate: its tolerance in units of the
        // unknown it differentiates means nothing as an accuracy to ask of
        // the states (1e-12 A asked of a current's rate through a 6 nH
        // inductor's 1.6e8 gain held a node to 3.6e-22 V: Newton could not
        // converge, and a network at rest took 5 million steps).
        for (auto& targets : state_.influence)
            std::erase_if(targets, [this](const auto& target) { return static_cast<std::size_t>(target.first) >= n0_; });
        const bool suppress = set_error_test_mask();
        set_tolerances();
        check(IDAWFtolerances(mem, weights_callback), "IDAWFtolerances");
        linear_ = std::make_unique<LinearSolverSetup>(make_linear_solver(problem_, spec_.options.solver, y_, ctx_, state_));
        stats_.linear_solver = linear_->name;
        check(IDASetLinearSolver(mem, linear_->solver->get(), linear_->matrix->get()), "IDASetLinearSolver");
        check(IDASetJacFn(mem, linear_->name == "dense" ? dense_jacobian_callback : sparse_jacobian_callback),
              "IDASetJacFn");
        if (!problem_.constant_jacobian()) {
            check(IDASetDeltaCjLSetup(mem, nonlinear_cj_window), "IDASetDeltaCjLSetup");
            use_limited_newton();
        }
        check(IDASetSuppressAlg(mem, suppress ? SUNTRUE : SUNFALSE), "IDASetSuppressAlg");
        max_steps_ = step_budget(sys_, spec_, output_grid(tran_).size(), breakpoints_.size());
        check(IDASetMaxNumSteps(mem, max_steps_), "IDASetMaxNumSteps");
        // A step longer than the shortest delay would need delayed values
        // from inside the step itself, which the history does not have yet.
        double max_step = tran_.tmax.value_or(0.0);
        // A law that holds no charge is invisible to the error test: steps
        // longer than the output step leapt a rectifier's whole conduction
        // window at a sine's crest (its 27 uF reservoir left 3.8 V low, the
        // diode read at 1e21 A on the crest's row: difftest nonlinear-heldout
        // seed 43). SPICE bounds the step by min(tstep, span / 50) unless
        // told otherwise; so do networks whose Jacobian moves.
        if (!tran_.tmax && !problem_.constant_jacobian() && tran_.tstep > 0)
            max_step = std::min(tran_.tstep, (tran_.tstop - tran_.tstart) / 50.0);
        if (!history_.empty()) max_step = max_step > 0 ? std::min(max_step, history_.shortest_delay()) : history_.shortest_delay();
        if (max_step > 0) check(IDASetMaxStep(mem, max_step), "IDASetMaxStep");
        if (problem_.root_count() > 0) {
            check(IDARootInit(mem, static_cast<int>(problem_.root_count()), root_callback), "IDARootInit");
            roots_found_.assign(problem_.root_count(), 0);
        }
        if (quadratures_ > 0) {
            // A resumed run's integrals go on from where they were.
            if (start.integrals.size() == quadratures_) std::copy(start.integrals.begin(), start.integrals.end(), q_.data().begin());
            check(IDAQuadInit(mem, quadrature_callback, q_.get()), "IDAQuadInit");
            // The integrals (displacements, energies) have an error test of
            // their own: without it a free mass under a constant force, whose
            // velocity IDA integrates exactly with ever longer first-order
            // steps, gets a displacement 30-45 % off. The absolute floor
            // 1e-3 * vntol (1 nm at default) was measured on the study's half
            // car: passive zc within 2.8e-5, the active car's micrometre zc
            // within 5.3e-4 of a tight reference; a tighter floor only added
            // steps and made that drift worse.
            check(IDAQuadSStolerances(mem, spec_.options.reltol * ida_rtol_per_reltol, 1e-3 * spec_.options.vntol),
                  "IDAQuadSStolerances");
            check(IDASetQuadErrCon(mem, SUNTRUE), "IDASetQuadErrCon");
        }
        check(IDASetInitStep(mem, initial_step(t0)), "IDASetInitStep");

        if (stop != nullptr) stop->note_span(tran_.tstop);
        throw_if_stopped(stop, t0);
        while (next_row_ < grid_.size() && grid_[next_row_] <= t0) emit_current(sink, t0);

        next_break_ = t0 == 0.0 ? 0 : next_corner_after(breakpoints_, 0, t0, tran_.tstop);
        set_stop(t0, next_break_);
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
                if (cross_roots() || resting_on_a_root()) restart_after_event();
            } else if (restart_due_) {
                restart_here();
            }
            if (stop_at_rows_) stop_at_row();
            double reached = 0.0;
            int flag = IDASolve(mem, tran_.tstop, &reached, y_.get(), yp_.get(), IDA_ONE_STEP);
            if (flag < 0) fail(flag, "IDASolve");
            reached_ = reached;
            record_history(reached, y_.data(), yp_.data());
            follow_peaks();
            last_step_at_corner_ = flag == IDA_TSTOP_RETURN && stop_is_corner_;
            emit_covered(sink);
            // Both stops come once the step's rows are out, so a kept partial
            // table has every row up to the time reached.
            // IDASetMaxNumSteps limits the steps of one IDASolve call, and in
            // IDA_ONE_STEP mode every call is one step: the run counts them.
            if (++steps_taken_ > max_steps_) {
                std::string reason = fmt::format("it needs more than {} steps ({}); {}", max_steps_,
                                                 spec_.options.max_steps_given ? ".options maxsteps"
                                                                               : "the run's step budget; .options maxsteps raises it",
                                                 worst_unknowns());
                if (events_ > 0) reason += fmt::format("; {} switching events located so far", events_);
                reason += recurring_events_hint(reached);
                throw SimulationError(fmt::format("transient analysis stopped at t = {:.9g} s: {}", reached, reason),
                                      reached, reason);
            }
            // One relaxed atomic load per step.
            step_done(stop, reached);
            // The event's or the corner's restart, once more rows are asked
            // for (none is needed after the last); at a corner the restart is
            // at low order so the kink is not smeared.
            if (flag == IDA_ROOT_RETURN) event_due_ = true;
            else if (last_step_at_corner_) restart_due_ = true;
        }
    }

    // The rows the last step reached; at a corner (IDA stopped there) the
    // rows there are the left limit.
    void emit_covered(TransientSink& sink) {
        const double tolerance = corner_tolerance(tran_.tstop);
        const double last_row = last_step_at_corner_ ? reached_ + tolerance : reached_;
        while (next_row_ < grid_.size() && grid_[next_row_] <= last_row)
            emit_interpolated(sink, grid_[next_row_], last_step_at_corner_ && grid_[next_row_] >= reached_ - tolerance,
                              reached_);
    }

    TransientStats finish() {
        accumulate_stats();
        if (stats_.linear_solver == "klu") note_repivots(sundials::klu_guard_stats(linear_->solver->get()), stats_);
        if (newton_ && (newton_->refreshes() > 0 || newton_->limited() > 0))
            stats_.notes.push_back(fmt::format("the corrector refreshed a slow Jacobian {} time{} and limited {} junction "
                                               "update{}",
                                               newton_->refreshes(), newton_->refreshes() == 1 ? "" : "s",
                                               newton_->limited(), newton_->limited() == 1 ? "" : "s"));
        if (unprojected_rows_ > 0)
            stats_.notes.push_back(fmt::format("{} output row{} between steps kept the integrator's interpolant: the "
                                               "algebraic equations' Newton did not converge there",
                                               unprojected_rows_, unprojected_rows_ == 1 ? "" : "s"));
        if (jump_count_ > 1)
            stats_.warnings.push_back(fmt::format("the sources forced state jumps at {} instants in all (see above)",
                                                  jump_count_));
        if (events_ > 0)
            stats_.notes.push_back(fmt::format("{} switching event{} located, the integrator restarted at each", events_,
                                               events_ == 1 ? "" : "s"));
        if (sliding_) {
            for (auto& note : sliding_->notes([this](std::size_t k) { return problem_.root_owner_name(k); }, reached_))
                stats_.notes.push_back(std::move(note));
        }
        return stats_;
    }

    // The state after the corner (or the inputs' change) IDA stopped at,
    // consistent with the sources there, and IDA restarted from it.
    void restart_here() {
        restart_due_ = false;
        const double reached = reached_;
        next_break_ = next_corner_after(breakpoints_, next_break_, reached, tran_.tstop);
        // The restart takes the sources' slopes from after the corner:
        // at the corner itself rounding can put a waveform in the piece
        // before it (PULSE's TD + TR, tested as t - TD < TR), and a
        // restart with the old slope failed its first steps' error
        // test, then went on at first order (difftest seed 11107).
        reinitialise(reached, right_of_corner(reached, next_stop(next_break_)));
    }

    // A switch changed state at the time reached: the states carry on, the
    // algebraic unknowns jump to the new network's values, and IDAS
    // restarts at low order with fresh pivots. An event on a source corner
    // (a B source's kink where a PULSE ends) is that corner's restart too.
    void restart_after_event() {
        ++events_;
        const double reached = reached_;
        const bool on_corner = next_break_ < breakpoints_.size() &&
                               std::abs(breakpoints_[next_break_] - reached) <= corner_tolerance(tran_.tstop);
        next_break_ = next_corner_after(breakpoints_, next_break_, reached, tran_.tstop);
        restart_due_ = false;
        if (linear_->name == "klu") sundials::klu_repivot_next(linear_->solver->get(), linear_->matrix->get());
        reinitialise(reached, on_corner ? std::optional<double>(right_of_corner(reached, next_stop(next_break_)))
                                        : std::nullopt);
    }

    // A nonlinear network's corrector: SPICE's junction limiting on every
    // update, and a fresh Jacobian where an old one converges slowly
    // (limited_newton.hpp), with a few more iterations than IDAS's three.
    void use_limited_newton() {
        sundials::LimitedNewtonOptions options;
        options.limit = [this](N_Vector, N_Vector delta) {
            if (state_.last_y == nullptr) return false;
            limit_old_.assign(state_.last_y, state_.last_y + n_);
            limit_new_ = limit_old_;
            double* d = N_VGetArrayPointer(delta);
            for (std::size_t i = 0; i < n_; ++i) limit_new_[i] += d[i];
            if (!problem_.limit_update(limit_old_, limit_new_)) return false;
            for (std::size_t i = 0; i < n_; ++i) d[i] = limit_new_[i] - limit_old_[i];
            return true;
        };
        newton_ = std::make_unique<sundials::LimitedNewton>(y_.get(), ctx_, std::move(options));
        check(IDASetNonlinearSolver(ida_.get(), newton_->get()), "IDASetNonlinearSolver");
        check(IDASetMaxNonlinIters(ida_.get(), nonlinear_max_iterations), "IDASetMaxNonlinIters");
    }

    // The elements' new modes at the roots just returned, at the projected
    // state there; a root whose crossings alternate within a tiny interval
    // (SlidingWatch) enters its element's sliding mode instead. True if the
    // run must restart.
    bool cross_roots() {
        const std::size_t n = problem_.size();
        const auto y = y_.data().first(n);
        std::vector<double> z(y.begin(), y.end());
        if (!problem_.project(reached_, state_.history, z, yp_.data().first(n))) z.assign(y.begin(), y.end());
        if (!sliding_) sliding_.emplace(problem_.root_count(), chatter_interval());
        bool restart = false;
        for (std::size_t k = 0; k < roots_found_.size(); ++k) {
            if (roots_found_[k] == 0) continue;
            if (!sliding_->crossed(k, reached_, roots_found_[k])) continue;
            if (problem_.slide(k, reached_, z)) {
                sliding_->entered(k, reached_);
                roots_found_[k] = 0;  // the sliding mode replaces the crossing's new side
                restart = true;
            }
        }
        return problem_.cross_roots(roots_found_, reached_, z) || restart;
    }

    // Crossings of one root that alternate within this interval chatter:
    // the recurring-events hint's scale.
    double chatter_interval() const { return 1e-6 * std::max(tran_.tstop, 1e-300); }

    // Whether a root function is exactly zero at the root just returned (a
    // B expression's abs() of a source that stays at 0): IDAS cannot step on
    // from there without a restart ("root found at and very near t"), even
    // where the law only bends.
    bool resting_on_a_root() {
        std::vector<double> g(problem_.root_count());
        if (root_callback(reached_, y_.get(), yp_.get(), g.data(), &state_) != 0) return true;
        return std::any_of(g.begin(), g.end(), [](double v) { return v == 0.0; });
    }

    // IDAS restarted at t from the problem's consistent state there, with
    // the sources read at `sources_at` (just after a corner).
    void reinitialise(double t, std::optional<double> sources_at) {
        void* mem = ida_.get();
        accumulate_stats();
        // The integrals at t before IDAReInit: a root return's t lies inside
        // the last step, whose end IDAS's own quadratures are at.
        if (quadratures_ > 0) {
            double tq = 0.0;
            check(IDAGetQuad(mem, &tq, q_.get()), "IDAGetQuad");
        }
        if (sources_at) problem_.read_values_and_derivatives_at(*sources_at);
        restart(t, original_.values(y_.data()));
        const double first_step = initial_step(t);
        problem_.read_derivatives_at(std::nullopt);
        previous_restart_ = t;
        record_history(t, y_.data(), yp_.data());
        check(IDAReInit(mem, t, y_.get(), yp_.get()), "IDAReInit");
        check(IDASetInitStep(mem, first_step), "IDASetInitStep");
        if (quadratures_ > 0) check(IDAQuadReInit(mem, q_.get()), "IDAQuadReInit");
        set_stop(t, next_break_);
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

    // The problem's own Newton iterations solve to a millionth of vntol
    // (voltages) or abstol (currents): far below anything IDAS resolves.
    void set_newton_floor() {
        std::vector<double> floor(n_);
        for (std::size_t i = 0; i < n_; ++i) {
            const bool node = sys_.circuit().is_node(static_cast<Unknown>(tolerance_source(i)));
            floor[i] = newton_floor_share * (node ? spec_.options.vntol : spec_.options.abstol) / time_scale(i);
        }
        problem_.set_newton_floor(floor);
    }

    // Each unknown's absolute tolerance is vntol (voltages) or abstol
    // (currents), but never more than peak_tolerance * rtol of the largest
    // magnitude the unknown has had (floored at 10 vntol and 1000 abstol):
    // a 0.1 mV node is then resolved to its own scale, instead of drowning
    // in a tolerance of 1 % of its size. The tolerances follow the peaks as
    // they grow.
    void set_tolerances() {
        const double rtol = spec_.options.reltol * ida_rtol_per_reltol;
        base_atol_.resize(n_);
        floor_.resize(n_);
        time_scale_.resize(n_);
        for (std::size_t i = 0; i < n_; ++i) {
            const bool node = sys_.circuit().is_node(static_cast<Unknown>(tolerance_source(i)));
            base_atol_[i] = node ? spec_.options.vntol : spec_.options.abstol;
            time_scale_[i] = time_scale(i);
            floor_[i] = node ? voltage_floor_in_vntol * spec_.options.vntol : current_floor_in_abstol * spec_.options.abstol;
        }
        read_by_laws_ = problem_.read_by_laws();
        peaks_.assign(n_, 0.0);
        tuned_peaks_.assign(n_, 0.0);
        auto y = y_.data();
        for (std::size_t i = 0; i < n_; ++i) peaks_[i] = std::abs(y[i]);
        apply_tolerances(rtol);
    }

    void apply_tolerances(double rtol) {
        state_.rtol = rtol;
        state_.atol.resize(n_);
        state_.accuracy.resize(n_);
        state_.influence_floor.resize(n_);
        state_.rounding_floor.resize(n_);
        for (std::size_t i = 0; i < n_; ++i) {
            const double scaled = peak_factor(peaks_[i], floor_[i]) * rtol * std::max(peaks_[i], floor_[i]);
            state_.accuracy[i] = std::min(base_atol_[i], scaled);
            // An algebraic unknown's Newton correction stops at the rounding
            // of its equation's terms (a 1e-13 A current beside 250 A of
            // capacitor currents: 2.5 million convergence failures).
            // A nonlinear network's Newton is not exact in one iteration, and an
            // algebraic unknown a law reads, solved only to the slack, passes
            // its error through the law into what it drives (a source node's
            // 1e-3 V under a diode made the capacitor it charges drift 1e-2 of
            // its peak); the others keep the slack, which the rounding of an
            // ill-conditioned row (a source current 1e10 times its residual)
            // would otherwise not let Newton meet.
            state_.atol[i] = tested_[i] != 0.0 ? state_.accuracy[i]
                             : read_by_laws_[i] ? state_.accuracy[i] / time_scale_[i]
                                                : newton_slack * base_atol_[i] / time_scale_[i];
            state_.influence_floor[i] = scaled;
            state_.rounding_floor[i] = std::max(influence_reach * rtol * peaks_[i], 1e-300);
            tuned_peaks_[i] = peaks_[i];
        }
    }

    // After an accepted step: retune once some peak has doubled while its
    // tolerance is still below the base one.
    void follow_peaks() {
        auto y = y_.data();
        bool retune = false;
        for (std::size_t i = 0; i < n_; ++i) {
            const double v = std::abs(y[i]);
            if (v <= peaks_[i]) continue;
            peaks_[i] = v;
            if (v > 2.0 * std::max(tuned_peaks_[i], floor_[i])) retune = true;
        }
        if (retune) apply_tolerances(rtol_);
    }

    // A dummy derivative is in units per second: its rounding grows as 1/L
    // (a 60 nH inductor's current rate), so its Newton tolerance is the
    // unknown's over a thousandth of the output step.
    double time_scale(std::size_t i) const { return i >= n0_ ? 1e-3 * tran_.tstep : 1.0; }

    // The unknown whose kind (voltage or current) sets unknown i's
    // tolerance: i itself, or for a dummy derivative the unknown it differentiates.
    std::size_t tolerance_source(std::size_t i) const {
        const auto& dummy = form_.dummy_of();
        while (i >= n0_) {
            auto it = std::find(dummy.begin(), dummy.end(), static_cast<int>(i));
            i = static_cast<std::size_t>(it - dummy.begin());
        }
        return i;
    }

    // Which unknowns the error test covers. Algebraic unknowns follow the
    // states exactly (every output row is projected onto the network), so
    // testing them only costs steps, except where something reads them
    // between steps: the signals a delay line senses, whose history must
    // resolve them. Returns whether any unknown is left out.
    bool set_error_test_mask() {
        std::vector<double> tested = problem_.differential();
        for (const auto& e : sys_.circuit().elements()) {
            auto d = e->delay_spec();
            if (!d) continue;
            for (const auto& [u, factor] : d->sense->terms)
                if (u != ground && factor != 0.0) tested[static_cast<std::size_t>(u)] = 1.0;
        }
        for (std::size_t i = sys_.circuit().error_tested_unknowns; i < n0_; ++i) tested[i] = 0.0;
        tested_ = tested;
        std::copy(tested.begin(), tested.end(), id_.data().begin());
        check(IDASetId(ida_.get(), id_.get()), "IDASetId");
        const bool any_tested = std::any_of(tested.begin(), tested.end(), [](double d) { return d != 0.0; });
        const bool any_untested = std::any_of(tested.begin(), tested.end(), [](double d) { return d == 0.0; });
        return any_tested && any_untested;
    }

    // The first step after a (re)start at t: where backward Euler's local
    // error, h^2/2 |z''|, meets the tolerance (weighted as the error test
    // weighs it), so that a fast transient the start excites (a 1 ns RL under
    // a 0.1 ms grid) is not entered with a step 10^5 times too long, which
    // ten halvings cannot repair. IDA's own first guess is a fraction of the
    // whole span; 1e-4 tstep remains the longest first step.
    double initial_step(double t) {
        double h = 1e-4 * tran_.tstep;
        if (tran_.tmax) h = std::min(h, *tran_.tmax);
        std::vector<double> zddot(n_);
        if (!problem_.second_rates(t, &history_, y_.data(), yp_.data(), zddot)) return h;
        sundials::Vector ewt(n_, ctx_);
        if (weights_callback(y_.get(), ewt.get(), &state_) != 0) return h;
        auto w = ewt.data();
        double sum = 0.0;
        std::size_t counted = 0;
        for (std::size_t i = 0; i < n_; ++i) {
            if (id_.data()[i] == 0.0) continue;  // as the error test
            const double e = zddot[i] * w[i];
            sum += e * e;
            ++counted;
        }
        if (counted == 0 || !(sum > 0.0) || !std::isfinite(sum)) return h;
        const double norm = std::sqrt(sum / static_cast<double>(counted));
        return std::min(h, 0.5 * std::sqrt(2.0 / norm));
    }

    double next_stop(std::size_t next_break) const {
        return next_break < breakpoints_.size() ? breakpoints_[next_break] : tran_.tstop;
    }

    void set_stop(double t, std::size_t next_break) {
        double stop = next_break < breakpoints_.size() ? breakpoints_[next_break] : tran_.tstop;
        if (stop > t) check(IDASetStopTime(ida_.get(), stop), "IDASetStopTime");
        stop_time_ = stop > t ? stop : -1.0;
        stop_is_corner_ = true;
        // tstop is a corner of its own where a source has one there: the
        // last step too must arrive with the slopes from before it.
        const bool corner = next_break < breakpoints_.size() || stop_is_source_corner_;
        state_.corner = corner ? stop : std::numeric_limits<double>::infinity();
        state_.corner_reach = corner_tolerance(tran_.tstop);
        state_.left_of_corner = left_of_corner(stop, t);
    }

    void record_history(double t, std::span<const double> y, std::span<const double> yp) {
        if (history_.empty()) return;
        history_.record(t, original_.values(y), original_.rates(y, yp));
    }

    // The state just after t, consistent with the network and the sources there.
    void restart(double t, std::span<const double> x_before, std::span<const double> charges = {}) {
        std::vector<double> before(x_before.begin(), x_before.end());  // x_before may view y_
        std::vector<int> jumped = problem_.restart(t, &history_, before, y_.data(), yp_.data(), charges);
        if (jumped.empty()) return;
        if (jump_count_++ == 0) stats_.warnings.push_back(jump_warning(sys_.circuit(), t, jumped));
    }

    void emit_current(TransientSink& sink, double t) {
        if (!held_row_.empty()) {
            std::vector<double> at_rest(n0_, 0.0);
            SolutionView view{t, held_row_, at_rest, std::span<const double>(q_.data().data(), quadratures_)};
            sink.row(view, SourceContext{t, &history_});
            ++next_row_;
            ++stats_.rows;
            return;
        }
        std::span<const double> z = y_.data();
        // Every integral starts at zero: displacements are measured from the initial position.
        SolutionView view{t, original_.values(z), sink.needs_rates() ? original_.rates(z, yp_.data()) : std::span<const double>{},
                          std::span<const double>(q_.data().data(), quadratures_)};
        sink.row(view, SourceContext{t, &history_});
        ++next_row_;
        ++stats_.rows;
    }

    // A row at a corner reads the sources' slopes from before it.
    void emit_interpolated(TransientSink& sink, double t, bool at_corner, double reached) {
        const double at = std::min(t, reached);
        if (at_corner) problem_.read_derivatives_at(left_of_corner(reached, previous_restart_));
        check(IDAGetDky(ida_.get(), at, 0, out_.get()), "IDAGetDky");
        // A nonlinear network's projection reads the states' rates.
        const bool rates_read = sink.needs_rates() || !problem_.constant_jacobian();
        if (rates_read) check(IDAGetDky(ida_.get(), at, 1, out_rate_.get()), "IDAGetDky");
        // A row between steps is the interpolant projected onto the
        // algebraic equations. Where that Newton does not converge (a
        // floating subnetwork held by junction leakage is ill-conditioned far
        // beyond the rounding it can reach) the interpolant stands: the
        // integrator's steps on either side met the equations and its error test.
        interpolant_.assign(out_.data().begin(), out_.data().end());
        if (!problem_.project(at, &history_, out_.data(), problem_.constant_jacobian() ? std::span<const double>{} : out_rate_.data())) {
            std::copy(interpolant_.begin(), interpolant_.end(), out_.data().begin());
            ++unprojected_rows_;
        }
        std::span<const double> rates;
        if (sink.needs_rates()) {
            problem_.project_rates(at, &history_, out_.data(), out_rate_.data());
            rates = original_.rates(out_.data(), out_rate_.data());
        }
        std::span<const double> integrals;
        if (quadratures_ > 0) {
            check(IDAGetQuadDky(ida_.get(), t, 0, q_out_.get()), "IDAGetQuadDky");
            integrals = std::span<const double>(q_out_.data().data(), quadratures_);
        }
        if (at_corner) problem_.read_derivatives_at(std::nullopt);
        SolutionView view{t, original_.values(out_.data()), rates, integrals};
        sink.row(view, SourceContext{t, &history_});
        ++next_row_;
        ++stats_.rows;
    }

    void remember_event(double t) {
        for (std::size_t k = 0; k < roots_found_.size(); ++k)
            if (roots_found_[k] != 0) last_event_owner_ = problem_.root_owner_name(k);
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

    void accumulate_stats() {
        long v = 0;
        if (IDAGetNumSteps(ida_.get(), &v) >= 0) stats_.steps += v;
        if (IDAGetNumResEvals(ida_.get(), &v) >= 0) stats_.residual_evaluations += v;
        if (IDAGetNumJacEvals(ida_.get(), &v) >= 0) stats_.jacobian_evaluations += v;
        if (IDAGetNumErrTestFails(ida_.get(), &v) >= 0) stats_.error_test_failures += v;
        if (IDAGetNumNonlinSolvConvFails(ida_.get(), &v) >= 0) stats_.nonlinear_failures += v;
    }

    [[noreturn]] void fail(int flag, const char* call) {
        double t = 0.0;
        IDAGetCurrentTime(ida_.get(), &t);
        const char* flag_name = IDAGetReturnFlagName(flag);
        std::string reason = flag_name != nullptr ? flag_name : "unknown";
        std::free(const_cast<char*>(flag_name));
        std::string detail = !state_.failure.empty() ? state_.failure : state_.ida_message;
        std::string cause = fmt::format("{} returned {}{}{}; {}", call, reason, detail.empty() ? "" : " (",
                                        detail.empty() ? "" : detail + ")", worst_unknowns());
        throw SimulationError(fmt::format("transient analysis failed at t = {:.9g} s: {}", t, cause), t, cause);
    }

    std::string unknown_name(std::size_t i) const {
        if (i < n0_) return sys_.circuit().unknown_name(static_cast<Unknown>(i));
        const auto& dummy = form_.dummy_of();
        auto it = std::find(dummy.begin(), dummy.end(), static_cast<int>(i));
        return "d/dt " + unknown_name(static_cast<std::size_t>(it - dummy.begin()));
    }

    // The unknowns whose estimated local errors weigh most against their tolerances.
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
        for (std::size_t k = 0; k < std::min<std::size_t>(3, n_); ++k) names += (k ? ", " : "") + unknown_name(order[k]);
        return "largest local errors in " + names;
    }

    const MnaSystem& sys_;
    TransientProblem& problem_;
    const TransientForm& form_;
    const AnalysisSpec& spec_;
    DriverSettings settings_;
    const TranSpec& tran_;
    std::size_t n_;
    std::size_t n0_;
    std::size_t quadratures_;
    sundials::Context ctx_;
    sundials::Vector y_, yp_, out_, out_rate_, id_, q_, q_out_;
    sundials::IdaMemory ida_;
    SignalHistory history_;
    OriginalView original_;
    CallbackState state_;
    std::vector<double> grid_;
    std::vector<double> breakpoints_;
    std::size_t next_row_ = 0;
    std::size_t next_break_ = 0;
    long steps_taken_ = 0;
    double reached_ = 0.0;  // where IDA's last step ended
    bool last_step_at_corner_ = false;
    bool stop_is_source_corner_ = false;  // a source has a corner at tstop itself
    std::unique_ptr<LinearSolverSetup> linear_;
    std::unique_ptr<sundials::LimitedNewton> newton_;
    std::vector<double> limit_old_, limit_new_;
    bool stop_at_rows_ = false;
    bool restart_due_ = false;
    bool event_due_ = false;
    // The stop time IDA has (set_stop's or stop_at_row's), and whether it is a source corner.
    double stop_time_ = -1.0;
    bool stop_is_corner_ = true;
    std::vector<double> held_row_;
    double previous_restart_ = 0.0;
    long max_steps_ = 0;
    int jump_count_ = 0;
    std::vector<double> interpolant_;
    long unprojected_rows_ = 0;
    double rtol_ = 0;
    std::vector<double> base_atol_, floor_, peaks_, tuned_peaks_, tested_, time_scale_;
    std::vector<bool> read_by_laws_;
    std::vector<int> roots_found_;
    long events_ = 0;
    std::deque<double> recent_events_;
    std::string last_event_owner_;
    std::optional<SlidingWatch> sliding_;  // once the first event comes
    TransientStats stats_;
};

class SteppedDriver final : public SteppedTransient {
public:
    SteppedDriver(const MnaSystem& system, TransientProblem& problem, const AnalysisSpec& spec,
                  const DriverSettings& settings, const TransientStart& start, TransientSink& sink, bool stop_at_rows)
        : driver_(system, problem, spec, settings), sink_(sink) {
        driver_.begin_stepped(start, sink, stop_at_rows);
    }
    double time() const override { return driver_.last_row_time(); }
    void advance_to(double t) override { driver_.advance_to(t, sink_); }
    void sources_changed() override { driver_.restart_on_next_advance(); }

private:
    Driver driver_;
    TransientSink& sink_;
};

}  // namespace

TransientStats integrate_problem(const MnaSystem& system, TransientProblem& problem, const AnalysisSpec& spec,
                                 const DriverSettings& settings, const TransientStart& start, TransientSink& sink,
                                 const StopRequest* stop) {
    Driver driver(system, problem, spec, settings);
    return driver.execute(start, sink, stop);
}

std::unique_ptr<SteppedTransient> start_stepped_problem(const MnaSystem& system, TransientProblem& problem,
                                                        const AnalysisSpec& spec, const DriverSettings& settings,
                                                        const TransientStart& start, TransientSink& sink,
                                                        bool stop_at_rows) {
    return std::make_unique<SteppedDriver>(system, problem, spec, settings, start, sink, stop_at_rows);
}

}  // namespace gravelsim
