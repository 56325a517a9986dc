#pragma once
// Absolute tolerances that follow each signal's size, shared by the linear
// and the nonlinear transient: an unknown's absolute tolerance is vntol
// (voltages) or abstol (currents), but never more than a fixed multiple of
// rtol times the largest magnitude it has had, so that a 0.1 mV node is
// resolved to its own scale instead of drowning in a tolerance of 1 % of it.

#include <algorithm>
#include <cmath>

namespace gravelsim {

// An unknown's absolute tolerance is at most this times rtol times its peak.
// At default options (rtol 1e-7) that binds below 33 mV, 3.3 uA: a signal
// of 0.27 mV at 1.2 GHz behind 1 Gohm, 4 % off its own peak with vntol
// alone, comes within 2e-5 of a tight ngspice run. 1000 (a local error of
// 1e-4 of the peak per step) let a 3.4 mV RC output, integrating a damped
// 62 kHz sine over 2000 steps, drift 1.2e-3 of its peak from the closed
// form (difftest seed 5028); 300 gives 3.0e-4, for 11 % more steps on the
// half car and none on the 10^4-mass chain.
inline constexpr double peak_tolerance = 300.0;

// The floors below which a signal's own peak no longer tightens its
// tolerance, in units of vntol (voltages) and abstol (currents).
inline constexpr double voltage_floor_in_vntol = 10.0;
inline constexpr double current_floor_in_abstol = 1000.0;

// peak_tolerance for a signal well above its floor; near the floor, where
// an error of 1e-3 of the floor is already 1e-3 of the signal, ten times
// finer (a tenth of it at 10 floors and below, log-linear up to 1000
// floors): a 7.6 uV node and a 7 pA tank current were 1.1e-3 and 6e-3 of
// the floors off a tight ngspice run with peak_tolerance alone.
inline double peak_factor(double peak, double floor) {
    const double above = std::log10(std::max(peak / floor, 1.0));  // decades above the floor
    const double share = std::clamp((above - 1.0) / 2.0, 0.0, 1.0);
    return peak_tolerance * std::pow(10.0, share - 1.0);
}

// The absolute tolerance of an unknown with base tolerance `base` (vntol or
// abstol), floor `floor` and largest magnitude so far `peak`.
inline double peak_following_tolerance(double base, double floor, double peak, double rtol) {
    return std::min(base, peak_factor(peak, floor) * rtol * std::max(peak, floor));
}

}  // namespace gravelsim
