// The real gravelsim executable: exit codes, where CSV and messages go, the
// header format, -o's all-or-nothing file, --param, check, --help/--version.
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

#include <fmt/format.h>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;

using test::lines_of;
using test::Outcome;
using test::read_file;

// A fresh directory per test holding the netlists and the outputs.
class CliTest : public test::ScratchDirTest {
protected:
    // Everything in the directory except the netlists the test wrote.
    std::vector<std::string> stray_files() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir_)) {
            std::string name = entry.path().filename().string();
            if (!name.ends_with(".cir")) names.push_back(name);
        }
        return names;
    }
};

constexpr const char* good_netlist =
    "Header and round-trip check\n"
    ".param r=10\n"
    "V1 a 0 SIN(0 1 1k)\n"
    "R1 a nf {r}\n"
    "L1 nf b 1m\n"
    "R2 b 0 100\n"
    ".tran 0.1m 1m\n"
    ".print tran V(NF) I(L1) v(A,B)\n"
    ".end\n";

// 0.1m steps over 1m: the rows are t = 0, 0.1m, ..., 1m.
constexpr std::size_t good_rows = 11;

// Passes every check but the step budget is far too small.
constexpr const char* step_starved_netlist =
    "Too few steps allowed\n"
    "V1 a 0 SIN(0 1 1k)\n"
    "R1 a b 1k\n"
    "C1 b 0 1u\n"
    // IDAS, which takes steps (the modal integrator would take this exactly).
    ".options maxsteps=5 integrator=bdf\n"
    ".tran 10u 10m\n"
    ".print tran v(b)\n"
    ".end\n";

// v(a) = 1 * v(a): no wiring mistake the topology check knows, but the DC
// operating point does not determine v(a).
constexpr const char* singular_netlist =
    "A controlled source that fixes nothing\n"
    "E1 a 0 a 0 1\n"
    "R1 a 0 1k\n"
    ".tran 1u 1m\n"
    ".print tran v(a)\n"
    ".end\n";

constexpr const char* bad_netlist =
    "Two mistakes\n"
    "V1 a 0 1\n"
    "C1 a b 0\n"
    "X1 a b quartr\n"
    ".tran 1u 1m\n"
    ".end\n";

TEST_F(CliTest, Run_WritesCsvToStdoutAndExitsZero) {
    auto netlist = write("good.cir", good_netlist);
    Outcome o = run({"run", netlist.string()});
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.err, "");
    auto lines = lines_of(o.out);
    ASSERT_EQ(lines.size(), good_rows + 1) << o.out;
    // The columns are time, v(nf), i(l1) and v(a,b), lower-cased as printed;
    // a name holding a comma is quoted (RFC 4180) so CSV readers see four fields.
    EXPECT_EQ(lines[0], "time,v(nf),i(l1),\"v(a,b)\"");
    EXPECT_EQ(std::count(lines[1].begin(), lines[1].end(), ','), 3) << lines[1];
    EXPECT_TRUE(lines[1].starts_with("0,")) << lines[1];
    EXPECT_TRUE(lines.back().starts_with("0.001,") || lines.back().starts_with("1e-03,")) << lines.back();
}

TEST_F(CliTest, RunWithOutputFile_WritesTheCompleteFileAndNothingToStdout) {
    auto netlist = write("good.cir", good_netlist);
    Outcome to_stdout = run({"run", netlist.string()});
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.out, "");
    ASSERT_TRUE(fs::exists(csv));
    // The same table as on stdout, to the last digit and the final newline.
    EXPECT_EQ(read_file(csv), to_stdout.out);
    EXPECT_EQ(stray_files(), std::vector<std::string>{"out.csv"}) << "a temporary file was left behind";
}

TEST_F(CliTest, DefaultColumns_WithoutPrintCard_AreEveryNodeAndBranch) {
    auto netlist = write("noprint.cir", "No print\nV1 in 0 1\nR1 in out 1k\nL1 out 0 1m\n.tran 0.1m 1m\n");
    Outcome o = run({"run", netlist.string()});
    EXPECT_EQ(o.exit_code, 0) << o.err;
    auto lines = lines_of(o.out);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines[0], "time,v(in),v(out),i(v1),i(l1)");
}

TEST_F(CliTest, ParamOverride_ChangesTheResult) {
    auto netlist = write("good.cir", good_netlist);
    Outcome plain = run({"run", netlist.string()});
    Outcome same = run({"run", netlist.string(), "--param", "r=10"});
    Outcome changed = run({"run", netlist.string(), "--param", "r=22"});
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    ASSERT_EQ(changed.exit_code, 0) << changed.err;
    EXPECT_EQ(same.out, plain.out) << "--param r=10 repeats the netlist's own value";
    EXPECT_NE(changed.out, plain.out);
    EXPECT_EQ(lines_of(changed.out).size(), lines_of(plain.out).size());
}

