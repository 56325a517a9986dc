// .dc sweeps against closed forms: a resistive divider (linear in the swept
// source), superposition of two nested sources, descending sweeps, a
// B-source tanh limiter (V = tanh(v(in)) exactly) and a tanh current into a
// resistor, which the Newton continuation has to follow.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/dc_table.hpp"

namespace gravelsim {
namespace {

using test_support::dc_table;

TEST(DcSweep, ResistiveDivider_EveryPoint_MatchesClosedForm) {
    const auto t = dc_table(
        "divider\nV1 in 0 7\nR1 in mid 1k\nR2 mid 0 3k\n.dc V1 -2 2 0.25\n.print dc v(mid) i(v1)\n.end\n");
    ASSERT_EQ(t.columns, (std::vector<std::string>{"v1", "v(mid)", "i(v1)"}));
    ASSERT_EQ(t.rows.size(), 17u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double v = -2.0 + 0.25 * static_cast<double>(k);
        EXPECT_NEAR(t.rows[k][0], v, 1e-15);
        EXPECT_NEAR(t.rows[k][1], 0.75 * v, 1e-12);
        // SPICE's branch current flows into the positive node: -V / (R1 + R2).
        EXPECT_NEAR(t.rows[k][2], -v / 4000.0, 1e-15);
    }
}

TEST(DcSweep, DescendingCurrentSweep_RunsInItsOwnOrder) {
    const auto t = dc_table("current\nI1 0 n 1m\nR1 n 0 2k\n.dc I1 3m -1m -0.5m\n.print dc v(n)\n.end\n");
    ASSERT_EQ(t.rows.size(), 9u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double i = 3e-3 - 0.5e-3 * static_cast<double>(k);
        EXPECT_NEAR(t.rows[k][0], i, 1e-15);
        EXPECT_NEAR(t.rows[k][1], 2000.0 * i, 1e-12);
    }
}

TEST(DcSweep, NestedSources_FirstFastest_MatchSuperposition) {
    const auto t = dc_table(
        "nested\nV1 in 0 1\nI2 0 mid 1m\nR1 in mid 1k\nR2 mid 0 1k\nC1 mid 0 1u\nL1 mid far 1m\nR3 far 0 1meg\n"
        ".dc V1 0 2 0.5 I2 0 2m 1m\n.print dc v(mid) v(far)\n.end\n");
    ASSERT_EQ(t.columns, (std::vector<std::string>{"v1", "i2", "v(mid)", "v(far)"}));
    ASSERT_EQ(t.rows.size(), 15u);
    for (std::size_t outer = 0; outer < 3; ++outer) {
        for (std::size_t inner = 0; inner < 5; ++inner) {
            const auto& r = t.rows[outer * 5 + inner];
            const double v = 0.5 * static_cast<double>(inner), i = 1e-3 * static_cast<double>(outer);
            EXPECT_DOUBLE_EQ(r[0], v);
            EXPECT_DOUBLE_EQ(r[1], i);
            // The capacitor is open, the inductor a short: R1 || R2 || R3 driven by V1/R1 + I2.
            const double g = 1.0 / 1e3 + 1.0 / 1e3 + 1.0 / 1e6;
            EXPECT_NEAR(r[2], (v / 1e3 + i) / g, 1e-12);
            EXPECT_NEAR(r[3], r[2], 1e-12);
        }
    }
}

TEST(DcSweep, BSourceTanhLimiter_MatchesClosedForm) {
    const auto t = dc_table(
        "limiter\nV1 in 0 0\nB1 out 0 V={tanh(v(in))}\nRl out 0 1k\n.dc V1 -3 3 0.05\n.print dc v(out)\n.end\n");
    ASSERT_EQ(t.rows.size(), 121u);
    for (const auto& r : t.rows) EXPECT_NEAR(r[1], std::tanh(r[0]), 1e-9) << "at v(in) = " << r[0];
}

TEST(DcSweep, TanhCurrentIntoResistor_ContinuationFollowsTheCurve) {
    // v(out) = 2 tanh(v(in) - v(out)/4): the point solves an implicit law;
    // the residual of the law is checked at every point.
    const auto t = dc_table("implicit\nV1 in 0 0\nB1 0 out I={2*tanh(v(in)-v(out)/4)}\nR1 out 0 1\n"
                            ".dc V1 -5 5 0.1\n.print dc v(out)\n.end\n");
    ASSERT_EQ(t.rows.size(), 101u);
    for (const auto& r : t.rows) EXPECT_NEAR(r[1], 2.0 * std::tanh(r[0] - r[1] / 4.0), 1e-9) << "at " << r[0];
}

// v = 2 tanh(3 v) + u has two stable branches for |u| < 1.311 (the folds
// at v = -+0.5147): each point continues from the last, so a sweep up stays
// on the lower branch through u = 0 and a sweep down on the upper one, as
// in ngspice; a solve from nothing at every point would not know which.
TEST(DcSweep, BistableLaw_SweepDirectionPicksTheBranch_Hysteresis) {
    const std::string network = "bistable\nV1 u 0 0\nB1 0 out I={2*tanh(3*v(out))+v(u)}\nR1 out 0 1\n";
    const auto up = dc_table(network + ".dc V1 -3 3 0.1\n.print dc v(out)\n.end\n");
    const auto down = dc_table(network + ".dc V1 3 -3 -0.1\n.print dc v(out)\n.end\n");
    ASSERT_EQ(up.rows.size(), 61u);
    ASSERT_EQ(down.rows.size(), 61u);
    for (const auto* t : {&up, &down})
        for (const auto& r : t->rows) EXPECT_NEAR(r[1], 2.0 * std::tanh(3.0 * r[1]) + r[0], 1e-9) << "at u = " << r[0];
    for (std::size_t k = 0; k < up.rows.size(); ++k) {
        const double u = up.rows[k][0];
        const auto& mirrored = down.rows[up.rows.size() - 1 - k];
        ASSERT_NEAR(mirrored[0], u, 1e-12);
        if (u < 1.25) EXPECT_LT(up.rows[k][1], -0.5147) << "up, u = " << u;
        if (u > -1.25) EXPECT_GT(mirrored[1], 0.5147) << "down, u = " << u;
        if (std::abs(u) > 1.35) EXPECT_NEAR(up.rows[k][1], mirrored[1], 1e-9) << "one branch only at u = " << u;
    }
}

}  // namespace
}  // namespace gravelsim
