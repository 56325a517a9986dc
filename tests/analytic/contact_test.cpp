// The tyre and stop cards (ElastoGap contacts) against truths: a mass on a
// soft spring pushed onto a linear stop (closed form, piece by piece: its
// contact time and rebound velocity follow), a damped progressive stop
// against an independent fine-step Runge-Kutta integration of the same law,
// the force never negative, and a tyre's static compression from the weight.
#include <gtest/gtest.h>

#include <algorithm>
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

constexpr double pi = std::numbers::pi;

// Mass m on a spring ks to the ground, at rest; a force -f0 from t = 0
// pushes it down onto a stop of stiffness k after `gap`.
constexpr double m = 2.0, ks = 100.0, f0 = 40.0, gap = 0.05, k = 8000.0;

std::string drop_netlist(const std::string& stop_options) {
    return "* mass pushed onto a stop\n"
           "mass M top m=2\n"
           "spring K top 0 k=100\n"
           "force F top 0 PULSE(0 -40 0 1e-9 1e-9 10 20)\n"
           "stop S top 0 gap=0.05 " + stop_options + "\n"
           ".tran 1e-3 0.3\n"
           ".print tran v(top) i(s)\n"
           ".end\n";
}

// The undamped linear stop, piece by piece: free on the spring until x = -gap
// at t1, then on ks + k about a lower equilibrium for tc, then the first
// piece mirrored (no loss: it leaves at the speed it arrived with).
struct LinearDrop {
    double x0 = f0 / ks, w1 = std::sqrt(ks / m);
    double t1 = std::acos(1.0 - gap / x0) / w1;
    double v1 = -x0 * w1 * std::sin(w1 * t1);
    double w2 = std::sqrt((ks + k) / m);
    double a = -gap + (f0 + k * gap) / (ks + k);  // x(t1) - equilibrium
    double b = v1 / w2;
    double tc = (2.0 * pi + 2.0 * std::atan(b / a)) / w2;

    double velocity(double t) const {
        if (t < t1) return -x0 * w1 * std::sin(w1 * t);
        if (t < t1 + tc) {
            const double tau = t - t1;
            return w2 * (-a * std::sin(w2 * tau) + b * std::cos(w2 * tau));
        }
        return x0 * w1 * std::sin(w1 * (t1 - (t - t1 - tc)));
    }
};

TEST(Contact, LinearStop_MatchesThePiecewiseClosedForm) {
    const LinearDrop exact;
    ASSERT_LT(2 * exact.t1 + exact.tc, 0.3);
    const Table out = simulate(drop_netlist("k=8000"));
    const auto time = out.values("time");
    const auto v = out.values("v(top)");
    const auto force = out.values("i(s)");
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        if (time[r] > 2 * exact.t1 + exact.tc) break;
        worst = std::max(worst, std::abs(v[r] - exact.velocity(time[r])));
        peak = std::max(peak, std::abs(exact.velocity(time[r])));
        // In contact exactly between t1 and t1 + tc, and pushing only.
        const bool inside = time[r] > exact.t1 + 1e-6 && time[r] < exact.t1 + exact.tc - 1e-6;
        const bool outside = time[r] < exact.t1 - 1e-6 || time[r] > exact.t1 + exact.tc + 1e-6;
        if (inside) EXPECT_GT(force[r], 0.0) << "t = " << time[r];
        if (outside) EXPECT_EQ(force[r], 0.0) << "t = " << time[r];
    }
    std::printf("[ contact ] linear stop: %.3g of the peak off the closed form\n", worst / peak);
    EXPECT_LT(worst, 1e-4 * peak) << "closed form: contact at " << exact.t1 << " s for " << exact.tc << " s";
}

