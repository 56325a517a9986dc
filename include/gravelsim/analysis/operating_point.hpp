#pragma once
#include <span>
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

// The operating point with .ic holds. Where the holds contradict the
// network (a hold on a node that voltage sources fix, two holds that a
// source between them cannot both satisfy), the holds become what they are
// in ngspice, Norton sources of 1e10 S: the sources win, conflicting holds
// meet halfway, and `compromised` is set with a warning per hold. A hold on
// a node that an inductor shorts to a fixed voltage is refused (ngspice's
// hold current would flow on through the inductor).
struct HeldOperatingPoint {
    std::vector<double> x;
    bool compromised = false;
    std::vector<std::string> warnings;
};
HeldOperatingPoint solve_held_operating_point(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                              double t);

// The operating point of one .dc sweep point: the sources of `swept` at
// their swept values, no .ic holds (as ngspice's DC transfer curve has
// none). A nonlinear network's Newton starts from `guess` (the last
// point's solution: continuation) with the operating point's gmin and
// source stepping behind it; an empty guess starts as the operating point
// does (.nodeset, the elements' own guesses). Throws SimulationError.
std::vector<double> solve_swept_operating_point(const MnaSystem& system, std::span<const SweptSource> swept,
                                                std::vector<double> guess);

// The small-signal equations of a nonlinear network at its DC operating
// point (with the circuit's .ic holds): G + dF_nl/dx there, and C.
LinearDae linearised_at_operating_point(const MnaSystem& system);

}  // namespace gravelsim
