// The executable with .op, .ac and .modes: one analysis goes to standard
// output, several need -o BASE and then write BASE.op.csv, BASE.tran.csv,
// BASE.ac.csv, BASE.modes.csv and BASE.meas.csv; the AC speed axis is
// v = f * wavelength; the .modes summary names bounce, pitch and the
// front/rear ride frequency ratio beside the 0.8 flat-ride rule. Values are
// checked against closed forms (weight m g, sqrt(k/m)/(2 pi), |1/(1+jwRC)|).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;

using test::lines_of;
using test::numbers_of;
using test::Outcome;
using test::read_file;

class AnalysisOutputsCli : public test::ScratchDirTest {};

constexpr double g = 9.81;
constexpr double two_pi = 2 * std::numbers::pi;

// A sprung mass with its weight, driven by a force for .ac, and every analysis.
const char* every_analysis = "sprung mass, every analysis\n"
                             "mass mb body m=300 g=9.81\nspring ks body 0 k=16000\ndamper bs body 0 b=1000\n"
                             "force push body 0 AC 1\n"
                             ".op\n.tran 10m 1\n.ac dec 5 0.1 10\n.modes\n"
                             ".print tran v(body) i(ks)\n.print ac vm(body)\n"
                             ".meas tran force_max MAX i(ks)\n.end\n";

