// actuator ... limit=N: the actuator's force is its demand clipped to
// [-limit, limit]. For a sensed sine force s = A sin(w t) the demand is
// known in closed form (gain s(t - delay), or with lag= the first-order
// response of actuator_lag_test.cpp), so the force is that, clipped.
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

constexpr double amp = 100.0, freq = 5.0, gain = -0.5, limit = 30.0;

double demand(double t, double delay, double lag) {
    const double u = t - delay;
    if (u <= 0) return 0.0;
    const double w = 2 * std::numbers::pi * freq;
    if (lag == 0) return gain * amp * std::sin(w * u);
    const double wl = w * lag;
    return gain * amp / (1 + wl * wl) * (std::sin(w * u) - wl * std::cos(w * u) + wl * std::exp(-u / lag));
}

void expect_clipped_force(double delay, double lag) {
    std::string card = "actuator A top 0 sense=i(f) gain=-0.5 limit=30";
    if (delay > 0) card += " delay=" + std::to_string(delay);
    if (lag > 0) card += " lag=" + std::to_string(lag);
    const Table out = simulate("* limited actuator\n"
                               "mass M top m=1\n"
                               "spring K top 0 k=1e4\n"
                               "force F top 0 SIN(0 100 5)\n" +
                               card +
                               "\n"
                               ".tran 1e-3 0.6\n"
                               ".print tran i(a)\n"
                               ".end\n");
    const auto t = out.values("time"), f = out.values("i(a)");
    double worst = 0.0, largest = 0.0;
    long clipped = 0;
    for (std::size_t r = 0; r < t.size(); ++r) {
        const double want = std::clamp(demand(t[r], delay, lag), -limit, limit);
        worst = std::max(worst, std::abs(f[r] - want));
        largest = std::max(largest, std::abs(f[r]));
        if (std::abs(want) == limit) ++clipped;
    }
    std::printf("[ actuator ] limit, delay %g, lag %g: %.3g of the limit off the closed form\n", delay, lag,
                worst / limit);
    EXPECT_GT(clipped, 100);                // the case tests the clipping
    EXPECT_LE(largest, limit * (1 + 1e-12));  // never beyond the limit
    EXPECT_LT(worst, 1e-4 * limit);
}

TEST(ActuatorLimit, ClippedDemand_MatchesTheClosedForm) { expect_clipped_force(0.0, 0.0); }
TEST(ActuatorLimit, ClippedDelayedDemand_MatchesTheClosedForm) { expect_clipped_force(0.02, 0.0); }
TEST(ActuatorLimit, ClippedLaggedDemand_MatchesTheClosedForm) { expect_clipped_force(0.0, 0.01); }

}  // namespace
}  // namespace gravelsim
