#include "support/cli_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace gravelsim::test {

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> fields_of(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
    return fields;
}

std::vector<double> numbers_of(const std::string& line) {
    std::vector<double> values;
    for (const auto& field : fields_of(line)) values.push_back(std::strtod(field.c_str(), nullptr));
    return values;
}

std::string shell_quoted(const std::string& word) {
    std::string out = "'";
    for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

int exit_code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

Outcome run_captured(const fs::path& dir, const std::string& executable, const std::vector<std::string>& args,
                     const std::string& prefix) {
    std::string command = prefix + shell_quoted(executable);
    for (const auto& a : args) command += " " + shell_quoted(a);
    const fs::path out = dir / "stdout.txt";
    const fs::path err = dir / "stderr.txt";
    command += " >" + shell_quoted(out.string()) + " 2>" + shell_quoted(err.string()) + " </dev/null";
    Outcome o;
    o.exit_code = exit_code_of(std::system(command.c_str()));
    o.out = read_file(out);
    o.err = read_file(err);
    std::error_code ignored;
    fs::remove(out, ignored);
    fs::remove(err, ignored);
    return o;
}

void ScratchDirTest::SetUp() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Parameterised tests have '/' in their names.
    std::string name = std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid());
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("gravelsim_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
}

void ScratchDirTest::TearDown() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
}

fs::path ScratchDirTest::write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

}  // namespace gravelsim::test