// contact(S) is 1 exactly while the closed form has the stop closed, and
// airtime(S), the seconds the stop has been open, is t up to t1, t1 during
// the contact and t - tc after it.
TEST(Contact, ContactAndAirtimeProbes_FollowTheClosedFormContact) {
    const LinearDrop exact;
    std::string netlist = drop_netlist("k=8000");
    netlist.replace(netlist.find(".print tran v(top) i(s)"), 23, ".print tran contact(s) airtime(s)");
    const Table out = simulate(netlist);
    const auto time = out.values("time");
    const auto contact = out.values("contact(s)");
    const auto airtime = out.values("airtime(s)");
    double worst = 0.0;
    long closed = 0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        const double t = time[r];
        if (t > 2 * exact.t1 + exact.tc) break;
        const bool inside = t > exact.t1 + 1e-6 && t < exact.t1 + exact.tc - 1e-6;
        const bool outside = t < exact.t1 - 1e-6 || t > exact.t1 + exact.tc + 1e-6;
        if (inside) EXPECT_EQ(contact[r], 1.0) << "t = " << t;
        if (outside) EXPECT_EQ(contact[r], 0.0) << "t = " << t;
        closed += inside ? 1 : 0;
        const double open = t < exact.t1 ? t : (t < exact.t1 + exact.tc ? exact.t1 : t - exact.tc);
        worst = std::max(worst, std::abs(airtime[r] - open));
    }
    EXPECT_GT(closed, 10);
    std::printf("[ contact ] airtime: %.3g s off the closed form (contact %.6g s)\n", worst, exact.tc);
    EXPECT_LT(worst, 1e-5 * exact.tc);
}

// The same drop onto a damped progressive stop, integrated independently:
// classical Runge-Kutta on (x, v) with the ElastoGap law written out again.
struct DampedDrop {
    double kc = 2e5, n = 1.5, bc = 40.0;
    double force(double x, double v) const {
        const double delta = -gap - x, rate = -v;
        if (!(delta > 0)) return 0.0;
        const double fc = kc * std::pow(delta, n);
        const double fd = std::clamp(bc * rate, -fc, fc);
        return fc + fd;
    }
    double accel(double t, double x, double v) const { return (-(t > 0 ? f0 : 0.0) - ks * x + force(x, v)) / m; }
    // v(t) on a grid of `dt` up to `tstop`.
    std::vector<double> velocities(double dt, double tstop) const {
        constexpr int substeps = 2000;
        const double h = dt / substeps;
        double x = 0, v = 0, t = 0;
        std::vector<double> out{0.0};
        for (int row = 1; t < tstop - dt / 2; ++row) {
            for (int s = 0; s < substeps; ++s) {
                const double k1x = v, k1v = accel(t + h * 1e-9, x, v);
                const double k2x = v + h / 2 * k1v, k2v = accel(t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v);
                const double k3x = v + h / 2 * k2v, k3v = accel(t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v);
                const double k4x = v + h * k3v, k4v = accel(t + h, x + h * k3x, v + h * k3v);
                x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
                v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
                t += h;
            }
            t = row * dt;
            out.push_back(v);
        }
        return out;
    }
};

TEST(Contact, DampedProgressiveStop_MatchesAnIndependentIntegration) {
    const DampedDrop law;
    const Table out = simulate(drop_netlist("k=2e5 n=1.5 b=40"));
    const auto v = out.values("v(top)");
    const auto force = out.values("i(s)");
    const auto reference = law.velocities(1e-3, 0.3);
    ASSERT_EQ(v.size(), reference.size());
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < v.size(); ++r) {
        worst = std::max(worst, std::abs(v[r] - reference[r]));
        peak = std::max(peak, std::abs(reference[r]));
    }
    std::printf("[ contact ] damped progressive stop: %.3g of the peak off Runge-Kutta\n", worst / peak);
    EXPECT_LT(worst, 1e-3 * peak) << "peak " << peak;
    EXPECT_GE(*std::min_element(force.begin(), force.end()), 0.0) << "a contact never pulls";
    EXPECT_GT(*std::max_element(force.begin(), force.end()), 0.0) << "the stop was never reached";
    // Damping takes energy: the mass leaves slower than it arrived.
    const LinearDrop undamped;
    EXPECT_LT(*std::max_element(v.begin(), v.end()), -undamped.v1);
}

