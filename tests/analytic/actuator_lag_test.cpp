// actuator ... lag=s: a first-order actuator, lag F' + F = gain s(t - delay),
// against its closed form for a sensed sine force s = A sin(w t) switched on
// at t = 0 (held at 0 before t = delay):
//     F(t) = gain A / (1 + (w lag)^2) (sin w u - w lag cos w u + w lag e^{-u/lag}),  u = t - delay.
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

constexpr double amp = 100.0, freq = 5.0, gain = -0.5, lag = 0.01;

double lagged(double t, double delay) {
    const double u = t - delay;
    if (u <= 0) return 0.0;
    const double w = 2 * std::numbers::pi * freq, wl = w * lag;
    return gain * amp / (1 + wl * wl) * (std::sin(w * u) - wl * std::cos(w * u) + wl * std::exp(-u / lag));
}

void expect_lagged_force(double delay) {
    const Table out = simulate("* lagged actuator\n"
                               "mass M top m=1\n"
                               "spring K top 0 k=1e4\n"
                               "force F top 0 SIN(0 100 5)\n"
                               "actuator A top 0 sense=i(f) gain=-0.5 lag=0.01 delay=" + std::to_string(delay) + "\n"
                               ".tran 1e-3 0.6\n"
                               ".print tran i(a)\n"
                               ".end\n");
    const auto t = out.values("time"), f = out.values("i(a)");
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < t.size(); ++r) {
        worst = std::max(worst, std::abs(f[r] - lagged(t[r], delay)));
        peak = std::max(peak, std::abs(lagged(t[r], delay)));
    }
    std::printf("[ actuator ] lag with delay %g: %.3g of the peak off the closed form\n", delay, worst / peak);
    EXPECT_LT(worst, 1e-4 * peak);
}

TEST(ActuatorLag, FirstOrderResponse_MatchesTheClosedForm) { expect_lagged_force(0.0); }
TEST(ActuatorLag, DelayedFirstOrderResponse_MatchesTheClosedForm) { expect_lagged_force(0.02); }

}  // namespace
}  // namespace gravelsim
