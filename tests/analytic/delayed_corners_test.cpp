// Delays of signals with corners, against closed forms: a delay line that
// repeats a PULSE one delay later (its history across the pulse's corners),
// and lossless transmission lines whose reflections follow the bounce
// diagram exactly on resistive ends.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::simulate;
using test_support::Table;

// PULSE(0 1 0.5n 0.2n 0.2n 2n 20n), once.
double pulse(double t) {
    const double td = 0.5e-9, tr = 0.2e-9, tf = 0.2e-9, pw = 2e-9;
    if (t <= td) return 0.0;
    if (t < td + tr) return (t - td) / tr;
    if (t <= td + tr + pw) return 1.0;
    if (t < td + tr + pw + tf) return 1.0 - (t - td - tr - pw) / tf;
    return 0.0;
}

// The history keeps both rates at a corner: the interpolant of the step
// that ends at a corner uses the rate it arrived with. With the rate after
// the corner it dipped to -0.16 before the delayed rise.
TEST(DelayedCorners, DelayLineOfAPulse_IsThePulseOneDelayLater) {
    Table t = simulate(
        "delayed pulse\nV1 src 0 PULSE(0 1 0.5n 0.2n 0.2n 2n 20n)\nR1 src 0 1k\n"
        "delay D1 b 0 sense=v(src) delay=1e-9\nR2 b c 50\nC2 c 0 10p\n.tran 10p 6n\n.print tran v(b)\n");
    const std::vector<double> time = t.values("time"), b = t.values("v(b)");
    double worst = 0;
    for (std::size_t k = 0; k < time.size(); ++k) worst = std::max(worst, std::abs(b[k] - pulse(time[k] - 1e-9)));
    EXPECT_LT(worst, 1e-9);
}

// A 25 ohm source into a 50 ohm line (TD = 1 ns) ending in 200 ohm: the
// source sends 2/3 of the step; the load reflects 0.6 of each wave, the
// source -1/3. Between the arrivals every voltage is constant.
TEST(DelayedCorners, MismatchedLine_FollowsTheBounceDiagram) {
    Table t = simulate(
        "bounce\nV1 src 0 PULSE(0 1 0 10p 10p 40n 80n)\nRS src in 25\nT1 in 0 out 0 Z0=50 TD=1n\n"
        "RL out 0 200\n.tran 10p 6n\n.print tran v(in) v(out)\n");
    const double incident = 2.0 / 3.0, load = 0.6, source = -1.0 / 3.0;
    // Plateaus after each arrival (the edge takes 10 ps): in at 0, 2, 4 ns; out at 1, 3, 5 ns.
    const double in0 = incident, in1 = in0 + incident * load * (1 + source),
                 in2 = in1 + incident * load * source * load * (1 + source);
    const double out0 = incident * (1 + load), out1 = out0 + incident * load * source * (1 + load),
                 out2 = out1 + incident * load * source * load * source * (1 + load);
    const std::vector<double> time = t.values("time"), vin = t.values("v(in)"), vout = t.values("v(out)");
    auto at = [&](const std::vector<double>& v, double when) {
        std::size_t k = 0;
        while (k + 1 < time.size() && time[k] < when) ++k;
        return v[k];
    };
    EXPECT_NEAR(at(vin, 0.5e-9), in0, 1e-9);
    EXPECT_NEAR(at(vin, 2.5e-9), in1, 1e-9);
    EXPECT_NEAR(at(vin, 4.5e-9), in2, 1e-9);
    EXPECT_NEAR(at(vout, 0.5e-9), 0.0, 1e-9);
    EXPECT_NEAR(at(vout, 1.5e-9), out0, 1e-9);
    EXPECT_NEAR(at(vout, 3.5e-9), out1, 1e-9);
    EXPECT_NEAR(at(vout, 5.5e-9), out2, 1e-9);
}

// Matched at both ends, the line only delays: v(out)(t) = v(in)(t - TD).
TEST(DelayedCorners, MatchedLine_DelaysThePulse) {
    Table t = simulate(
        "matched\nV1 src 0 PULSE(0 1 0.5n 0.2n 0.2n 2n 20n)\nRS src in 50\nT1 in 0 out 0 Z0=50 F=500MEG NL=0.5\n"
        "RL out 0 50\n.tran 10p 6n\n.print tran v(in) v(out)\n");
    const std::vector<double> time = t.values("time"), vin = t.values("v(in)"), vout = t.values("v(out)");
    double worst = 0;
    for (std::size_t k = 0; k < time.size(); ++k) {
        worst = std::max(worst, std::abs(vin[k] - 0.5 * pulse(time[k])));
        worst = std::max(worst, std::abs(vout[k] - 0.5 * pulse(time[k] - 1e-9)));  // NL/F = 1 ns
    }
    EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace gravelsim
