// .dc sweeps through ngspice's DC transfer curve and through gravelsim, on
// the same netlist text: the same sweep points (ngspice's accumulation, to
// 1e-12), and every printed column within 1e-3 of its peak over the sweep
// (the criterion). Measured, worst over the sweep / peak: diode I-V
// 4.7e-6 / 0.084 A; diode behind 100 Ohm 1.4e-4 / 2 V and 1.4e-6 / 0.091 A;
// tanh limiter 7.5e-4 / 0.995 V; nested V and I sweep 4.2e-4 / 0.91 V;
// the bistable law swept up and down 7.3e-4 / 5 V; the diode's forward
// voltage over TEMP (see diode_temperature below for its figures).
// Skipped with a message where ngspice is not installed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "support/dc_table.hpp"
#include "support/ngspice_runner.hpp"

namespace gravelsim {
namespace {

struct DcCrossCheck {
    const char* name;
    std::string netlist;     // the .dc card and the .print dc columns included
    const char* ngspice_dc;  // the arguments of the netlist's own .dc card
    std::vector<std::string> columns;
};

void PrintTo(const DcCrossCheck& c, std::ostream* os) { *os << c.name; }

class NgspiceDc : public ::testing::TestWithParam<DcCrossCheck> {};

TEST_P(NgspiceDc, SamePointsAndColumnsWithinAThousandthOfPeak) {
    const DcCrossCheck& c = GetParam();
    const auto reference = test_support::run_ngspice_analysis(c.netlist, std::string("dc ") + c.ngspice_dc, c.columns);
    if (!reference) GTEST_SKIP() << "ngspice is not installed";
    const auto ours = test_support::dc_table(c.netlist);
    ASSERT_EQ(ours.rows.size(), reference->time.size());
    for (std::size_t r = 0; r < ours.rows.size(); ++r)
        ASSERT_NEAR(ours.rows[r][0], reference->time[r], 1e-12 * (1 + std::abs(reference->time[r]))) << "row " << r;
    for (std::size_t j = 0; j < c.columns.size(); ++j) {
        const std::size_t ours_column = ours.column(c.columns[j]);
        const auto& theirs = reference->columns[j];
        double peak = 0, worst = 0;
        for (double v : theirs) peak = std::max(peak, std::abs(v));
        for (std::size_t r = 0; r < theirs.size(); ++r)
            worst = std::max(worst, std::abs(ours.rows[r][ours_column] - theirs[r]));
        EXPECT_LE(worst, 1e-3 * peak) << c.columns[j] << ": worst difference " << worst << " of peak " << peak;
        std::printf("[ dc vs ngspice ] %s %s: worst %.3g of peak %.3g\n", c.name, c.columns[j].c_str(), worst, peak);
    }
}

const char* const bistable = "bistable\nV1 u 0 0\nB1 0 out I={2*tanh(3*v(out))+v(u)}\nR1 out 0 1\n";
const char* const diode_model = ".model dmod D(IS=1e-14 N=1.05 RS=0.5)\n";

INSTANTIATE_TEST_SUITE_P(
    Sweeps, NgspiceDc,
    ::testing::Values(
        // The junction's exponential straight from the source: I vs V.
        DcCrossCheck{"diode_iv", std::string("diode iv\nV1 a 0 0\nD1 a 0 dmod\n") + diode_model +
                                     ".dc V1 -1 0.85 0.01\n.print dc i(v1)\n.end\n",
                     "V1 -1 0.85 0.01", {"i(v1)"}},
        // Through a series resistor, from reverse bias into hard conduction.
        DcCrossCheck{"diode_resistor", std::string("diode r\nV1 a 0 0\nR1 a b 100\nD1 b 0 dmod\n") + diode_model +
                                           ".dc V1 -2 10 0.05\n.print dc v(b) i(v1)\n.end\n",
                     "V1 -2 10 0.05", {"v(b)", "i(v1)"}},
        // ngspice's own points stray from tanh by up to 7.5e-4 (its Newton
        // stops within reltol); gravelsim's are within 1e-9 of it
        // (analytic/dc_sweep_test.cpp), so this compares ngspice's tolerance.
        DcCrossCheck{"tanh_limiter", "tanh\nV1 in 0 0\nB1 out 0 V={tanh(v(in))}\nRl out 0 1k\n"
                                     ".dc V1 -3 3 0.05\n.print dc v(out)\n.end\n",
                     "V1 -3 3 0.05", {"v(out)"}},
        // Two sources nested: V1 fastest, a diode clamping what they drive.
        DcCrossCheck{"nested_diode", std::string("nested\nV1 a 0 0\nR1 a b 1k\nD1 b 0 dmod\nI2 0 b 0\nR2 b 0 10k\n") +
                                         diode_model + ".dc V1 -1 3 0.1 I2 0 2m 0.5m\n.print dc v(b) i(v1)\n.end\n",
                     "V1 -1 3 0.1 I2 0 2m 0.5m", {"v(b)", "i(v1)"}},
        // A bistable law (v = 2 tanh(3v) + u): both programs continue from
        // the last point, so each direction keeps its branch up to its fold.
        DcCrossCheck{"bistable_up", std::string(bistable) + ".dc V1 -3 3 0.1\n.print dc v(out)\n.end\n",
                     "V1 -3 3 0.1", {"v(out)"}},
        DcCrossCheck{"bistable_down", std::string(bistable) + ".dc V1 3 -3 -0.1\n.print dc v(out)\n.end\n",
                     "V1 3 -3 -0.1", {"v(out)"}},
        // TEMP: a diode's forward voltage at 1 mA from -50 C to 150 C, IS
        // through EG and XTI from TNOM (each point a netlist elaborated at
        // that temperature); .options temp= is overridden by the sweep.
        DcCrossCheck{"diode_temperature", std::string("diode temp\nI1 0 a 1m\nD1 a 0 dtemp\n.options temp=80\n") +
                                              ".model dtemp D(IS=1e-14 N=1.05 RS=0.5 EG=1.11 XTI=3)\n"
                                              ".dc temp -50 150 10\n.print dc v(a)\n.end\n",
                     "temp -50 150 10", {"v(a)"}},
        // TEMP as the outer axis of a current sweep, a resistor's TC1 beside the diode.
        DcCrossCheck{"current_then_temperature",
                     std::string("nested temp\nI1 0 a 1m\nD1 a 0 dtemp\nR1 a 0 1k tc1=4m\n") +
                         ".model dtemp D(IS=1e-14 N=1.05 RS=0.5 EG=1.11 XTI=3)\n"
                         ".dc I1 0.1m 1m 0.3m temp -50 150 50\n.print dc v(a)\n.end\n",
                     "I1 0.1m 1m 0.3m temp -50 150 50", {"v(a)"}}),
    [](const ::testing::TestParamInfo<DcCrossCheck>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace gravelsim
