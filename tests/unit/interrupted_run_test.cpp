// Runs that do not finish: the real executable in a child process, stopped by
// SIGINT/SIGTERM while it writes, or failing in the integrator, with and
// without --keep-partial. The truths: the exit code convention (128 + signal,
// 1 for a failed simulation), the all-or-nothing output file, the .tran
// grid (kept rows are its first rows, exactly), and for the failing network
// the RC network's closed-form response.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using test::fields_of;
using test::lines_of;
using test::read_file;

// Four million rows of an RC network (about 200 MB, several seconds); the
// first 1 MiB of them reaches the temporary file within milliseconds.
constexpr double long_tstep = 1e-6;
constexpr const char* long_netlist =
    "A long run\n"
    "V1 a 0 SIN(0 1 1)\n"
    "R1 a b 1k\n"
    "C1 b 0 1u\n"
    ".tran 1u 4\n"
    ".print tran v(b) i(v1)\n"
    ".end\n";

// An RC low-pass driven through a gain of 10 by a 1 kHz sine, plus a ramp
// that is zero until 5 ms and then rises towards 1e308 V within 1 ms: its
// slope is not a finite number, so the integrator cannot leave t = 5 ms.
// Before that, v(c) is the low-pass's response to 10 sin(wt) from rest.
constexpr double overflow_tstep = 1e-5;
constexpr double overflow_break = 5e-3;
constexpr const char* overflowing_netlist =
    "Overflowing drive\n"
    "V1 a 0 PWL(0 0 5m 0 6m 1e308)\n"
    "V2 s a SIN(0 1 1k)\n"
    "R1 s 0 1k\n"
    "E1 b 0 s 0 10\n"
    "R2 b c 1k\n"
    "C1 c 0 1u\n"
    ".tran 10u 10m\n"
    ".print tran v(c)\n"
    ".end\n";

// tau v' + v = 10 sin(wt), v(0) = 0, tau = R2 C1 = 1 ms.
double low_pass_solution(double t) {
    const double tau = 1e-3;
    const double w = 2.0 * 3.14159265358979323846 * 1e3;
    const double phase = std::atan(w * tau);
    const double amplitude = 10.0 / std::sqrt(1.0 + w * tau * w * tau);
    return amplitude * (std::sin(w * t - phase) + std::sin(phase) * std::exp(-t / tau));
}

struct Finished {
    bool exited = false;
    int exit_code = -1;
    int signal = 0;
};

class InterruptedRunTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / fmt::format("gravelsim_stop_{}_{}", info->name(), ::getpid());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (child_ > 0) {
            ::kill(child_, SIGKILL);
            ::waitpid(child_, nullptr, 0);
        }
        std::error_code ignored;
        fs::remove_all(dir_, ignored);
    }

    fs::path write(const std::string& name, const std::string& text) const {
        fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }

    // Starts the executable with these arguments; stdout and stderr go to files.
    void start(const std::vector<std::string>& args) {
        std::vector<std::string> words{GRAVELSIM_EXECUTABLE};
        words.insert(words.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& w : words) argv.push_back(w.data());
        argv.push_back(nullptr);
        const std::string out = (dir_ / "stdout.txt").string();
        const std::string err = (dir_ / "stderr.txt").string();
        child_ = ::fork();
        ASSERT_GE(child_, 0);
        if (child_ == 0) {
            int in = ::open("/dev/null", O_RDONLY);
            int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (in < 0 || o < 0 || e < 0) ::_exit(126);
            ::dup2(in, 0);
            ::dup2(o, 1);
            ::dup2(e, 2);
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
    }

    // The child's temporary output file, once it holds at least `bytes`.
    std::optional<fs::path> wait_for_temporary(const fs::path& target, std::uintmax_t bytes) {
        const fs::path temporary = target.string() + ".tmp." + std::to_string(child_);
        const auto deadline = std::chrono::steady_clock::now() + 120s;
        while (std::chrono::steady_clock::now() < deadline) {
            std::error_code ec;
            auto size = fs::file_size(temporary, ec);
            if (!ec && size >= bytes) return temporary;
            int status = 0;
            if (::waitpid(child_, &status, WNOHANG) == child_) {
                child_ = -1;
                ADD_FAILURE() << "the run ended before writing: " << read_file(dir_ / "stderr.txt");
                return std::nullopt;
            }
            std::this_thread::sleep_for(5ms);
        }
        ADD_FAILURE() << "no output reached " << temporary << " within 120 s";
        return std::nullopt;
    }

    // Waits for the child to end; kills it (and fails) if it ignores the signal.
    Finished wait_for_end(std::chrono::seconds limit) {
        Finished f;
        const auto deadline = std::chrono::steady_clock::now() + limit;
        int status = 0;
        for (;;) {
            pid_t done = ::waitpid(child_, &status, WNOHANG);
            if (done == child_) break;
            if (std::chrono::steady_clock::now() > deadline) {
                ADD_FAILURE() << "the run did not stop within " << limit.count() << " s of the signal";
                ::kill(child_, SIGKILL);
                ::waitpid(child_, &status, 0);
                break;
            }
            std::this_thread::sleep_for(5ms);
        }
        child_ = -1;
        f.exited = WIFEXITED(status);
        if (f.exited) f.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) f.signal = WTERMSIG(status);
        return f;
    }

    // Everything in the directory except the netlists and the captured streams.
    std::vector<std::string> results_left() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir_)) {
            std::string name = entry.path().filename().string();
            if (!name.ends_with(".cir") && name != "stdout.txt" && name != "stderr.txt") names.push_back(name);
        }
        return names;
    }

    std::string messages() const { return read_file(dir_ / "stderr.txt"); }

    // Interrupts a long run once rows are being written, and returns how it ended.
    Finished interrupt_long_run(int signal, bool keep_partial, const fs::path& csv) {
        auto netlist = write("long.cir", long_netlist);
        std::vector<std::string> args{"run", netlist.string(), "-o", csv.string()};
        if (keep_partial) args.push_back("--keep-partial");
        start(args);
        if (child_ <= 0) return {};
        // Past the first block of the writer's buffer (1 MiB): rows are on disk.
        if (!wait_for_temporary(csv, 1 << 20)) return {};
        EXPECT_EQ(::kill(child_, signal), 0);
        return wait_for_end(60s);
    }

    fs::path dir_;
    pid_t child_ = -1;
};

