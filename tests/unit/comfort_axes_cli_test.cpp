// `gravelsim comfort --axis ...` (vibration total values) and `--base`
// (SEAT) run as the real executable on a CSV of sinusoids written here: the
// printed values against the closed forms sqrt(Σ (k |W(f)| A/√2)²) and
// 100 A_s |W(f_s)| / (A_b |W(f_b)|), and the usage errors (exit code 2).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gravelsim/comfort/iso2631.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "support/cli_runner.hpp"

namespace gravelsim::comfort {
namespace {

namespace fs = std::filesystem;
using test::fields_of;
using test::lines_of;
using test::Outcome;

double rms(Weighting w, double amplitude, double f) { return magnitude(w, f) * amplitude / std::sqrt(2.0); }

class ComfortAxesCliTest : public test::ScratchDirTest {
protected:
    // 40 s at `rate` (1 kHz): ax = 0.8 sin(2π t), az = 1.2 sin(2π 5 t), bx = 0.9 sin(2π 8 t).
    fs::path write_axes(long rate = 1000) {
        std::string text = "time,ax,az,bx\n";
        for (long k = 0; k <= 40 * rate; ++k) {
            const double t = static_cast<double>(k) / static_cast<double>(rate);
            const double w = 2.0 * std::numbers::pi * t;
            text += format_number(t) + "," + format_number(0.8 * std::sin(w)) + "," +
                    format_number(1.2 * std::sin(5 * w)) + "," + format_number(0.9 * std::sin(8 * w)) + "\n";
        }
        return write("axes.csv", text);
    }
};

TEST_F(ComfortAxesCliTest, AxesOfTwoPoints_PrintEachAxisEachPointAndTheOverallValue) {
    const fs::path csv = write_axes();
    const Outcome o = run({"comfort", csv.string(), "--axis", "x=ax", "--axis", "z=az", "--axis", "back.x=bx",
                           "--from", "15"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 7u) << o.out;
    EXPECT_EQ(lines[0], "point,axis,signal,weighting,k,aw,k_aw,band");
    const auto x = fields_of(lines[1]), z = fields_of(lines[2]), seat = fields_of(lines[3]), bx = fields_of(lines[4]),
               back = fields_of(lines[5]), overall = fields_of(lines[6]);
    EXPECT_EQ(x[0] + "," + x[1] + "," + x[2] + "," + x[3] + "," + x[4], "seat,x,ax,wd,1");
    EXPECT_EQ(z[3], "wk");
    EXPECT_EQ(bx[0] + "," + bx[1] + "," + bx[3] + "," + bx[4], "back,x,wc,0.8");
    EXPECT_EQ(seat[0] + "," + seat[1], "seat,total");
    EXPECT_EQ(back[0] + "," + back[1], "back,total");
    EXPECT_EQ(overall[0] + "," + overall[1], "overall,total");
    const double wx = rms(Weighting::wd, 0.8, 1.0), wz = rms(Weighting::wk, 1.2, 5.0),
                 wb = 0.8 * rms(Weighting::wc, 0.9, 8.0);
    EXPECT_NEAR(std::stod(x[5]), wx, 3e-3 * wx);
    EXPECT_NEAR(std::stod(seat[6]), std::hypot(wx, wz), 3e-3 * std::hypot(wx, wz));
    EXPECT_NEAR(std::stod(back[6]), wb, 3e-3 * wb);
    const double all = std::sqrt(wx * wx + wz * wz + wb * wb);
    EXPECT_NEAR(std::stod(overall[6]), all, 3e-3 * all);
    EXPECT_EQ(overall[7], comfort_band(std::stod(overall[6])));
}

TEST_F(ComfortAxesCliTest, HealthPurpose_UsesOnePointFourOnXAndNoBand) {
    const fs::path csv = write_axes();
    const Outcome o = run({"comfort", csv.string(), "--axis", "x=ax", "--purpose", "health", "--from", "15"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 4u) << o.out;
    EXPECT_EQ(fields_of(lines[1])[4], "1.4");
    const auto total = fields_of(lines[3]);
    EXPECT_NEAR(std::stod(total[6]), 1.4 * rms(Weighting::wd, 0.8, 1.0), 3e-3);
    EXPECT_EQ(total[7], "n/a");
}

TEST_F(ComfortAxesCliTest, SeatOfTheColumnOverItsBase_IsTheWeightedRatioInPercent) {
    const fs::path csv = write_axes();
    const Outcome o = run({"comfort", csv.string(), "--column", "az", "--base", "ax", "--from", "15"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 2u) << o.out;
    EXPECT_EQ(lines[0], "surface,base,weighting,aw_surface,aw_base,seat");
    const auto f = fields_of(lines[1]);
    const double pct = 100.0 * rms(Weighting::wk, 1.2, 5.0) / rms(Weighting::wk, 0.8, 1.0);
    EXPECT_NEAR(std::stod(f[5]), pct, 3e-3 * pct);
}

// 500 Hz is above Wd's, Wk's and Wc's minimum of 4 × 100 Hz, below the 10 × 100 Hz
// their digital filters need to follow the standard near 100 Hz: each signal is
// evaluated and warned about, in every mode, as one --column is.
TEST_F(ComfortAxesCliTest, SlowButAcceptedRate_WarnsForEachAxisAndBothSeatSignals) {
    const fs::path csv = write_axes(500);
    const Outcome axes = run({"comfort", csv.string(), "--axis", "x=ax", "--axis", "z=az", "--axis", "back.x=bx"});
    ASSERT_EQ(axes.exit_code, 0) << axes.err;
    for (const char* name : {"ax", "az", "bx"})
        EXPECT_NE(axes.err.find(std::string("warning: '") + name + "' is sampled at 500 Hz; below 1000 Hz"),
                  std::string::npos)
            << axes.err;
    const Outcome seat = run({"comfort", csv.string(), "--column", "az", "--base", "ax"});
    ASSERT_EQ(seat.exit_code, 0) << seat.err;
    EXPECT_NE(seat.err.find("warning: 'az' is sampled at 500 Hz"), std::string::npos) << seat.err;
    EXPECT_NE(seat.err.find("warning: 'ax' is sampled at 500 Hz"), std::string::npos) << seat.err;
    const Outcome fast = run({"comfort", write_axes().string(), "--axis", "x=ax", "--axis", "z=az"});
    ASSERT_EQ(fast.exit_code, 0) << fast.err;
    EXPECT_EQ(fast.err, "");
}

TEST_F(ComfortAxesCliTest, BadAxisPointPurposeAndMixedOptions_AreExitTwo) {
    const fs::path csv = write_axes();
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases{
        {{"--axis", "w=ax"}, "unknown axis 'w'"},
        {{"--axis", "sea.z=az"}, "unknown measuring point 'sea' (did you mean 'seat'?)"},
        {{"--axis", "z=azz"}, "no column 'azz' (did you mean 'az'?)"},
        {{"--axis", "z"}, "expected [POINT.]AXIS=COLUMN"},
        {{"--axis", "back.rx=ax"}, "no weighting for axis rx at the back (comfort); it rates x, y, z"},
        {{"--axis", "z=az", "--axis", "z=ax"}, "axis z is given twice"},
        {{"--axis", "z=az", "--purpose", "helth"}, "unknown purpose 'helth' (did you mean 'health'?)"},
        {{"--axis", "z=az", "--weighting", "wd"}, "--weighting does not apply with --axis"},
        {{"--axis", "z=az", "--column", "ax"}, "either --axis ... or --column"},
        {{"--column", "az", "--purpose", "health"}, "--purpose applies only with --axis"},
        {{"--column", "az", "--base", "bz"}, "--base: no column 'bz'"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args{"comfort", csv.string()};
        args.insert(args.end(), c.args.begin(), c.args.end());
        const Outcome o = run(args);
        EXPECT_EQ(o.exit_code, 2) << c.message;
        EXPECT_EQ(o.out, "") << c.message;
        EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
    }
}

}  // namespace
}  // namespace gravelsim::comfort
