// The diode's current and charge laws, each with its first and second
// derivative: the first is the Jacobian, the second enters the transient's
// Jacobian through d/dvd of C(vd) vd'. The laws are ngspice 39's level 1,
// established by running ngspice on single junctions (docs/elements.md
// lists the equations and how each was confirmed).
#include "diode_law.hpp"

#include <cmath>
#include <numbers>

#include "junction.hpp"

namespace gravelsim::elements {
namespace {

// IS (e^(vd/vte) - 1), the exponential continued as a line far forward.
Curve saturating_exponential(double is, double vd, double vte) {
    const Exponential e = safe_exp(vd / vte);
    return {is * (e.value - 1), is * e.slope / vte, is * e.curvature / (vte * vte)};
}

Curve product(const Curve& a, const Curve& b) {
    return {a.value * b.value, a.slope * b.value + a.value * b.slope,
            a.curvature * b.value + 2 * a.slope * b.slope + a.value * b.curvature};
}

// The recombination current's generation factor ((1 - vd/VJ)^2 + 0.005)^(M/2):
// it rises towards reverse bias like a depletion width, and the 0.005 keeps
// it finite and smooth through vd = VJ.
Curve generation_factor(double vd, double vj, double m) {
    const double u = 1 - vd / vj;
    const double t = u * u + 0.005;
    const double dt = -2 * u / vj;
    const double d2t = 2 / (vj * vj);
    const double h = m / 2;
    const double value = std::pow(t, h);
    const double slope = h * value / t * dt;
    const double curvature = h * value / t * ((h - 1) / t * dt * dt + d2t);
    return {value, slope, curvature};
}

// High injection: I / (1 + sqrt(I / knee)), which tends to sqrt(knee I).
// Written for either sign (knee > 0 carries the sign of I in I / knee).
Curve bent_by_knee(const Curve& i, double knee) {
    const double ratio = i.value / knee;
    const double s = std::sqrt(ratio);
    const double df = (1 + s / 2) / ((1 + s) * (1 + s));                  // df/dI
    const double d2f = -(3 + s) / (4 * knee * s * (1 + s) * (1 + s) * (1 + s));  // d2f/dI2
    return {i.value / (1 + s), df * i.slope, d2f * i.slope * i.slope + df * i.curvature};
}

Curve forward(const DiodeJunction& j, double vd) {
    Curve i = saturating_exponential(j.is, vd, j.vte);
    if (j.isr > 0) {
        const Curve r = product(saturating_exponential(j.isr, vd, j.vtr), generation_factor(vd, j.vj, j.m));
        i = {i.value + r.value, i.slope + r.slope, i.curvature + r.curvature};
    }
    // ngspice leaves currents below 1e-18 A unbent (the knee's slope is
    // infinite at zero current).
    if (std::isfinite(j.ikf) && i.value > 1e-18) i = bent_by_knee(i, j.ikf);
    return i;
}

// -IS (1 + (3 Vte / (e vd))^3): reaches -IS smoothly from the forward law's
// value and slope at -3 Vte.
Curve reverse(const DiodeJunction& j, double vd) {
    const double a = 3 * j.vte / (vd * std::numbers::e);
    const double a3 = a * a * a;
    const double slope = j.is * 3 * a3 / vd;
    return {-j.is * (1 + a3), slope, -4 * slope / vd};
}

Curve breakdown(const DiodeJunction& j, double vd) {
    const Exponential e = safe_exp(-(j.knee + vd) / j.vtb);
    return {-j.is * e.value, j.is * e.slope / j.vtb, -j.is * e.curvature / (j.vtb * j.vtb)};
}

}  // namespace

Curve junction_current(const DiodeJunction& j, double vd) {
    if (vd >= -3 * j.vte) return forward(j, vd);
    Curve i = (!std::isfinite(j.knee) || vd >= -j.knee) ? reverse(j, vd) : breakdown(j, vd);
    if (std::isfinite(j.ikr) && i.value < -1e-18) i = bent_by_knee(i, -j.ikr);
    return i;
}

Capacitance junction_capacitance(const DiodeJunction& j, double vd, const Curve& current) {
    // ngspice's diffusion charge follows GMIN's current too (TT GMIN is
    // 1e-9 of a picofarad junction's capacitance, seen in its .ac).
    Capacitance c{j.tt * (current.slope + j.gmin), j.tt * current.curvature};
    if (j.cjo > 0) {
        if (vd < j.fc * j.vj) {
            const double base = 1 - vd / j.vj;
            const double depletion = j.cjo * std::pow(base, -j.m);
            c.value += depletion;
            c.slope += depletion * j.m / (j.vj * base);
        } else {
            // Above FC VJ the capacitance continues as the straight line that
            // meets the power law's value and slope there (ngspice's F2, F3).
            const double f2 = std::pow(1 - j.fc, 1 + j.m);
            const double f3 = 1 - j.fc * (1 + j.m);
            c.value += j.cjo / f2 * (f3 + j.m * vd / j.vj);
            c.slope += j.cjo / f2 * j.m / j.vj;
        }
    }
    return c;
}

}  // namespace gravelsim::elements
