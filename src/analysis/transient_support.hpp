#pragma once
// Internal to the transient analysis: what the integrating and the
// evaluating run share.
#include <span>
#include <string>
#include <vector>

#include "gravelsim/analysis/transient.hpp"
#include "transient_form.hpp"

namespace gravelsim {

// The MNA unknowns at t = 0 before they are made consistent: the DC
// operating point (with .ic nodes held), or under UIC zero plus the
// elements' IC= values and the .ic node values.
std::vector<double> initial_state(const MnaSystem& system, const AnalysisSpec& spec);

// The row at t = 0 of a run started from an operating point with .ic holds
// is that operating point, held nodes and all, at rest, as in ngspice; the
// holds are released as the transient starts (the rows after it). Empty
// when the row at t = 0 is the consistent start itself.
std::vector<double> held_start_row(const AnalysisSpec& spec, const std::vector<double>& start);

// The most steps a healthy run may take: .options maxsteps where given,
// else a budget that grows with the run (output rows, source corners and
// the cycles of the fastest periodic source), so that only a run that is
// stuck is stopped.
long step_budget(const MnaSystem& system, const AnalysisSpec& spec, std::size_t rows, std::size_t breakpoints);

// x' of the MNA unknowns from the form's z and z': a state the reduction
// made algebraic has its derivative in its dummy unknown.
class OriginalRates {
public:
    explicit OriginalRates(const TransientForm& form);
    [[nodiscard]] std::span<const double> of(std::span<const double> z, std::span<const double> zdot);

private:
    std::vector<std::pair<std::size_t, std::size_t>> dummies_;  // (unknown, its derivative's unknown)
    std::size_t n0_;
    std::vector<double> rates_;
};

// The user-facing line for states a restart made jump (rows of C x).
std::string jump_warning(const Circuit& circuit, double t, const std::vector<int>& rows);

}  // namespace gravelsim
