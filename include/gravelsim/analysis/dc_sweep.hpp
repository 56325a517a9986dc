#pragma once
#include <functional>
#include <span>
#include <vector>

#include "gravelsim/circuit/analysis_spec.hpp"
#include "gravelsim/mna/mna_system.hpp"

namespace gravelsim {

// The values of one .dc axis exactly as ngspice lays them out (dctrcurv.c):
// accumulated from START by repeated addition of STEP, and ended once past
// STOP by more than 1e3 machine epsilons, so both programs solve at the same
// points to the last bit.
std::vector<double> dc_sweep_values(const DcAxis& axis);

class DcSink {
public:
    virtual ~DcSink() = default;
    // One point of the sweep, in ngspice's order (the first axis fastest):
    // `sweep` holds each source axis's value (the first first), `x` the
    // solution, `ctx` the context the probes read it in (the swept sources),
    // `system` the network it solves (a new one wherever a TEMP or PARAM axis
    // moves: its probes, not the first network's, read the solution).
    virtual void row(std::span<const double> sweep, const SolutionView& x, const SourceContext& ctx,
                     const MnaSystem& system) = 0;
};

// The network at one point of the axes that are spent when the elements are
// built (TEMP, PARAM): values[a] is axis a's value, the source axes' entries
// unused. run_dc calls it whenever those values change, and holds the
// reference only until its next call. Throws on a point it cannot build.
using DcNetworkAt = std::function<const MnaSystem&(std::span<const double> values)>;

// The DC transfer curve: at each point the swept sources hold their values
// and the network's DC operating point is solved (capacitors open, inductors
// shorted), a nonlinear network's Newton starting from the solution at the
// previous point of the same inner sweep (at the first point of an inner
// sweep, from the first point of the previous one). A TEMP or PARAM axis
// takes its networks from `network_at` (SimulationError without one); the
// previous solution carries over to the next network when its unknowns are
// named alike, which re-elaborating one netlist keeps.
// Throws SimulationError naming the point where a solution fails.
void run_dc(const MnaSystem& system, const DcSpec& spec, DcSink& sink, const DcNetworkAt& network_at = {});

}  // namespace gravelsim
