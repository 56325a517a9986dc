#pragma once
// Runs ngspice as a reference simulator for cross-check tests.
// Header-only so any test folder can use it without build changes.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace gravelsim::test_support {

// One transient run: time[i] is the i-th accepted time point, columns[j][i]
// the value of the j-th requested vector there.
struct NgspiceTable {
    std::vector<std::string> names;
    std::vector<double> time;
    std::vector<std::vector<double>> columns;
};

// The ngspice executable on PATH, or nullopt so callers can skip.
inline std::optional<std::filesystem::path> find_ngspice() {
    const char* path = std::getenv("PATH");
    if (path == nullptr) return std::nullopt;
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (dir.empty()) continue;
        std::filesystem::path candidate = std::filesystem::path(dir) / "ngspice";
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return std::nullopt;
}

namespace detail {

// Removes the scratch directory even when a check throws.
class ScratchDir {
public:
    ScratchDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "gravelsim-ngspice-XXXXXX").string();
        if (::mkdtemp(pattern.data()) == nullptr)
            throw std::runtime_error("cannot create scratch directory: " + std::string(std::strerror(errno)));
        path_ = pattern;
    }
    ~ScratchDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

inline std::string trimmed_lower(const std::string& line) {
    std::size_t begin = line.find_first_not_of(" \t\r");
    if (begin == std::string::npos) return {};
    std::size_t end = line.find_last_not_of(" \t\r");
    std::string out = line.substr(begin, end - begin + 1);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// The caller's netlist may or may not end in .end; the control block has to
// go before it either way.
inline std::string without_end_card(const std::string& netlist) {
    std::vector<std::string> lines;
    std::stringstream in(netlist);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    while (!lines.empty() && trimmed_lower(lines.back()).empty()) lines.pop_back();
    if (!lines.empty() && trimmed_lower(lines.back()) == ".end") lines.pop_back();
    std::string out;
    for (const auto& line : lines) out += line + '\n';
    return out;
}

// Exit status of ngspice -b on the netlist, its console output in the log.
inline int run_batch(const std::filesystem::path& ngspice, const std::filesystem::path& netlist,
                     const std::filesystem::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::string program = ngspice.string();
    std::string batch = "-b";
    std::string input = netlist.string();
    char* argv[] = {program.data(), batch.data(), input.data(), nullptr};
    pid_t pid = 0;
    int spawn_error = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawn_error != 0) throw std::runtime_error("cannot start " + program + ": " + std::strerror(spawn_error));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) throw std::runtime_error("waiting for ngspice failed: " + std::string(std::strerror(errno)));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::optional<std::string> first_error_line(const std::string& log) {
    std::stringstream in(log);
    for (std::string line; std::getline(in, line);) {
        std::string lower = trimmed_lower(line);
        if (lower.starts_with("circuit:")) continue;  // echoes the title, which may say anything
        if (lower.find("error") != std::string::npos || lower.find("aborted") != std::string::npos) return line;
    }
    return std::nullopt;
}

inline NgspiceTable parse_wrdata(const std::string& text, const std::vector<std::string>& vectors) {
    NgspiceTable table;
    table.names = vectors;
    table.columns.resize(vectors.size());
    std::stringstream in(text);
    std::string line;
    // wr_vecnames puts a header first; its width confirms wr_singlescale took effect.
    if (!std::getline(in, line)) throw std::runtime_error("ngspice wrote an empty table");
    std::stringstream header(line);
    std::size_t header_fields = 0;
    for (std::string field; header >> field;) ++header_fields;
    if (header_fields != vectors.size() + 1)
        throw std::runtime_error("unexpected ngspice table header: " + line);
    while (std::getline(in, line)) {
        if (trimmed_lower(line).empty()) continue;
        const char* cursor = line.c_str();
        std::vector<double> row;
        for (;;) {
            char* end = nullptr;
            double v = std::strtod(cursor, &end);
            if (end == cursor) break;
            row.push_back(v);
            cursor = end;
        }
        if (row.size() != vectors.size() + 1) throw std::runtime_error("malformed ngspice table row: " + line);
        table.time.push_back(row[0]);
        for (std::size_t j = 0; j < vectors.size(); ++j) table.columns[j].push_back(row[j + 1]);
    }
    return table;
}

}  // namespace detail

// Runs one ngspice analysis command (`analysis` is "tran 1m 1" or "ac dec 10 1 1k")
// on the netlist (title line first, no .control block, .end optional) and
// returns the requested vectors at every point ngspice computed, in
// NgspiceTable::time (the time or the frequency), written with 17
// significant digits so they read back exactly. nullopt if ngspice is not
// installed; throws std::runtime_error, quoting ngspice's console, if it fails.
inline std::optional<NgspiceTable> run_ngspice_analysis(const std::string& netlist_text_without_control,
                                                        const std::string& analysis,
                                                        const std::vector<std::string>& vectors) {
    auto ngspice = find_ngspice();
    if (!ngspice) return std::nullopt;
    if (vectors.empty()) throw std::runtime_error("an ngspice run needs at least one vector");

    detail::ScratchDir scratch;
    const auto netlist_path = scratch.path() / "circuit.cir";
    const auto table_path = scratch.path() / "table.txt";
    const auto log_path = scratch.path() / "ngspice.log";

    std::string deck = detail::without_end_card(netlist_text_without_control);
    deck += ".control\n";
    deck += "set numdgt=17\n";
    deck += "set wr_singlescale\n";
    deck += "set wr_vecnames\n";
    deck += analysis + "\n";
    deck += "wrdata " + table_path.string();
    for (const auto& v : vectors) deck += " " + v;
    // Without quit, ngspice -b exits with status 1 even after a clean run.
    deck += "\nquit\n.endc\n.end\n";
    {
        std::ofstream out(netlist_path);
        out << deck;
        if (!out) throw std::runtime_error("cannot write " + netlist_path.string());
    }

    int status = detail::run_batch(*ngspice, netlist_path, log_path);
    auto failure = [&](const std::string& what) {
        return std::runtime_error("ngspice " + what + "\n--- netlist ---\n" + deck + "--- ngspice output ---\n" +
                                  detail::read_text(log_path));
    };
    if (status != 0) throw failure("exited with status " + std::to_string(status));
    // A failed analysis (timestep too small, singular matrix) still exits 0
    // and may leave a truncated table, so its console has to be read too.
    if (auto line = detail::first_error_line(detail::read_text(log_path))) throw failure("reported: " + *line);
    if (!std::filesystem::exists(table_path)) throw failure("wrote no table");
    try {
        return detail::parse_wrdata(detail::read_text(table_path), vectors);
    } catch (const std::runtime_error& e) {
        throw failure(e.what());
    }
}

// `.tran tran_args` (e.g. "1u 1m"): vectors such as "v(1)", "i(v1)" at every time point.
inline std::optional<NgspiceTable> run_ngspice(const std::string& netlist_text_without_control,
                                               const std::string& tran_args,
                                               const std::vector<std::string>& vectors) {
    return run_ngspice_analysis(netlist_text_without_control, "tran " + tran_args, vectors);
}

}  // namespace gravelsim::test_support
