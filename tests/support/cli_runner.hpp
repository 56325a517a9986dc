#pragma once
// What the tests that run the real gravelsim executable share: a scratch
// directory per test, a command line for sh with every word quoted, and the
// exit code and both streams of the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace gravelsim::test {

namespace fs = std::filesystem;

struct Outcome {
    int exit_code = -1;  // 128 + signal if the process was killed
    std::string out;     // standard output
    std::string err;     // standard error
};

std::string read_file(const fs::path& path);
std::vector<std::string> lines_of(const std::string& text);
std::vector<std::string> fields_of(const std::string& line);
// The comma-separated fields of a CSV row read as numbers (strtod: a header gives zeros).
std::vector<double> numbers_of(const std::string& line);
// One word for sh, whatever it holds.
std::string shell_quoted(const std::string& word);
// The exit code of a std::system() status, 128 + signal for a killed process.
int exit_code_of(int status);

// Runs `executable` with `args` (each one word) through sh, after `prefix`
// (such as "mpirun -n 2 "), with standard input from /dev/null; the streams
// are captured through files in `dir`, which are removed afterwards.
Outcome run_captured(const fs::path& dir, const std::string& executable, const std::vector<std::string>& args,
                     const std::string& prefix = "");

// A fixture owning a fresh directory named after the test and the process,
// removed after the test.
class ScratchDirTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;

    fs::path write(const std::string& name, const std::string& text) const;
#ifdef GRAVELSIM_EXECUTABLE
    // The executable under test (a compile definition of the test binaries).
    Outcome run(const std::vector<std::string>& args, const std::string& prefix = "") const {
        return run_captured(dir_, GRAVELSIM_EXECUTABLE, args, prefix);
    }
#endif

    fs::path dir_;
};

}  // namespace gravelsim::test
