// The same netlist run twice gives byte-identical CSV: no uninitialised
// memory, hash-order or thread-timing dependence reaches the output. Runs the
// real executable on every example netlist and on a network that exercises
// the random ISO 8608 road, the delayed actuator and the sparse solver.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;

using test::read_file;
using test::shell_quoted;

class Reproducibility : public test::ScratchDirTest {
protected:
    // The CSV of one run (written with -o); fails the test if the run fails.
    std::string run_once(const fs::path& netlist, const std::string& tag) const {
        const fs::path csv = dir_ / (tag + ".csv");
        const fs::path err = dir_ / (tag + ".err");
        std::string command = shell_quoted(GRAVELSIM_EXECUTABLE) + " run " + shell_quoted(netlist.string()) + " -o " +
                              shell_quoted(csv.string()) + " 2>" + shell_quoted(err.string()) + " </dev/null";
        int status = std::system(command.c_str());
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << netlist << ":\n" << read_file(err);
        return read_file(csv);
    }

    void expect_identical_runs(const fs::path& netlist) const {
        std::string first = run_once(netlist, "first");
        std::string second = run_once(netlist, "second");
        ASSERT_FALSE(first.empty()) << netlist;
        EXPECT_GT(std::count(first.begin(), first.end(), '\n'), 2) << netlist;
        EXPECT_TRUE(first == second) << netlist << ": two runs wrote different CSV (" << first.size() << " and "
                                     << second.size() << " bytes)";
    }
};

TEST_F(Reproducibility, EveryExampleNetlist_TwoRunsWriteByteIdenticalCsv) {
    std::vector<fs::path> netlists;
    for (const auto& entry : fs::directory_iterator(fs::path(GRAVELSIM_SOURCE_DIR) / "netlists")) {
        const auto ext = entry.path().extension();
        if (ext == ".cir" || ext == ".net") netlists.push_back(entry.path());
    }
    std::sort(netlists.begin(), netlists.end());
    ASSERT_FALSE(netlists.empty());
    for (const auto& netlist : netlists) expect_identical_runs(netlist);
}

TEST_F(Reproducibility, RandomRoadDelayAndSparseSolver_TwoRunsWriteByteIdenticalCsv) {
    const fs::path netlist = dir_ / "iso_quarter.cir";
    std::ofstream(netlist) << "Quarter car on an ISO 8608 class C road with a delayed actuator, KLU\n"
                              ".road rough iso8608 class=C seed=42 count=300\n"
                              "mass body s m=400\n"
                              "mass wheel u m=40\n"
                              "spring ks s u k=20000\n"
                              "damper bs s u b=1500\n"
                              "spring kt u t k=200000\n"
                              "displacement road t 0 road=rough speed=15\n"
                              "actuator act s u sense={-0.5*i(ks)} delay=0.002\n"
                              ".options solver=klu\n"
                              ".tran 1m 0.5\n"
                              ".print tran v(s) x(s) a(s) i(ks) i(act)\n"
                              ".end\n";
    expect_identical_runs(netlist);
}

}  // namespace
}  // namespace gravelsim
