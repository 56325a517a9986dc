// `gravelsim comfort` run as the real executable on CSV files written here,
// and the CSV reader behind it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "gravelsim/comfort/iso2631.hpp"
#include "gravelsim/comfort/signal_table.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "support/cli_runner.hpp"

namespace gravelsim::comfort {
namespace {

namespace fs = std::filesystem;

using test::Outcome;
using test::read_file;
using test::fields_of;
using test::lines_of;

class ComfortCliTest : public test::ScratchDirTest {
protected:
    // A table like gravelsim run's: time, a displacement zc and an
    // acceleration azc = A sin(2π f t), every number in shortest round-trip
    // form; the samples are kept for evaluating in-process.
    fs::path write_signal(const std::string& name, double rate, double duration, double f, double amplitude) {
        time_.clear();
        azc_.clear();
        std::string text = "time,zc,azc\n";
        const auto n = static_cast<long>(std::llround(duration * rate));
        for (long k = 0; k <= n; ++k) {
            const double t = static_cast<double>(k) / rate;
            const double a = amplitude * std::sin(2.0 * std::numbers::pi * f * t);
            time_.push_back(t);
            azc_.push_back(a);
            text += format_number(t) + "," + format_number(-a / std::pow(2.0 * std::numbers::pi * f, 2)) + "," +
                    format_number(a) + "\n";
        }
        return write(name, text);
    }