// Energy: after each contact the stop has kept nothing (its compression is
// gone), so what it took is what its damping dissipated, and the force's
// work F0 |x| is the mass's kinetic energy, the spring's energy and that.
// Without damping the stop gives everything back.
void expect_energy_balance(const std::string& stop_options, bool dissipates) {
    const Table out = simulate("* energy\n"
                               "mass M top m=2\n"
                               "spring K top 0 k=100\n"
                               "force F top 0 PULSE(0 -40 0 1e-9 1e-9 10 20)\n"
                               "stop S top 0 gap=0.05 " + stop_options + "\n"
                               ".tran 1e-3 0.3\n"
                               ".print tran x(top) v(top) e(s) i(s)\n"
                               ".end\n");
    const auto x = out.values("x(top)"), v = out.values("v(top)"), taken = out.values("e(s)");
    const auto force = out.values("i(s)");
    int checked = 0;
    double largest = 0.0, scale = 0.0;
    for (double xr : x) scale = std::max(scale, f0 * -xr);  // the most work the force did
    for (std::size_t r = 0; r < x.size(); ++r) {
        if (x[r] <= -gap) continue;  // in contact: the stop holds energy (its force may be clipped to 0)
        const double input = f0 * -x[r];
        const double stored = 0.5 * m * v[r] * v[r] + 0.5 * ks * x[r] * x[r];
        EXPECT_NEAR(taken[r], input - stored, 1e-4 * scale) << "row " << r;
        largest = std::max(largest, taken[r]);
        ++checked;
    }
    EXPECT_GT(checked, 20);
    if (dissipates) EXPECT_GT(largest, 0.1) << "the damped stop should take energy";
    else EXPECT_LT(largest, 1e-4 * scale) << "an undamped stop gives back what it took";
}

TEST(Contact, EnergyBalance_DampedAndUndampedStops) {
    expect_energy_balance("k=2e5 n=1.5 b=40", true);
    expect_energy_balance("k=2e5 n=1.5", false);
}

TEST(Contact, UnderUic_TheWeightDropsTheMassOntoTheStop) {
    // Under UIC the spring starts unloaded and the stop open by its gap, so
    // the weight m g = 40 N is the same step as the force of the drop above.
    const LinearDrop exact;
    const Table out = simulate(
        "* mass falling onto a stop from an unloaded spring\n"
        "mass M top m=2 g=20\n"
        "spring K top 0 k=100\n"
        "stop S top 0 gap=0.05 k=8000\n"
        ".tran 1e-3 0.3 uic\n"
        ".print tran v(top) i(s)\n"
        ".end\n");
    const auto time = out.values("time");
    const auto v = out.values("v(top)");
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        if (time[r] > 2 * exact.t1 + exact.tc) break;
        worst = std::max(worst, std::abs(v[r] - exact.velocity(time[r])));
        peak = std::max(peak, std::abs(exact.velocity(time[r])));
    }
    std::printf("[ contact ] under uic: %.3g of the peak off the closed form\n", worst / peak);
    EXPECT_LT(worst, 1e-4 * peak);
}

TEST(Contact, TyreCarriesTheWeightAtItsStaticCompression) {
    // A 400 kg corner on a 2e5 N/m tyre with n = 1.2: k delta^n = m g.
    const Table out = simulate(
        "* quarter car at rest\n"
        "mass W wheel m=400 g=9.81\n"
        "velocity R road 0 0\n"
        "tyre T wheel road k=2e5 n=1.2 b=500\n"
        ".tran 1e-3 0.05\n"
        ".print tran v(wheel) i(t)\n"
        ".end\n");
    const auto force = out.values("i(t)");
    const auto v = out.values("v(wheel)");
    for (std::size_t r = 0; r < force.size(); ++r) {
        EXPECT_NEAR(force[r], 400 * 9.81, 1e-6 * 400 * 9.81);
        EXPECT_NEAR(v[r], 0.0, 1e-9);
    }
}

}  // namespace
}  // namespace gravelsim
