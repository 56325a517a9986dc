#pragma once
#include <memory>
#include <string>
#include <vector>

#include "gravelsim/circuit/analysis_spec.hpp"
#include "gravelsim/circuit/probe.hpp"
#include "gravelsim/mna/mna_system.hpp"

namespace gravelsim {

class StopRequest;

// Receives the solution at every output-grid time, in order.
class TransientSink {
public:
    virtual ~TransientSink() = default;
    virtual void row(const SolutionView& solution, const SourceContext& ctx) = 0;
    // False lets the integrator skip interpolating x'(t) for every row.
    [[nodiscard]] virtual bool needs_rates() const { return true; }
    // The MNA unknowns (values and rates) its rows read, or nullopt when it
    // may read any: the modal integrator computes only these, and leaves
    // the others NaN.
    [[nodiscard]] virtual std::optional<ReadSet> reads(std::size_t /*unknowns*/) const { return std::nullopt; }
};

struct TransientStats {
    long steps = 0;
    long residual_evaluations = 0;
    long jacobian_evaluations = 0;
    long error_test_failures = 0;
    long nonlinear_failures = 0;
    std::size_t rows = 0;
    std::string linear_solver;  // "dense", "klu", or "none" for a network without states
    // How the equations were reduced before integrating them (for --stats).
    std::vector<std::string> notes;
    // Worth telling every user: a state forced to jump at the start.
    std::vector<std::string> warnings;
};

// Integrates G x + C x' = B(t) with SUNDIALS IDAS from t = 0 to tstop and
// hands the sink rows at tstart, tstart + tstep, ..., tstop, interpolated
// from the integrator's dense output (IDAGetDky), never by forcing steps.
// Throws SimulationError with the time reached, IDA's reason and the
// unknowns with the largest local errors (and reached()/reason() set).
// With `stop`, a request made from another thread ends the run after the
// current step by throwing Interrupted; the rows handed over stay valid.
TransientStats run_transient(const MnaSystem& system, const AnalysisSpec& spec, TransientSink& sink,
                             const StopRequest* stop = nullptr);

// A transient advanced by its caller, an FMU's co-simulation master, one
// communication step at a time, with the same integrator and tolerances as
// run_transient.
class SteppedTransient {
public:
    virtual ~SteppedTransient() = default;
    // The time of the last row handed over.
    [[nodiscard]] virtual double time() const = 0;
    // Integrates to t > time() (at most the .tran stop time) and hands the
    // sink the row at t. Throws SimulationError as run_transient does.
    virtual void advance_to(double t) = 0;
    // The sources changed at time() (the importer set new inputs): the next
    // advance restarts the integration there, from the state reached.
    virtual void sources_changed() = 0;
};

// Starts at t = 0 from the operating point (or UIC) and hands `sink` the row
// at 0; spec.tran->tstop bounds every advance. With `stop_at_rows` (the
// sources may change at every row) no step crosses the last row asked for;
// without it rows are interpolated, exactly as run_transient's. Networks
// without states are refused (SimulationError), for now.
std::unique_ptr<SteppedTransient> start_stepped_transient(const MnaSystem& system, const AnalysisSpec& spec,
                                                          TransientSink& sink, bool stop_at_rows);

// Where a co-simulation stood when its network's values changed (a tunable
// parameter set between steps): the time, the unknowns there (in the
// system's own numbering) and the running integrals of the .print probes.
struct ResumePoint {
    double time = 0.0;
    std::vector<double> x;
    std::vector<double> integrals;
};

// Starts `system` (another elaboration of the same network, with other
// values) at `from`: the states carried over, the rest made consistent
// there, the integration restarted at low order; hands `sink` the row at
// from.time. Refused (SimulationError) for networks with delay lines, whose
// history the new run would not have.
std::unique_ptr<SteppedTransient> resume_stepped_transient(const MnaSystem& system, const AnalysisSpec& spec,
                                                           TransientSink& sink, bool stop_at_rows,
                                                           const ResumePoint& from);

// The output grid of a .tran card.
std::vector<double> output_grid(const TranSpec& tran);

}  // namespace gravelsim