    std::vector<double> time_, azc_;
};

const std::string header = "signal,weighting,aw,vdv,mtvv,crest,band";

TEST_F(ComfortCliTest, PrintsTheHeaderAndOneRow) {
    const fs::path csv = write_signal("p.csv", 2000.0, 20.0, 5.0, 1.2);
    const Outcome o = run({"comfort", csv.string(), "--column", "azc"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.err, "");
    const auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 2u) << o.out;
    EXPECT_EQ(lines[0], header);
    const auto fields = fields_of(lines[1]);
    ASSERT_EQ(fields.size(), 7u) << lines[1];
    EXPECT_EQ(fields[0], "azc");
    EXPECT_EQ(fields[1], "wk");
    // The same numbers as the library computes from the same samples, to the last digit.
    const Evaluation e = evaluate(time_, azc_, Weighting::wk, "azc");
    EXPECT_EQ(fields[2], format_number(e.measures.aw));
    EXPECT_EQ(fields[3], format_number(e.measures.vdv));
    EXPECT_EQ(fields[4], format_number(e.measures.mtvv));
    EXPECT_EQ(fields[5], format_number(e.measures.crest));
    EXPECT_EQ(fields[6], comfort_band(e.measures.aw));
    // And they are what the sinusoid should give (the 20 s include the filters' start-up).
    const double aw = std::stod(fields[2]);
    EXPECT_NEAR(aw, magnitude(Weighting::wk, 5.0) * 1.2 / std::sqrt(2.0), 0.01 * aw);
    EXPECT_EQ(fields[6], "fairly uncomfortable / uncomfortable");  // a_w = 1.039 · 1.2/√2 = 0.88
}

TEST_F(ComfortCliTest, WeightingOptionAndFrom) {
    const fs::path csv = write_signal("p.csv", 1000.0, 30.0, 1.0, 1.0);
    const Outcome o = run({"comfort", csv.string(), "--column", "AZC", "--weighting", "WD", "--from", "10"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), 2u) << o.out;
    const auto fields = fields_of(lines[1]);
    ASSERT_EQ(fields.size(), 7u);
    EXPECT_EQ(fields[0], "azc") << "the column's own name";
    EXPECT_EQ(fields[1], "wd");
    const Evaluation e = evaluate(time_, azc_, Weighting::wd, "azc", 10.0);
    EXPECT_EQ(fields[2], format_number(e.measures.aw));
    EXPECT_NEAR(std::stod(fields[2]), magnitude(Weighting::wd, 1.0) / std::sqrt(2.0), 1e-3);
    // Wf and We have no comfort band.
    const Outcome wf = run({"comfort", csv.string(), "--column", "azc", "--weighting", "wf"});
    ASSERT_EQ(wf.exit_code, 0) << wf.err;
    EXPECT_TRUE(lines_of(wf.out).at(1).ends_with(",n/a")) << wf.out;
}

TEST_F(ComfortCliTest, MissingFile_IsExitTwo) {
    const Outcome o = run({"comfort", (dir_ / "nope.csv").string(), "--column", "azc"});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
    EXPECT_NE(o.err.find("cannot open"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("nope.csv"), std::string::npos) << o.err;
}

TEST_F(ComfortCliTest, UnknownColumn_SuggestsTheClosest) {
    const fs::path csv = write_signal("p.csv", 1000.0, 2.0, 5.0, 1.0);
    const Outcome o = run({"comfort", csv.string(), "--column", "azx"});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
    EXPECT_NE(o.err.find("no column 'azx' (did you mean 'azc'?)"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("'time', 'zc', 'azc'"), std::string::npos) << o.err;
}

TEST_F(ComfortCliTest, UnknownWeighting_SuggestsTheClosest) {
    const fs::path csv = write_signal("p.csv", 1000.0, 2.0, 5.0, 1.0);
    const Outcome o = run({"comfort", csv.string(), "--column", "azc", "--weighting", "wkk"});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
    EXPECT_NE(o.err.find("unknown weighting 'wkk' (did you mean 'wk'?)"), std::string::npos) << o.err;
}

TEST_F(ComfortCliTest, UnderSampledSignal_IsRefused) {
    const fs::path csv = write_signal("coarse.csv", 200.0, 5.0, 2.0, 1.0);
    const Outcome o = run({"comfort", csv.string(), "--column", "azc"});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
    EXPECT_NE(o.err.find("sampled at 200 Hz"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("at least 400 Hz"), std::string::npos) << o.err;
}

TEST_F(ComfortCliTest, NonUniformSignal_IsRefused) {
    const fs::path csv = write("uneven.csv", "time,azc\n0,0\n0.001,1\n0.002,0\n0.0035,1\n0.0045,0\n");
    const Outcome o = run({"comfort", csv.string(), "--column", "azc"});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_NE(o.err.find("not uniformly sampled"), std::string::npos) << o.err;
}

TEST_F(ComfortCliTest, SlowButAcceptedRateAndShortRecord_Warn) {
    const fs::path csv = write_signal("short.csv", 500.0, 0.5, 5.0, 1.0);
    const Outcome o = run({"comfort", csv.string(), "--column", "azc"});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_NE(o.err.find("warning: 'azc' is sampled at 500 Hz"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("mtvv is nan"), std::string::npos) << o.err;
    const auto fields = fields_of(lines_of(o.out).at(1));
    ASSERT_EQ(fields.size(), 7u);
    EXPECT_EQ(fields[4], "nan");
}

TEST_F(ComfortCliTest, MissingColumnOption_IsUsageError) {
    const fs::path csv = write_signal("p.csv", 1000.0, 2.0, 5.0, 1.0);
    const Outcome o = run({"comfort", csv.string()});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
}

TEST(ComfortSignalTable, QuotedNamesCommentsAndBadFields) {
    const fs::path p = fs::temp_directory_path() / ("gravelsim_signal_table_" + std::to_string(::getpid()) + ".csv");
    std::ofstream(p) << "# a note\n"
                        "time,\"v(a,b)\",label\r\n"
                        "0,1.5,x\n"
                        "\n"
                        "0.001,-2e-3,y\n"
                        "# gravelsim: partial\n";
    const SignalTable table = SignalTable::read(p);
    EXPECT_EQ(table.names(), (std::vector<std::string>{"time", "v(a,b)", "label"}));
    EXPECT_EQ(table.rows(), 2u);
    ASSERT_TRUE(table.find("V(A,B)"));
    const auto v = table.column(*table.find("v(a,b)"));
    ASSERT_EQ(v.size(), 2u);
    EXPECT_EQ(v[0], 1.5);
    EXPECT_EQ(v[1], -2e-3);
    EXPECT_FALSE(table.find("nothing"));
    try {
        (void)table.column(2);
        ADD_FAILURE() << "a text column is not a signal";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(":3: column 'label': 'x' is not a number"), std::string::npos) << e.what();
    }
    std::ofstream(p) << "time,azc\n0,1\n0.001\n";
    try {
        (void)SignalTable::read(p);
        ADD_FAILURE() << "a short row must be refused";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(":3: expected 2 fields as in the header, found 1"), std::string::npos)
            << e.what();
    }
    std::ofstream(p) << "0,1\n0.001,2\n";
    EXPECT_THROW((void)SignalTable::read(p), std::runtime_error) << "no header";
    fs::remove(p);
}

}  // namespace
}  // namespace gravelsim::comfort
