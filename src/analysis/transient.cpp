#include "gravelsim/analysis/transient.hpp"

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/sundials/handles.hpp"
#include "ida_driver.hpp"
#include "linear_problem.hpp"
#include "nonlinear_problem.hpp"
#include "modal_transient.hpp"
#include "transient_form.hpp"
#include "transient_runs.hpp"
#include "transient_support.hpp"

namespace gravelsim {
namespace {

// IDAS's error and Newton tests in the max norm on a nonlinear network: an
// RMS norm over thousands of unknowns let the few that move most (the wave
// front of the 1000-mass cubic chain) take sqrt(n / moving) times their own
// tolerance per step: it arrived 8.6e-3 of its peak off, 4.8e-4 with the
// max norm (tools/bench --case cubic1k).
constexpr DriverSettings nonlinear_settings{.max_norm = true};

// A co-simulation's network, its problem and the driver advancing it.
class SteppedRun final : public SteppedTransient {
public:
    SteppedRun(const MnaSystem& system, const AnalysisSpec& spec, TransientStart start, TransientSink& sink,
               bool stop_at_rows) {
        if (system.is_nonlinear()) {
            problem_ = std::make_unique<NonlinearProblem>(system, spec, start);
        } else {
            form_ = std::make_unique<TransientForm>(system);
            if (form_->stateless())
                throw SimulationError("co-simulation needs a network with states (capacitors, inductors, masses, springs)");
            problem_ = std::make_unique<LinearProblem>(system, *form_);
        }
        const DriverSettings settings = system.is_nonlinear() ? nonlinear_settings : DriverSettings{};
        driver_ = start_stepped_problem(system, *problem_, spec, settings, start, sink, stop_at_rows);
    }
    double time() const override { return driver_->time(); }
    void advance_to(double t) override { driver_->advance_to(t); }
    void sources_changed() override { driver_->sources_changed(); }

private:
    std::unique_ptr<TransientForm> form_;
    std::unique_ptr<TransientProblem> problem_;
    std::unique_ptr<SteppedTransient> driver_;
};

}  // namespace

TransientStats run_transient(const MnaSystem& system, const AnalysisSpec& spec, TransientSink& sink,
                             const StopRequest* stop) {
    if (!spec.tran) throw SimulationError("no .tran analysis given");
    if (system.size() == 0) throw SimulationError("the circuit has no unknowns to integrate");
    try {
        // The operating point first, as in ngspice: its failure is the one a user expects to read.
        TransientStart start = initial_state(system, spec);
        if (system.is_nonlinear()) {
            NonlinearProblem problem(system, spec, start);
            TransientStats stats = integrate_problem(system, problem, spec, nonlinear_settings, start, sink, stop);
            const std::vector<std::string> notes = problem.notes();
            stats.notes.insert(stats.notes.begin(), notes.begin(), notes.end());
            stats.warnings.insert(stats.warnings.begin(), start.warnings.begin(), start.warnings.end());
            return stats;
        }
        TransientForm form(system);
        std::string not_modal;
        std::optional<TransientStats> modal;
        if (!form.stateless()) modal = integrate_modally(system, form, spec, start, sink, stop, not_modal);
        if (!modal && spec.options.integrator == IntegratorChoice::modal)
            throw SimulationError("the modal integrator (.options integrator=modal) does not apply: " +
                                  (form.stateless() ? std::string("the network has no states") : not_modal));
        TransientStats stats;
        if (modal) {
            stats = std::move(*modal);
        } else if (form.stateless()) {
            stats = evaluate_without_states(system, form, spec, start, sink, stop);
        } else {
            LinearProblem problem(system, form);
            stats = integrate_problem(system, problem, spec, DriverSettings{}, start, sink, stop);
        }
        if (!modal && !form.stateless()) stats.notes.push_back("modal integrator not used: " + not_modal);
        stats.notes.insert(stats.notes.begin(), form.notes().begin(), form.notes().end());
        stats.warnings.insert(stats.warnings.begin(), start.warnings.begin(), start.warnings.end());
        return stats;
    } catch (const sundials::SundialsError& e) {
        throw SimulationError(std::string("transient analysis: ") + e.what());
    }
}

std::unique_ptr<SteppedTransient> start_stepped_transient(const MnaSystem& system, const AnalysisSpec& spec,
                                                          TransientSink& sink, bool stop_at_rows) {
    if (!spec.tran) throw SimulationError("no .tran analysis given");
    if (system.size() == 0) throw SimulationError("the circuit has no unknowns to integrate");
    try {
        return std::make_unique<SteppedRun>(system, spec, initial_state(system, spec), sink, stop_at_rows);
    } catch (const sundials::SundialsError& e) {
        throw SimulationError(std::string("transient analysis: ") + e.what());
    }
}

std::unique_ptr<SteppedTransient> resume_stepped_transient(const MnaSystem& system, const AnalysisSpec& spec,
                                                           TransientSink& sink, bool stop_at_rows,
                                                           const ResumePoint& from) {
    if (!spec.tran) throw SimulationError("no .tran analysis given");
    if (from.x.size() != system.size() || from.integrals.size() != system.circuit().integrands.size())
        throw SimulationError("the network to resume has other unknowns than the run it goes on from");
    TransientStart start{.x = from.x, .time = from.time, .integrals = from.integrals};
    try {
        return std::make_unique<SteppedRun>(system, spec, std::move(start), sink, stop_at_rows);
    } catch (const sundials::SundialsError& e) {
        throw SimulationError(std::string("transient analysis: ") + e.what());
    }
}

}  // namespace gravelsim
