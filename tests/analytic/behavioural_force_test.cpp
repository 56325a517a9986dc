// force NAME on against F={expr}: a behavioural force (semi-active control
// laws) against closed forms. Continuous skyhook on a single mass, F = -c v,
// is a damper to the inertial frame: the step response of a damped
// oscillator; the same law written against the ground node and as a
// function of time checks the sign convention (a positive F pushes `on` up).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::simulate;
using test_support::Table;

// Mass m on spring k to the ground, at rest, pushed by f0 from t = 0, with
// a skyhook force -c v(top): v(t) = f0/(m wd) e^{-zeta wn t} sin(wd t).
constexpr double m = 250.0, k = 16000.0, c = 1200.0, f0 = 500.0;

double step_velocity(double t) {
    const double wn = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(k * m));
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    return f0 / (m * wd) * std::exp(-zeta * wn * t) * std::sin(wd * t);
}

TEST(BehaviouralForce, ContinuousSkyhook_IsTheDampedOscillatorsStepResponse) {
    const Table out = simulate(
        "* skyhook mass\n"
        ".param c=1200\n"
        "mass M top m=250\n"
        "spring K top 0 k=16000\n"
        "force push top 0 PULSE(0 500 0 1e-9 1e-9 10 20)\n"
        "force sky top 0 F={-c*v(top)}\n"
        ".tran 1e-3 2\n"
        ".print tran v(top)\n"
        ".end\n");
    const auto time = out.values("time");
    const auto v = out.values("v(top)");
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        worst = std::max(worst, std::abs(v[r] - step_velocity(time[r])));
        peak = std::max(peak, std::abs(step_velocity(time[r])));
    }
    std::printf("[ force ] continuous skyhook: %.3g of the peak off the closed form\n", worst / peak);
    EXPECT_LT(worst, 1e-4 * peak);
}

// On a single mass against the inertial frame the on-off skyhook's switch,
// v_b (v_b - 0) > 0, holds whenever the mass moves: the law is -c v again
// (0 only at the instants v = 0, where -c v is 0 too), so the same closed form.
TEST(BehaviouralForce, OnOffSkyhookOnASingleMass_IsTheDampedOscillatorsStepResponse) {
    const Table out = simulate(
        "* on-off skyhook mass\n"
        ".param c=1200\n"
        "mass M top m=250\n"
        "spring K top 0 k=16000\n"
        "force push top 0 PULSE(0 500 0 1e-9 1e-9 10 20)\n"
        "force sky top 0 F={v(top)*v(top,0) > 0 ? -c*v(top,0) : 0}\n"
        ".tran 1e-3 2\n"
        ".print tran v(top)\n"
        ".end\n");
    const auto time = out.values("time");
    const auto v = out.values("v(top)");
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        worst = std::max(worst, std::abs(v[r] - step_velocity(time[r])));
        peak = std::max(peak, std::abs(step_velocity(time[r])));
    }
    std::printf("[ force ] on-off skyhook on one mass: %.3g of the peak off the closed form\n", worst / peak);
    EXPECT_LT(worst, 1e-4 * peak);
}

TEST(BehaviouralForce, PositiveForcePushesOnUp_AsTheSourceForm) {
    // The same push as a law of time (stepping just after t = 0, so the
    // operating point sees no force, as under the PULSE): the two agree in sign and size.
    const std::string head =
        "* push\nmass M top m=250\nspring K top 0 k=16000\ndamper B top 0 b=1200\n";
    const std::string tail = ".tran 1e-3 0.5\n.print tran v(top)\n.end\n";
    const Table law = simulate(head + "force push top 0 F={500*u(time - 1e-9)}\n" + tail);
    const Table source = simulate(head + "force push top 0 PULSE(0 500 0 1e-9 1e-9 10 20)\n" + tail);
    const auto a = law.values("v(top)"), b = source.values("v(top)");
    ASSERT_EQ(a.size(), b.size());
    double peak = 0.0;
    for (double x : b) peak = std::max(peak, std::abs(x));
    ASSERT_GT(peak, 0.0);
    for (std::size_t r = 0; r < a.size(); ++r) EXPECT_NEAR(a[r], b[r], 1e-4 * peak) << "row " << r;
    EXPECT_GT(a[10], 0.0) << "a positive force moves `on` up";
}

// A spring written as a law of x(), F = -k x(top), on a mass with its
// weight: the operating point finds the static deflection from the force
// balance (as a spring card's), so a sine force f0 sin(wf t) from t = 0
// gives the undamped oscillator's closed form about that position:
//     x(t) = f0 / (k - m wf^2) (sin wf t - (wf / w) sin w t),  w = sqrt(k/m).
double driven_displacement(double t) {
    const double kk = 100.0, mm = 1.0, ff = 1.0, wf = 2 * std::numbers::pi * 1.0, w = std::sqrt(kk / mm);
    return ff / (kk - mm * wf * wf) * (std::sin(wf * t) - wf / w * std::sin(w * t));
}

double worst_off_driven(const Table& out, double& peak) {
    const auto time = out.values("time");
    const auto x = out.values("x(top)");
    double worst = 0.0;
    peak = 0.0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        worst = std::max(worst, std::abs(x[r] - driven_displacement(time[r])));
        peak = std::max(peak, std::abs(driven_displacement(time[r])));
    }
    return worst;
}

TEST(BehaviouralForce, SpringLawOfDisplacement_CarriesTheWeightAndOscillates) {
    const Table out = simulate(
        "* spring as a law of x()\n"
        "mass M top m=1 g=9.81\n"
        "force K top 0 F={-100*x(top)}\n"
        "force F top 0 SIN(0 1 1)\n"
        ".tran 1e-3 3\n"
        ".print tran x(top)\n"
        ".end\n");
    double peak = 0.0;
    const double worst = worst_off_driven(out, peak);
    std::printf("[ force ] spring as a law of x(): %.3g of the peak off the closed form\n", worst / peak);
    EXPECT_LT(worst, 1e-4 * peak);  // without the static deflection the mass would fall 0.1 m
}

// i() of a damper in a law: F = i(d) = b v(top) gives back exactly what
// the damper takes, so the mass on its spring is undamped again.
TEST(BehaviouralForce, LawOfADampersForce_CancelsTheDamper) {
    const Table out = simulate(
        "* damper cancelled by a law of its force\n"
        "mass M top m=1\n"
        "spring K top 0 k=100\n"
        "damper D top 0 b=2\n"
        "force back top 0 F={i(d)}\n"
        "force F top 0 SIN(0 1 1)\n"
        ".tran 1e-3 3\n"
        ".print tran x(top)\n"
        ".end\n");
    double peak = 0.0;
    const double worst = worst_off_driven(out, peak);
    std::printf("[ force ] damper cancelled through i(d): %.3g of the peak off the closed form\n", worst / peak);
    EXPECT_LT(worst, 1e-4 * peak);
}

}  // namespace
}  // namespace gravelsim
