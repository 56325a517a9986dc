#pragma once
// The numerics every pn junction shares, in DC and transient alike: the
// step limiting of SPICE's Newton (forward and in breakdown) and an
// exponential that cannot overflow.
#include <algorithm>
#include <cmath>

namespace gravelsim::elements {

// ngspice's DEVpnjlim: above the critical voltage `vcrit`, a Newton update
// of the junction voltage by more than 2 Vte is replaced by a logarithmic
// one, so that e^(v/Vte) grows by a bounded factor per iteration.
inline double limit_forward(double v_new, double v_old, double vte, double vcrit) {
    if (!(v_new > vcrit && std::abs(v_new - v_old) > 2 * vte)) return v_new;
    if (v_old > 0) {
        const double arg = 1 + (v_new - v_old) / vte;
        return arg > 0 ? v_old + vte * std::log(arg) : vcrit;
    }
    return vte * std::log(v_new / vte);
}

// The junction voltage of a Newton update, limited as ngspice's diode does:
// forward above vcrit, and in breakdown (below -breakdown + 10 Vte) the same
// law applied to the voltage beyond the knee, whose exponential has its own
// slope voltage `vte_breakdown` (NBV Vt). `breakdown` is +inf without BV.
inline double limit_junction(double v_new, double v_old, double vte, double vcrit, double breakdown,
                             double vte_breakdown) {
    if (std::isfinite(breakdown) && v_new < std::min(0.0, -breakdown + 10 * vte_breakdown)) {
        const double beyond =
            limit_forward(-(v_new + breakdown), -(v_old + breakdown), vte_breakdown, vcrit);
        return -(beyond + breakdown);
    }
    return limit_forward(v_new, v_old, vte, vcrit);
}

// e^x, continued as a straight line (value and slope matched) beyond x =
// `exp_limit`: a Newton iterate or an integrator's prediction far into
// forward bias then gives a huge but finite current, which the iteration
// pulls back, instead of an overflow that ends the run. At 80 Vte a junction
// with IS = 1e-14 A already carries 5e20 A, so no solution of a real
// circuit lies beyond.
inline constexpr double exp_limit = 80.0;
struct Exponential {
    double value, slope, curvature;  // e^x, d/dx and d2/dx2 (zero on the straight line)
};
inline Exponential safe_exp(double x) {
    if (x <= exp_limit) {
        const double e = std::exp(x);
        return {e, e, e};
    }
    const double e = std::exp(exp_limit);
    return {e * (1 + (x - exp_limit)), e, 0.0};
}

}  // namespace gravelsim::elements