TEST_F(AnalysisOutputsCli, SeveralAnalysesWithBase_WriteOneFileEach) {
    fs::path netlist = write("all.net", every_analysis);
    Outcome o = run({"run", netlist.string(), "-o", (dir_ / "base").string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.out, "");
    for (const char* kind : {"op", "tran", "ac", "modes", "meas"})
        EXPECT_TRUE(fs::exists(dir_ / fmt::format("base.{}.csv", kind))) << kind << "\n" << o.err;

    // .op: the spring, written upper end first, is compressed by the weight.
    auto op = lines_of(read_file(dir_ / "base.op.csv"));
    ASSERT_FALSE(op.empty());
    EXPECT_EQ(op[0], "quantity,value");
    bool spring_seen = false;
    for (const auto& line : op) {
        if (!line.starts_with("i(ks),")) continue;
        spring_seen = true;
        EXPECT_NEAR(std::strtod(line.c_str() + 6, nullptr), -300 * g, 1e-9 * 300 * g) << line;
    }
    EXPECT_TRUE(spring_seen) << read_file(dir_ / "base.op.csv");

    // .tran started from that operating point: at rest, spring still carrying the weight.
    auto tran = lines_of(read_file(dir_ / "base.tran.csv"));
    ASSERT_GT(tran.size(), 2u);
    EXPECT_EQ(tran[0], "time,v(body),i(ks)");
    for (std::size_t i = 1; i < tran.size(); ++i) {
        auto row = numbers_of(tran[i]);
        ASSERT_EQ(row.size(), 3u);
        EXPECT_LT(std::abs(row[1]), 1e-9);
        EXPECT_NEAR(row[2], -300 * g, 1e-9 * 300 * g);
    }

    // .ac: mobility 1 / (b + j(w m - k/w)).
    auto ac = lines_of(read_file(dir_ / "base.ac.csv"));
    ASSERT_EQ(ac.size(), 1u + 2u * 5u + 1u);
    EXPECT_EQ(ac[0], "frequency,vm(body)");
    for (std::size_t i = 1; i < ac.size(); ++i) {
        auto row = numbers_of(ac[i]);
        const double w = two_pi * row[0];
        const double expected = 1 / std::abs(std::complex<double>(1000, w * 300 - 16000 / w));
        EXPECT_NEAR(row[1], expected, 1e-9 * expected);
    }

    // .modes: one mode at sqrt(k/m)/(2 pi), zeta = b/(2 sqrt(km)); the shape named by node.
    auto modes = lines_of(read_file(dir_ / "base.modes.csv"));
    ASSERT_EQ(modes.size(), 2u);
    EXPECT_EQ(modes[0], "mode,natural_hz,damped_hz,damping_ratio,shape v(body)");
    auto mode = numbers_of(modes[1]);
    const double fn = std::sqrt(16000.0 / 300) / two_pi, zeta = 1000 / (2 * std::sqrt(16000.0 * 300));
    EXPECT_NEAR(mode[1], fn, 1e-9 * fn);
    EXPECT_NEAR(mode[2], fn * std::sqrt(1 - zeta * zeta), 1e-9 * fn);
    EXPECT_NEAR(mode[3], zeta, 1e-9);

    // .meas: the largest spring force of a run at rest is the (negative) weight itself.
    auto meas = lines_of(read_file(dir_ / "base.meas.csv"));
    ASSERT_EQ(meas.size(), 2u);
    EXPECT_EQ(meas[0], "name,value");
    EXPECT_TRUE(meas[1].starts_with("force_max,")) << meas[1];
    EXPECT_NEAR(std::strtod(meas[1].c_str() + 10, nullptr), -300 * g, 1e-6 * 300 * g);
}

TEST_F(AnalysisOutputsCli, BaseEndingInCsv_DropsTheSuffix) {
    fs::path netlist = write("all.net", every_analysis);
    Outcome o = run({"run", netlist.string(), "-o", (dir_ / "run.csv").string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_TRUE(fs::exists(dir_ / "run.ac.csv"));
    EXPECT_TRUE(fs::exists(dir_ / "run.op.csv"));
    EXPECT_FALSE(fs::exists(dir_ / "run.csv"));
}

TEST_F(AnalysisOutputsCli, SeveralAnalysesWithoutOutput_IsAClearErrorExitTwo) {
    fs::path netlist = write("all.net", every_analysis);
    Outcome o = run({"run", netlist.string()});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
    EXPECT_NE(o.err.find("several analyses (.op, .tran, .ac, .modes)"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("give -o BASE"), std::string::npos) << o.err;
}

TEST_F(AnalysisOutputsCli, OneAcAnalysis_GoesToStdoutWithSpeedAxis) {
    // A road of 0.25 m wavelength excites f at speed v = 0.25 f.
    fs::path netlist = write("rc.net", "RC\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n.options wavelength=0.25\n"
                                       ".ac lin 5 10 1000\n.print ac vm(out) vp(out)\n");
    Outcome o = run({"run", netlist.string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 6u);
    EXPECT_EQ(lines[0], "frequency,speed,vm(out),vp(out)");
    for (std::size_t i = 1; i < lines.size(); ++i) {
        auto row = numbers_of(lines[i]);
        ASSERT_EQ(row.size(), 4u);
        EXPECT_EQ(row[1], row[0] * 0.25);
        const std::complex<double> h = 1.0 / std::complex<double>(1.0, two_pi * row[0] * 1e-3);
        EXPECT_NEAR(row[2], std::abs(h), 1e-9 * std::abs(h));
        EXPECT_NEAR(row[3], std::arg(h), 1e-7);
    }
}

TEST_F(AnalysisOutputsCli, ModesOfHalfCar_SummaryGivesBouncePitchAndFlatRideRatio) {
    fs::path netlist = write("halfcar.net", "half car\nbody car front rear m=1500 af=2 ar=2 R={4/sqrt(12)}\n"
                                            "spring sf front 0 k=10000\nspring sr rear 0 k=15000\n.modes\n");
    Outcome o = run({"run", netlist.string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], "mode,natural_hz,damped_hz,damping_ratio,shape v(front),shape v(rear)");
    EXPECT_NE(o.err.find("body car: bounce 0.630523 Hz (mode 1), pitch 1.13628 Hz (mode 2)"), std::string::npos)
        << o.err;
    // Front sqrt(10000/750)/(2 pi), rear sqrt(15000/750)/(2 pi); ratio sqrt(2/3).
    EXPECT_NE(o.err.find(fmt::format("front {:.6g} Hz, rear {:.6g} Hz", std::sqrt(10000.0 / 750) / two_pi,
                                     std::sqrt(15000.0 / 750) / two_pi)),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find(fmt::format("ratio {:.4f}, beside the flat-ride rule of thumb of 0.8", std::sqrt(2.0 / 3))),
              std::string::npos)
        << o.err;
}

TEST_F(AnalysisOutputsCli, OneOperatingPoint_GoesToStdout) {
    fs::path netlist = write("op.net", "divider\nV1 in 0 10\nR1 in out 3k\nR2 out 0 2k\n.op\n");
    Outcome o = run({"run", netlist.string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    auto lines = lines_of(o.out);
    ASSERT_GE(lines.size(), 4u);
    EXPECT_EQ(lines[0], "quantity,value");
    auto value = [&](const std::string& name) {
        for (const auto& line : lines)
            if (line.starts_with(name + ",")) return std::strtod(line.c_str() + name.size() + 1, nullptr);
        ADD_FAILURE() << "no row " << name << " in\n" << o.out;
        return 0.0;
    };
    EXPECT_NEAR(value("v(out)"), 4.0, 1e-12);
    EXPECT_NEAR(value("i(v1)"), -0.002, 1e-15);
    EXPECT_NEAR(value("i(r2)"), 0.002, 1e-15);
}

TEST_F(AnalysisOutputsCli, HalfCarAcExample_ThousandFrequenciesOverTheStudysSpeeds) {
    Outcome o = run({"run", std::string(GRAVELSIM_SOURCE_DIR) + "/netlists/halfcar_ac.net"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 1001u);
    EXPECT_TRUE(lines[0].starts_with("frequency,speed,vm(front),")) << lines[0];
    auto first = numbers_of(lines[1]), last = numbers_of(lines[1000]);
    EXPECT_EQ(first[1], 0.04 * 0.25);
    EXPECT_NEAR(last[0], 160, 1e-9);
    EXPECT_NEAR(last[1], 40, 1e-9);
}

// .psd beside .op: BASE.psd.csv (frequency, then the probes as written)
// and its .meas psd in BASE.meas.csv. Below the road's band at 20 m/s
// (0.22 Hz) the PSD is zero.
TEST_F(AnalysisOutputsCli, PsdWithBase_WritesItsTableAndMeasurements) {
    fs::path netlist = write("psd.net", R"(quarter car psd
.road rough iso8608 class=C
mass mb body m=300
mass mw wheel m=60
spring ks body wheel k=16000
damper bs body wheel b=1000
spring kt wheel road k=190000
displacement y road 0 road=rough speed=20
.op
.psd dec 2 0.1 100
.print psd a(body) x(body,wheel)
.meas psd arms RMS a(body)
.end
)");
    Outcome o = run({"run", netlist.string(), "-o", (dir_ / "base").string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    for (const char* kind : {"op", "psd", "meas"})
        EXPECT_TRUE(fs::exists(dir_ / fmt::format("base.{}.csv", kind))) << kind << "\n" << o.err;
    auto psd = lines_of(read_file(dir_ / "base.psd.csv"));
    ASSERT_EQ(psd.size(), 8u);  // the header and 0.1 ... 100 Hz at 2 a decade
    EXPECT_EQ(psd[0], "frequency,a(body),\"x(body,wheel)\"");
    EXPECT_EQ(numbers_of(psd[1])[1], 0.0);  // 0.1 Hz: below the band
    EXPECT_GT(numbers_of(psd[3])[1], 0.0);  // 1 Hz: the body bounce
    auto meas = lines_of(read_file(dir_ / "base.meas.csv"));
    ASSERT_EQ(meas.size(), 2u);
    EXPECT_TRUE(meas[1].starts_with("arms,")) << meas[1];
}

}  // namespace
}  // namespace gravelsim
