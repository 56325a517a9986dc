// .dc over TEMP and over a .param (gravelsim's extension; ngspice 39 refuses
// `.dc param`), each point a netlist elaborated at its value, against closed
// forms: a resistor's R(T) = R0 (1 + TC1 dT + TC2 dT^2) with dT = T - TNOM,
// and a divider over the value of its upper resistor, alone and nested
// inside a source sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/dc_table.hpp"

namespace gravelsim {
namespace {

using test_support::dc_table;

TEST(DcReelaborated, ResistorTemperatureCoefficients_EveryTemperature_MatchClosedForm) {
    // .options temp=100 is what an .op would run at; the sweep sets each point's.
    const auto t = dc_table("tc\nV1 a 0 2\nR1 a 0 1k tc1=3m tc2=2e-5\n.options temp=100\n"
                            ".dc temp -50 150 10\n.print dc i(v1) i(r1)\n.end\n");
    ASSERT_EQ(t.columns, (std::vector<std::string>{"temp", "i(v1)", "i(r1)"}));
    ASSERT_EQ(t.rows.size(), 21u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double temperature = -50.0 + 10.0 * static_cast<double>(k);
        const double dt = temperature - 27.0;
        const double r = 1e3 * (1 + 3e-3 * dt + 2e-5 * dt * dt);
        EXPECT_NEAR(t.rows[k][0], temperature, 1e-12);
        // The source's current flows into its positive node; the resistor's
        // probe reads the resistance of its own point's elaboration.
        EXPECT_NEAR(t.rows[k][1], -2.0 / r, 1e-12 * 2.0 / r) << "at " << temperature << " C";
        EXPECT_NEAR(t.rows[k][2], 2.0 / r, 1e-12 * 2.0 / r) << "at " << temperature << " C";
    }
}

TEST(DcReelaborated, ModelTnom_SetsTheTemperatureOfR0) {
    const auto t = dc_table("tnom\nI1 0 a 1m\nR1 a 0 rmod 2k\n.model rmod R(TC1=1m TNOM=50)\n"
                            ".dc temp 50 -50 -25\n.print dc v(a)\n.end\n");
    ASSERT_EQ(t.rows.size(), 5u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double temperature = 50.0 - 25.0 * static_cast<double>(k);
        EXPECT_NEAR(t.rows[k][1], 1e-3 * 2e3 * (1 + 1e-3 * (temperature - 50.0)), 1e-12);
    }
}

TEST(DcReelaborated, ParamSweep_Divider_MatchesClosedForm) {
    const auto t = dc_table("divider\n.param rtop=1k\nV1 a 0 2\nR1 a b {rtop}\nR2 b 0 3k\n"
                            ".dc param rtop 1k 5k 0.5k\n.print dc v(b) i(r1)\n.end\n");
    ASSERT_EQ(t.columns, (std::vector<std::string>{"rtop", "v(b)", "i(r1)"}));
    ASSERT_EQ(t.rows.size(), 9u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double r1 = 1e3 + 500.0 * static_cast<double>(k);
        EXPECT_NEAR(t.rows[k][0], r1, 1e-9);
        EXPECT_NEAR(t.rows[k][1], 2.0 * 3e3 / (r1 + 3e3), 1e-12);
        EXPECT_NEAR(t.rows[k][2], 2.0 / (r1 + 3e3), 1e-15);
    }
}

TEST(DcReelaborated, ParamOuterOfASourceSweep_ParamDerivedValues_MatchClosedForm) {
    // A parameter other parameters derive from: R2 = 2 rtop follows every point.
    const auto t = dc_table("nested\n.param rtop=1k rbot={2*rtop}\nV1 a 0 1\nR1 a b {rtop}\nR2 b 0 {rbot}\nR3 b 0 6k\n"
                            ".dc V1 0 3 1 param rtop 1k 3k 1k\n.print dc v(b)\n.end\n");
    ASSERT_EQ(t.columns, (std::vector<std::string>{"v1", "rtop", "v(b)"}));
    ASSERT_EQ(t.rows.size(), 12u);
    for (std::size_t outer = 0; outer < 3; ++outer) {
        for (std::size_t inner = 0; inner < 4; ++inner) {
            const auto& r = t.rows[outer * 4 + inner];
            const double v = static_cast<double>(inner), rtop = 1e3 * static_cast<double>(outer + 1);
            const double rbottom = 1.0 / (1.0 / (2 * rtop) + 1.0 / 6e3);
            EXPECT_DOUBLE_EQ(r[0], v);
            EXPECT_DOUBLE_EQ(r[1], rtop);
            EXPECT_NEAR(r[2], v * rbottom / (rtop + rbottom), 1e-12);
        }
    }
}

}  // namespace
}  // namespace gravelsim
