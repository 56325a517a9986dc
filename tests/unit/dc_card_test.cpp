// The .dc card's error paths, each at its token: an unknown source (with a
// did-you-mean), an element that is not an independent source, a zero
// step, a step away from STOP, a wrong number of values, a second .dc; and
// what a correct card reads (its axes, ngspice's points).
#include <gtest/gtest.h>

#include <string>

#include "gravelsim/analysis/dc_sweep.hpp"
#include "support/cli_runner.hpp"
#include "support/diagnostic_match.hpp"

namespace gravelsim {
namespace {

using test_support::elaborate_text;
using test_support::error_at;
using test_support::place_of;

const std::string dc_base = "dc\nV1 in 0 1\nIbias 0 in 1m\nR1 in 0 1k\n";

TEST(DcCard, TwoAxes_AreReadInnerFirst) {
    auto e = elaborate_text(dc_base + ".dc v1 0 1 0.25 IBIAS 1m 3m 1m\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    ASSERT_TRUE(e->circuit->analysis.dc);
    const auto& axes = e->circuit->analysis.dc->axes;
    ASSERT_EQ(axes.size(), 2u);
    EXPECT_EQ(axes[0].source, "v1");
    EXPECT_EQ(axes[1].source, "ibias");
    EXPECT_EQ(dc_sweep_values(axes[0]), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
    EXPECT_EQ(dc_sweep_values(axes[1]).size(), 3u);
}

TEST(DcCard, UnknownSource_IsAnErrorAtItsNameWithASuggestion) {
    const std::string text = dc_base + ".dc v2 0 1 0.1\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "unknown source 'v2' (did you mean 'v1'?); .dc sweeps independent V and I sources or TEMP",
                         place_of(text, 5, "v2")));
}

TEST(DcCard, ResistorAsSource_IsAnError) {
    const std::string text = dc_base + ".dc r1 0 1 0.1\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "'r1' is a resistor; .dc sweeps independent V and I sources or TEMP",
                         place_of(text, 5, "r1")));
}

TEST(DcCard, ZeroStep_IsAnErrorAtTheStep) {
    const std::string text = dc_base + ".dc V1 0 1 0\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "the STEP of a .dc sweep is zero", {5, 12}));
}

TEST(DcCard, StepAwayFromStop_IsAnErrorAtTheStep) {
    const std::string text = dc_base + ".dc V1 0 1 0.5 Ibias 5m 1m 1m\n";
    auto e = elaborate_text(text);
    // The second axis's STEP, the last token of the line.
    EXPECT_TRUE(error_at(*e, "STEP 0.001 moves away from STOP 0.001 (START is 0.005)", {5, 28}));
}

TEST(DcCard, WrongCount_IsAnError) {
    const std::string text = dc_base + ".dc V1 0 1 0.5 Ibias\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "expected .dc SRC|TEMP|PARAM NAME START STOP STEP [SRC2|TEMP|PARAM NAME2 START2 STOP2 STEP2]",
                         place_of(text, 5, "Ibias")));
}

TEST(DcCard, ParamAndTempAxes_AreReadWithTheirKinds) {
    auto e = elaborate_text(dc_base + ".param rLoad=1k\n.dc TEMP -50 150 10 param RLOAD 1k 3k 1k\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    const auto& axes = e->circuit->analysis.dc->axes;
    ASSERT_EQ(axes.size(), 2u);
    EXPECT_EQ(axes[0].kind, DcAxis::Kind::temperature);
    EXPECT_EQ(axes[0].source, "temp");
    EXPECT_EQ(dc_sweep_values(axes[0]).size(), 21u);
    EXPECT_EQ(axes[1].kind, DcAxis::Kind::parameter);
    EXPECT_EQ(axes[1].source, "rload");
    EXPECT_EQ(dc_sweep_values(axes[1]), (std::vector<double>{1e3, 2e3, 3e3}));
}

TEST(DcCard, UnknownParameter_IsAnErrorAtItsNameWithASuggestion) {
    const std::string text = dc_base + ".param rload=1k\n.dc param rlaod 1k 3k 1k\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "'.dc param rlaod' matches no top-level .param (did you mean 'rload'?)",
                         place_of(text, 6, "rlaod")));
}

