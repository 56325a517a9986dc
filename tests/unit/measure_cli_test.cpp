// .meas through the real executable: tran and ac results on stderr and in
// BASE.meas.csv, a measurement that finds no crossing reported at its card
// and written as nan while the run still succeeds.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;

using test::read_file;

class MeasureCli : public test::ScratchDirTest {};

TEST_F(MeasureCli, TranAndAcMeasurementsGoToStderrAndTheMeasTable) {
    const fs::path netlist = write("rc.cir", R"(RC low-pass, charged from rest and swept
V1 in 0 1 AC 1
R1 in out 1k
C1 out 0 1u IC=0
.tran 10u 5m UIC
.ac dec 100 1 100k
.meas tran t50 WHEN v(out)=0.5
.meas tran never WHEN v(out)=2 RISE=1
.meas ac f3db WHEN vdb(out)=-3
)");
    const test::Outcome o = run({"run", netlist.string(), "-o", (dir_ / "base").string()});
    const std::string& messages = o.err;
    EXPECT_EQ(o.exit_code, 0) << messages;
    EXPECT_NE(messages.find(netlist.string() + ":8:1: warning: .meas never:"), std::string::npos) << messages;
    EXPECT_NE(messages.find("never = failed"), std::string::npos) << messages;
    EXPECT_NE(messages.find("t50 = "), std::string::npos) << messages;
    EXPECT_NE(messages.find("f3db = "), std::string::npos) << messages;

    std::map<std::string, std::string> table;
    std::stringstream rows(read_file(dir_ / "base.meas.csv"));
    std::string line;
    ASSERT_TRUE(std::getline(rows, line));
    EXPECT_EQ(line, "name,value");
    while (std::getline(rows, line)) table[line.substr(0, line.find(','))] = line.substr(line.find(',') + 1);
    ASSERT_EQ(table.size(), 3u);
    // RC ln 2 and fc sqrt(10^0.3 - 1) within the interpolation between rows / sweep points.
    EXPECT_NEAR(std::stod(table["t50"]), 1e-3 * std::log(2.0), 5e-8);
    const double fc = 1 / (2 * std::numbers::pi * 1e-3);
    EXPECT_NEAR(std::stod(table["f3db"]), fc * std::sqrt(std::pow(10.0, 0.3) - 1), 1e-3 * fc);
    EXPECT_EQ(table["never"], "nan");
}

}  // namespace
}  // namespace gravelsim
