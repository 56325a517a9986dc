// Delay lines with nonlinear elements: an actuator pushing a mass with a
// delayed copy of its damper's force, the mass carried by a tyre (a contact,
// so the network runs on the nonlinear engine) that stays in contact, against
// an independent Runge-Kutta integration of the delay equation
//     m v' = k (delta0 - x) - m g - b v + F(t) + gain b v(t - tau),
// with v(t - tau) held at its initial value (0) before t = tau.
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

constexpr double m = 10.0, k = 1e4, b = 50.0, g = 9.81, gain = -0.5, tau = 0.01, amp = 20.0, freq = 2.0;

double drive(double t) { return amp * std::sin(2 * std::numbers::pi * freq * t); }

// RK4 on (x, v) from the static equilibrium, the delayed velocity read from
// the stored solution (linear between the fine steps).
std::vector<double> reference_velocity(const std::vector<double>& times) {
    constexpr double h = 1e-5;
    std::vector<double> past{0.0};  // v at multiples of h
    auto delayed = [&](double t) {
        const double s = t - tau;
        if (s <= 0) return 0.0;
        const double index = s / h;
        const auto i = std::min(static_cast<std::size_t>(index), past.size() - 2);
        const double f = index - static_cast<double>(i);
        return past[i] + f * (past[i + 1] - past[i]);
    };
    auto accel = [&](double t, double x, double v) {
        return (-k * x - b * v + drive(t) + gain * b * delayed(t)) / m;  // x from the static equilibrium
    };
    std::vector<double> out;
    double x = 0, v = 0, t = 0;
    for (double target : times) {
        while (t < target - h / 2) {
            const double k1x = v, k1v = accel(t, x, v);
            const double k2x = v + h / 2 * k1v, k2v = accel(t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v);
            const double k3x = v + h / 2 * k2v, k3v = accel(t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v);
            const double k4x = v + h * k3v, k4v = accel(t + h, x + h * k3x, v + h * k3v);
            x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
            v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
            t += h;
            past.push_back(v);
        }
        out.push_back(v);
    }
    return out;
}

TEST(NonlinearDelay, ActuatorOnAMassOnATyre_MatchesTheDelayEquation) {
    const Table out = simulate(
        "* delayed damper-force feedback on a mass carried by a tyre\n"
        "mass M top m=10 g=9.81\n"
        "velocity R road 0 0\n"
        "tyre T top road k=1e4\n"
        "damper B top 0 b=50\n"
        "force F top 0 SIN(0 20 2)\n"
        "actuator A top 0 sense=i(b) delay=0.01 gain=-0.5\n"
        ".tran 1e-3 2\n"
        ".print tran v(top) i(t) i(a)\n"
        ".end\n");
    const auto time = out.values("time");
    const auto v = out.values("v(top)");
    const auto tyre = out.values("i(t)");
    const auto reference = reference_velocity(time);
    double worst = 0.0, peak = 0.0, when = 0.0;
    for (std::size_t r = 0; r < v.size(); ++r) {
        if (std::abs(v[r] - reference[r]) > worst) {
            worst = std::abs(v[r] - reference[r]);
            when = time[r];
        }
        peak = std::max(peak, std::abs(reference[r]));
    }
    std::printf("[ delay ] nonlinear path: %.3g of the peak off the delay equation (t = %g)\n", worst / peak, when);
    EXPECT_LT(worst, 1e-3 * peak);
    EXPECT_GT(*std::min_element(tyre.begin(), tyre.end()), 0.0) << "the tyre must stay in contact for the reference";
    const auto actuator = out.values("i(a)");
    EXPECT_GT(*std::max_element(actuator.begin(), actuator.end()), 0.0) << "the actuator should push";
}

}  // namespace
}  // namespace gravelsim