// The rows of a kept table: each is complete and the times are exactly the
// first rows of the grid t_k = k * tstep (tstart = 0). Returns the last time.
double expect_grid_prefix(const std::vector<std::string>& rows, std::size_t columns, double tstep) {
    for (std::size_t k = 0; k < rows.size(); ++k) {
        auto fields = fields_of(rows[k]);
        EXPECT_EQ(fields.size(), columns) << "row " << k << " is cut short: " << rows[k];
        if (fields.empty()) continue;
        EXPECT_EQ(std::strtod(fields[0].c_str(), nullptr), static_cast<double>(k) * tstep) << "row " << k;
    }
    return rows.empty() ? 0.0 : static_cast<double>(rows.size() - 1) * tstep;
}

// "# stopped at t=T : reason" -> T (NaN if the line has another form).
double stopped_time(const std::string& line) {
    const std::string prefix = "# stopped at t=";
    if (!line.starts_with(prefix)) return std::nan("");
    return std::strtod(line.c_str() + prefix.size(), nullptr);
}

TEST_F(InterruptedRunTest, Sigint_Exits130AndLeavesNoFileAndNoTemporary) {
    const fs::path csv = dir_ / "out.csv";
    Finished f = interrupt_long_run(SIGINT, false, csv);
    EXPECT_TRUE(f.exited) << "killed by signal " << f.signal << " instead of exiting cleanly";
    EXPECT_EQ(f.exit_code, 130) << messages();
    EXPECT_NE(messages().find("gravelsim: interrupted by SIGINT at t = "), std::string::npos) << messages();
    EXPECT_NE(messages().find("no result file was written"), std::string::npos) << messages();
    EXPECT_FALSE(fs::exists(csv));
    EXPECT_TRUE(results_left().empty()) << "left behind: " << results_left().front();
}

TEST_F(InterruptedRunTest, SweepSigint_StopsAtTheRunningPointAndWritesNoSummary) {
    // Three points of the long run; the signal comes while the first writes its waveforms.
    std::string netlist_text = long_netlist;
    netlist_text.replace(netlist_text.find("R1 a b 1k"), 9, "R1 a b {r}\n.step param r list 1k 2k 3k");
    auto netlist = write("sweep.cir", netlist_text);
    const fs::path summary = dir_ / "summary.csv";
    const fs::path waves = dir_ / "waves";
    start({"sweep", netlist.string(), "-o", summary.string(), "--keep-waveforms", waves.string(), "-j", "1",
           "--quiet"});
    if (child_ <= 0) return;
    if (!wait_for_temporary(waves / "point_0001.csv", 1 << 20)) return;
    EXPECT_EQ(::kill(child_, SIGINT), 0);
    Finished f = wait_for_end(60s);
    EXPECT_TRUE(f.exited) << "killed by signal " << f.signal << " instead of exiting cleanly";
    EXPECT_EQ(f.exit_code, 130) << messages();
    EXPECT_NE(messages().find("gravelsim: interrupted by SIGINT after 0 of 3 points; no summary written"),
              std::string::npos)
        << messages();
    EXPECT_FALSE(fs::exists(summary));
    EXPECT_EQ(results_left(), std::vector<std::string>{"waves"});
    EXPECT_TRUE(fs::is_empty(waves)) << "the unfinished point's waveform file must be gone";
}

TEST_F(InterruptedRunTest, Sigterm_Exits143AndLeavesAnExistingFileAsItWas) {
    const fs::path csv = dir_ / "out.csv";
    std::ofstream(csv) << "earlier results\n";
    Finished f = interrupt_long_run(SIGTERM, false, csv);
    EXPECT_TRUE(f.exited) << "killed by signal " << f.signal << " instead of exiting cleanly";
    EXPECT_EQ(f.exit_code, 143) << messages();
    EXPECT_NE(messages().find("interrupted by SIGTERM"), std::string::npos) << messages();
    EXPECT_EQ(read_file(csv), "earlier results\n");
    EXPECT_EQ(results_left(), std::vector<std::string>{"out.csv"});
}