TEST_F(CliTest, ParamOverride_MatchingNothingOrMalformed_IsBadInput) {
    auto netlist = write("good.cir", good_netlist);
    Outcome unknown = run({"run", netlist.string(), "--param", "rr=22"});
    EXPECT_EQ(unknown.exit_code, 2);
    // --param values live in the pseudo-file "<command line>", one per line;
    // the caret marks the name that matches nothing.
    EXPECT_NE(unknown.err.find("<command line>:1:1: error: --param 'rr' matches no top-level .param (did you mean 'r'?)\n"
                               "    1 | rr=22\n"
                               "      | ^~\n"),
              std::string::npos)
        << unknown.err;
    EXPECT_EQ(unknown.out, "");

    Outcome malformed = run({"run", netlist.string(), "--param", "r"});
    EXPECT_EQ(malformed.exit_code, 2);
    EXPECT_NE(malformed.err.find("<command line>:1:1: error: --param expects NAME=VALUE, got 'r'"), std::string::npos)
        << malformed.err;
}

TEST_F(CliTest, BadInput_ReportsEveryErrorCompilerStyleAndExitsTwo) {
    auto netlist = write("bad.cir", bad_netlist);
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.out, "");
    const std::string path = netlist.string();
    EXPECT_NE(o.err.find(path + ":3:1: error: c1: capacitance must not be zero\n"
                                "    3 | C1 a b 0\n"
                                "      | ^~\n"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find(path + ":4:8: error: unknown subcircuit 'quartr'\n"
                                "    4 | X1 a b quartr\n"
                                "      |        ^~~~~~\n"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("gravelsim: 2 errors in " + path), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(csv));
    EXPECT_TRUE(stray_files().empty());
}

TEST_F(CliTest, NoTranCard_IsBadInputForRunAndForCheckAlike) {
    auto netlist = write("notran.cir", "Nothing to run\nV1 a 0 1\nR1 a 0 1k\n.end\n");
    for (const char* command : {"run", "check"}) {
        Outcome o = run({command, netlist.string()});
        EXPECT_EQ(o.exit_code, 2) << command;
        EXPECT_NE(o.err.find(netlist.string() + ":1:1: error: nothing to run: the netlist has no .tran, .ac, .dc, "
                                                ".psd, .op or .modes card"),
                  std::string::npos)
            << command << ": " << o.err;
    }
}

TEST_F(CliTest, SimulationFailure_ExitsOneAndLeavesNoFile) {
    auto netlist = write("starved.cir", step_starved_netlist);
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("gravelsim: error: transient analysis stopped at t = "), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("more than 5 steps (.options maxsteps)"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(csv)) << "a failed run must not leave a CSV that looks complete";
    EXPECT_TRUE(stray_files().empty()) << "a temporary file was left behind";
}

TEST_F(CliTest, SimulationFailure_LeavesAnExistingFileAsItWas) {
    // Never a partial table under the name: the rename happens only on success.
    auto netlist = write("starved.cir", step_starved_netlist);
    const fs::path csv = dir_ / "out.csv";
    std::ofstream(csv) << "earlier results\n";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_EQ(read_file(csv), "earlier results\n");
    EXPECT_EQ(stray_files(), std::vector<std::string>{"out.csv"});
}

TEST_F(CliTest, SingularOperatingPoint_ExitsOneNamingTheUnknown) {
    auto netlist = write("singular.cir", singular_netlist);
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("gravelsim: error: the DC operating point is singular; the network does not determine"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("v(a)"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(csv));
    EXPECT_TRUE(stray_files().empty());
}

TEST_F(CliTest, HoldOnANodeAnInductorShorts_ExitsOneNamingTheHoldAndTheInductor) {
    auto netlist = write("held_short.cir", "hold across an inductor\nL1 1 0 20\nR1 1 2 1k\nC1 2 0 1u\n"
                                           ".ic v(1)=0.5\n.tran 1m 10m\n.end\n");
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find(".ic v(1)=0.5 holds a node whose voltage the network already fixes at DC (through inductor "
                         "'l1'; an inductor is a short there)"),
              std::string::npos)
        << o.err;
    EXPECT_FALSE(fs::exists(csv));
}

// The hold that V1 overrides carries a current without a limit (1e10 A per
// volt in ngspice); H1 turns it into the voltage across C2 and the current
// of L1 (difftest seed 9033: ngspice starts L1 at 1.7e8 A).
TEST_F(CliTest, OverriddenHoldWhoseCurrentReachesAState_ExitsOneNamingTheState) {
    auto netlist = write("held_sensed.cir", "hold current sensed\nV1 1 0 DC 0\nR1 1 2 25\nC1 2 0 31n\n"
                                            "H1 4 0 V1 4.4\nC2 4 0 10n\nR3 4 5 108\nL1 5 0 8.6u\n"
                                            ".ic v(1)=0.41\n.tran 72n 7u\n.end\n");
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_NE(o.err.find("the DC operating point has no limit: the .ic holds v(1)=0.41 conflict with the sources"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("reaches v(4), a state"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(csv));
}

TEST_F(CliTest, HoldOnASourcesNode_WarnsAndRuns) {
    auto netlist = write("held_source.cir", "hold on a source\nV1 1 0 DC 1\nR1 1 2 1k\nC1 2 0 1u\n"
                                            ".ic v(1)=2\n.tran 10u 1m\n.end\n");
    const fs::path csv = dir_ / "out.csv";
    Outcome o = run({"run", netlist.string(), "-o", csv.string()});
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_NE(o.err.find("gravelsim: warning: .ic v(1)=2 conflicts with voltage source 'v1', which fixes that node at DC: as with ngspice's holds"),
              std::string::npos)
        << o.err;
    EXPECT_TRUE(fs::exists(csv));
}

TEST_F(CliTest, Check_PrintsOkAndRunsNothing) {
    // The step-starved netlist would fail if it ran; check must not run it.
    auto netlist = write("starved.cir", step_starved_netlist);
    Outcome o = run({"check", netlist.string()});
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.out, "");
    EXPECT_EQ(o.err, netlist.string() + ": ok: 3 elements, 3 unknowns\n");
    EXPECT_TRUE(stray_files().empty());
}

TEST_F(CliTest, Check_ReportsErrorsWithExitTwo) {
    auto netlist = write("bad.cir", bad_netlist);
    Outcome o = run({"check", netlist.string()});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_NE(o.err.find(netlist.string() + ":3:1: error: c1: capacitance must not be zero"), std::string::npos) << o.err;
}

TEST_F(CliTest, Check_AcceptsParamOverrides) {
    auto netlist = write("good.cir", good_netlist);
    EXPECT_EQ(run({"check", netlist.string(), "--param", "r=22"}).exit_code, 0);
    EXPECT_EQ(run({"check", netlist.string(), "--param", "q=22"}).exit_code, 2);
}

TEST_F(CliTest, BadUsage_ExitsTwo) {
    auto netlist = write("good.cir", good_netlist);
    Outcome unknown_option = run({"run", netlist.string(), "--frobnicate"});
    EXPECT_EQ(unknown_option.exit_code, 2);
    EXPECT_NE(unknown_option.err.find("frobnicate"), std::string::npos) << unknown_option.err;
    EXPECT_EQ(unknown_option.out.find("time,"), std::string::npos);

    Outcome missing_file = run({"run", (dir_ / "does-not-exist.cir").string()});
    EXPECT_EQ(missing_file.exit_code, 2);
    EXPECT_NE(missing_file.err.find("does-not-exist.cir"), std::string::npos) << missing_file.err;

    EXPECT_EQ(run({}).exit_code, 2) << "a subcommand is required";
    EXPECT_EQ(run({"simulate", netlist.string()}).exit_code, 2);
    EXPECT_EQ(run({"run"}).exit_code, 2) << "the netlist is required";
    EXPECT_EQ(run({"run", netlist.string(), "-o"}).exit_code, 2) << "-o needs a file name";
}

TEST_F(CliTest, HelpAndVersion_ExitZero) {
    Outcome help = run({"--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("run"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("check"), std::string::npos) << help.out;

    Outcome run_help = run({"run", "--help"});
    EXPECT_EQ(run_help.exit_code, 0);
    EXPECT_NE(run_help.out.find("--param"), std::string::npos) << run_help.out;
    EXPECT_NE(run_help.out.find("-o"), std::string::npos) << run_help.out;

    Outcome version = run({"--version"});
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_TRUE(version.out.starts_with("gravelsim ")) << version.out;
}

TEST_F(CliTest, Stats_GoToStderrAndLeaveTheCsvAlone) {
    auto netlist = write("good.cir", good_netlist);
    Outcome plain = run({"run", netlist.string()});
    Outcome o = run({"run", netlist.string(), "--stats"});
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.out, plain.out);
    EXPECT_NE(o.err.find(" steps, "), std::string::npos) << o.err;
}

}  // namespace
}  // namespace gravelsim
