#pragma once
#include <string>
#include <vector>

#include "gravelsim/circuit/analysis_spec.hpp"
#include "gravelsim/mna/mna_system.hpp"

namespace gravelsim {

// DC operating point at time t: capacitors open, inductors shorted, sources
// at their value at t, nodes named in .ic held at their values.
// The network is linear, so the Newton iteration on F(x) = B converges in
// its first step: one sparse LU solve of G x = B.
// Throws SimulationError naming the unknowns involved if G is singular.
std::vector<double> solve_operating_point(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                          double t);

// The .ic holds an operating point can honour. A hold on a node that
// voltage sources (V, E, H, delay lines) already fix at DC, to ground or to
// a node held before it, yields to them, as the hold does in ngspice once
// the transient starts; `warnings` names the sources. A hold on a node that
// an inductor shorts to such a node is kept, and the operating point then
// fails naming it: ngspice's hold there pushes its 1e10 S current on
// through the inductor, an artifact rather than an answer.
std::vector<NodeInitialCondition> holds_to_apply(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                                 std::vector<std::string>& warnings);

}  // namespace gravelsim