TEST(DcCard, ZeroStepOfTempOrParam_IsAnErrorAtTheStep) {
    auto t = elaborate_text(dc_base + ".dc temp 0 100 0\n");
    EXPECT_TRUE(error_at(*t, "the STEP of a .dc sweep is zero", {5, 16}));
    auto p = elaborate_text(dc_base + ".param rr=1k\n.dc V1 0 1 0.5 param rr 1k 3k 0\n");
    EXPECT_TRUE(error_at(*p, "the STEP of a .dc sweep is zero", {6, 31}));
}

TEST(DcCard, ParamWithoutItsName_IsAnError) {
    const std::string text = dc_base + ".dc param 1k 3k 1k\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "expected .dc SRC|TEMP|PARAM NAME START STOP STEP [SRC2|TEMP|PARAM NAME2 START2 STOP2 STEP2]",
                         {5, 1}));
}

TEST(DcCard, MeasOverATempSweep_IsAnErrorAtTheMeas) {
    const std::string text = dc_base + ".dc temp 0 100 50\n.meas dc vmax MAX v(in)\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "'.meas dc vmax' is not measured over a .dc TEMP or PARAM sweep", {6, 1},
                         test_support::Match::prefix));
}

TEST(DcCard, SecondDcCard_IsAnError) {
    const std::string text = dc_base + ".dc V1 0 1 0.5\n.dc Ibias 0 1m 1m\n";
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "a second .dc card; only one DC sweep per netlist", {6, 1}));
}

class DcCardCli : public test::ScratchDirTest {};

TEST_F(DcCardCli, BadCard_ExitsTwoWithFileLineColumnAndCaret) {
    const auto netlist = write("bad.cir", dc_base + ".dc V9 0 1 0.1\n.end\n");
    const test::Outcome o = run({"run", netlist.string()});
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_NE(o.err.find(netlist.string() + ":5:5: error: unknown source 'V9'"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("|     ^~"), std::string::npos) << o.err;
}

TEST_F(DcCardCli, UnknownDcParam_ExitsTwoAtItsName) {
    const auto netlist = write("badparam.cir", dc_base + ".param rload=1k\n.dc param rlaod 1k 3k 1k\n.end\n");
    const test::Outcome o = run({"run", netlist.string()});
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_NE(o.err.find(netlist.string() + ":6:11: error: '.dc param rlaod' matches no top-level .param (did you "
                                            "mean 'rload'?)"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("^~~~~"), std::string::npos) << o.err;
}

// The command line's own re-elaboration (driver.cpp): R(T) = R0 (1 + TC1 dT) in its CSV.
TEST_F(DcCardCli, TempSweep_WritesEachTemperaturesOperatingPoint) {
    const auto netlist = write("temp.cir", "tc\nI1 0 a 1m\nR1 a 0 1k tc1=4m\n.dc temp -23 77 50\n.print dc v(a)\n.end\n");
    const auto csv = dir_ / "temp.csv";
    const test::Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const std::vector<std::string> lines = test::lines_of(test::read_file(csv));
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "temp,v(a)");
    for (std::size_t k = 1; k < lines.size(); ++k) {
        const std::vector<std::string> fields = test::fields_of(lines[k]);
        ASSERT_EQ(fields.size(), 2u) << lines[k];
        const double temperature = std::stod(fields[0]);
        EXPECT_DOUBLE_EQ(temperature, -23.0 + 50.0 * static_cast<double>(k - 1));
        EXPECT_NEAR(std::stod(fields[1]), 1.0 + 4e-3 * (temperature - 27.0), 1e-12);
    }
}

}  // namespace
}  // namespace gravelsim