TEST_F(InterruptedRunTest, SigintWithKeepPartial_KeepsAGridPrefixClosedByTheStopComment) {
    const fs::path csv = dir_ / "out.csv";
    Finished f = interrupt_long_run(SIGINT, true, csv);
    EXPECT_TRUE(f.exited);
    EXPECT_EQ(f.exit_code, 130) << messages();
    EXPECT_NE(messages().find("kept the partial tran results in '" + csv.string() + "'"), std::string::npos)
        << messages();
    EXPECT_EQ(results_left(), std::vector<std::string>{"out.csv"}) << "the temporary must be gone";
    auto lines = lines_of(read_file(csv));
    ASSERT_GE(lines.size(), 3u);
    EXPECT_EQ(lines.front(), "time,v(b),i(v1)");
    const std::string& last = lines.back();
    EXPECT_TRUE(last.ends_with(" : interrupted by SIGINT")) << last;
    std::vector<std::string> rows(lines.begin() + 1, lines.end() - 1);
    // At least the 1 MiB seen on disk before the signal.
    EXPECT_GT(rows.size(), 10'000u);
    double last_row = expect_grid_prefix(rows, 3, long_tstep);
    double stopped = stopped_time(last);
    EXPECT_GE(stopped, last_row) << last;
    EXPECT_LT(stopped, last_row + long_tstep) << "every grid time the integrator passed must have its row";
}

TEST_F(InterruptedRunTest, IntegratorFailureWithKeepPartial_KeepsTheExactRowsAndSaysWhy) {
    auto netlist = write("overflow.cir", overflowing_netlist);
    const fs::path csv = dir_ / "out.csv";
    start({"run", netlist.string(), "-o", csv.string(), "--keep-partial"});
    Finished f = wait_for_end(120s);
    EXPECT_EQ(f.exit_code, 1) << messages();
    EXPECT_NE(messages().find("gravelsim: error: transient analysis failed at t = 0.005 s: IDASolve returned IDA_"),
              std::string::npos)
        << messages();
    EXPECT_NE(messages().find("largest local errors in v(a)"), std::string::npos) << messages();
    EXPECT_NE(messages().find("kept the partial tran results in '" + csv.string() + "'"), std::string::npos)
        << messages();
    EXPECT_EQ(results_left(), std::vector<std::string>{"out.csv"});
    auto lines = lines_of(read_file(csv));
    ASSERT_GE(lines.size(), 3u) << messages();
    EXPECT_EQ(lines.front(), "time,v(c)");
    const std::string& last = lines.back();
    EXPECT_TRUE(last.starts_with("# stopped at t=0.005 : IDASolve returned IDA_")) << last;
    std::vector<std::string> rows(lines.begin() + 1, lines.end() - 1);
    double last_row = expect_grid_prefix(rows, 2, overflow_tstep);
    // Every row up to the failure, the one at 5 ms included, and none after it.
    EXPECT_EQ(rows.size(), 501u);
    EXPECT_DOUBLE_EQ(last_row, overflow_break);
    EXPECT_EQ(stopped_time(last), overflow_break);
    // The kept rows are the network's solution, not debris of the collapse.
    for (std::size_t k = 0; k < rows.size(); k += 50) {
        auto fields = fields_of(rows[k]);
        const double t = static_cast<double>(k) * overflow_tstep;
        EXPECT_NEAR(std::strtod(fields[1].c_str(), nullptr), low_pass_solution(t), 1e-4) << "t = " << t;
    }
}

TEST_F(InterruptedRunTest, IntegratorFailureWithoutKeepPartial_LeavesNothing) {
    auto netlist = write("overflow.cir", overflowing_netlist);
    const fs::path csv = dir_ / "out.csv";
    start({"run", netlist.string(), "-o", csv.string()});
    Finished f = wait_for_end(120s);
    EXPECT_EQ(f.exit_code, 1) << messages();
    EXPECT_EQ(messages().find("kept"), std::string::npos) << messages();
    EXPECT_FALSE(fs::exists(csv));
    EXPECT_TRUE(results_left().empty());
}

TEST_F(InterruptedRunTest, IntegratorFailureWithKeepPartialOnStdout_EndsTheStreamWithTheComment) {
    auto netlist = write("overflow.cir", overflowing_netlist);
    start({"run", netlist.string(), "--keep-partial"});
    Finished f = wait_for_end(120s);
    EXPECT_EQ(f.exit_code, 1) << messages();
    EXPECT_NE(messages().find("kept the partial tran results in standard output"), std::string::npos) << messages();
    auto lines = lines_of(read_file(dir_ / "stdout.txt"));
    ASSERT_EQ(lines.size(), 503u);
    EXPECT_TRUE(lines.back().starts_with("# stopped at t=0.005 : ")) << lines.back();
}

}  // namespace
}  // namespace gravelsim
