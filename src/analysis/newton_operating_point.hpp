#pragma once
// Internal to the analyses: the DC operating point of a nonlinear network.
#include <vector>

#include "gravelsim/mna/mna_system.hpp"
#include "gravelsim/mna/nonlinear_dae.hpp"

namespace gravelsim {

// F(x) = B(t) with x' = 0 by Newton's method, in ngspice's order: plain
// Newton from `guess` (itl1 iterations), then gmin stepping (a conductance
// from every node to ground, from 1e-3 down to .options gmin, each stage
// started from the last), then source stepping (B scaled from 0 to 1).
// Converged when every Newton update is within reltol of the unknown plus
// vntol (voltages) or abstol (currents), as in ngspice.
// Throws SimulationError naming the unknowns that did not converge and
// their last residuals.
// Elements with discrete modes (switches) are settled: after each solution
// their law sets the modes at it, and the network is solved again until no
// mode changes. With `dae`, its modes are used and left as settled (the
// transient starts from them). `held`: the .ic nodes, each fixed at its
// value (its KCL row replaced by the hold's equation), or with
// `hold_resistance` > 0 tied to it by that resistance (ngspice's Norton hold).
// `swept`: a .dc point's sources at their swept values (SourceContext::swept).
std::vector<double> solve_newton_operating_point(const MnaSystem& system, double t, std::vector<double> guess,
                                                 NonlinearDae* dae = nullptr,
                                                 const std::vector<NodeInitialCondition>& held = {},
                                                 double hold_resistance = 0.0,
                                                 std::span<const SweptSource> swept = {});

}  // namespace gravelsim
