#pragma once
// Internal to the transient analysis: what the integrating and the
// evaluating run share.
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/sundials/guarded_klu.hpp"
#include "transient_form.hpp"

namespace gravelsim {

// Where a run starts, before it is made consistent: the DC operating point
// (with the .ic holds it can honour), or under UIC zero plus the .ic node
// values, with every capacitor's and inductor's own IC= in `charges` (the
// rows of C x the start must have; empty without UIC, whose start keeps
// the operating point's).
struct TransientStart {
    std::vector<double> x;
    std::vector<double> charges;
    std::vector<std::string> warnings;
    bool holds_compromised = false;  // the row at t = 0 is then the released start
    // A co-simulation resumed after its network's values changed: the time
    // it goes on from (0 for a run's own start) and the integrals reached.
    double time = 0.0;
    std::vector<double> integrals;
};
TransientStart initial_state(const MnaSystem& system, const AnalysisSpec& spec);

// Rows at a source corner are limits from the left, as in ngspice: the
// state the step arriving there reaches, with the sources' slopes before
// the corner (a capacitor across a ramping source still carries the ramp's
// current at its end). So the row at t = 0 of a run started from its
// operating point is that operating point at rest (held .ic nodes and all),
// and the holds are released as the transient starts. Empty under UIC,
// whose row at t = 0 is the consistent start itself.
std::vector<double> operating_point_row(const AnalysisSpec& spec, const TransientStart& start);

// Where a row at a corner reads the sources' slopes: before it by 1e-9 of
// its time (the period arithmetic of a PULSE rounds by more than an ulp),
// and by no more than 1e-3 of the segment before it.
inline double left_of_corner(double corner, double previous) {
    return corner - std::min(1e-9 * std::abs(corner) + 1e-300, 1e-3 * (corner - previous));
}

// A time just after a source corner, before the next one (`following`):
// where the sources' slopes after the corner are read.
inline double right_of_corner(double corner, double following) {
    return corner + std::min(1e-9 * std::abs(corner) + 1e-300, 1e-3 * (following - corner));
}

// Rows within this of a corner are at the corner (its time and the grid's
// differ by rounding).
inline double corner_tolerance(double tstop) { return 1e-12 * std::abs(tstop); }

// Whether a source has a corner at tstop itself (a PULSE whose next period
// begins there): the last row is then a corner's left limit too, though the
// run never steps past it (MnaSystem::breakpoints leaves tstop out).
bool corner_at_stop(const MnaSystem& system, double tstop);

// The first breakpoint from `next` on that lies beyond t: IDA may stop an
// ulp short of a corner, and one within rounding of t is passed with it.
inline std::size_t next_corner_after(const std::vector<double>& breakpoints, std::size_t next, double t,
                                     double tstop) {
    while (next < breakpoints.size() && breakpoints[next] <= t + corner_tolerance(tstop)) ++next;
    return next;
}

// The most steps a healthy run may take: .options maxsteps where given,
// else a budget that grows with the run (output rows, source corners and
// the cycles of the fastest periodic source), so that only a run that is
// stuck is stopped.
long step_budget(const MnaSystem& system, const AnalysisSpec& spec, std::size_t rows, std::size_t breakpoints);

// The MNA unknowns and their rates from the form's z and z': through
// x = T z where the form is explicit (transient_form.hpp), and a state the
// reduction made algebraic has its derivative in its dummy unknown. The
// spans returned live until the next call of the same function.
class OriginalView {
public:
    explicit OriginalView(const TransientForm& form);
    [[nodiscard]] std::span<const double> values(std::span<const double> z);
    [[nodiscard]] std::span<const double> rates(std::span<const double> z, std::span<const double> zdot);

private:
    const TransientForm& form_;
    std::vector<std::pair<std::size_t, std::size_t>> dummies_;  // (unknown, its derivative's unknown)
    std::size_t n0_;
    std::vector<double> x_, xdot_, z_full_;
};

// The user-facing line for states a restart made jump (rows of C x).
std::string jump_warning(const Circuit& circuit, double t, const std::vector<int>& rows);

// For --stats: how often the pivot-growth guard made KLU pivot afresh.
void note_repivots(const sundials::KluGuardStats& klu, TransientStats& stats);

}  // namespace gravelsim
