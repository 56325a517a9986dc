#pragma once
// The library's in-memory front end (the Python package binds it): a netlist
// parsed and checked once, run as often as wanted with other parameters,
// its tables in memory. The same pipeline as `gravelsim run` (the same
// elaboration, analyses and rows), so the numbers are the CSV's.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gravelsim/analysis/stop_request.hpp"

namespace gravelsim {
class Diagnostics;
class SourceManager;
namespace netlist {
struct Netlist;
}
}  // namespace gravelsim

namespace gravelsim::api {

struct Diagnostic {
    std::string file;
    std::uint32_t line = 0;    // 1-based; 0 where the problem has no place
    std::uint32_t column = 0;  // 1-based
    std::string severity;      // "error", "warning", "note"
    std::string message;
};

// Bad input: every diagnostic, and what() the compiler-style text the CLI prints.
class NetlistError : public std::runtime_error {
public:
    NetlistError(const std::string& rendered, std::vector<Diagnostic> diagnostics)
        : std::runtime_error(rendered), diagnostics_(std::move(diagnostics)) {}
    [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

// One analysis's table: row-major values; `labels` holds the first field of
// tables whose rows are named (.op: "v(1)", "i(r1)").
struct Table {
    std::vector<std::string> columns;
    std::vector<std::string> labels;
    std::vector<double> values;
    [[nodiscard]] std::size_t width() const { return labels.empty() ? columns.size() : columns.size() - 1; }
    [[nodiscard]] std::size_t rows() const { return width() == 0 ? 0 : values.size() / width(); }
};

struct Measured {
    std::string name;
    double value;  // NaN where the measurement failed (the reason is among the warnings)
};

struct RunResult {
    std::optional<Table> op, tran, ac, psd, modes, dc;
    std::vector<Measured> measurements;  // .meas tran, then .meas ac, then .meas psd, then .meas dc
    std::vector<std::string> warnings;   // the netlist's and the run's, one message each
};

// A parameter override, NAME=VALUE as `--param` takes it.
struct Override {
    std::string name;
    std::string value;
};

struct RunOptions {
    std::vector<Override> parameters;
    // .options values replacing the netlist's: reltol, abstol, vntol, gmin,
    // maxsteps, itl1, gminsteps, srcsteps (positive; counts whole numbers).
    std::vector<std::pair<std::string, double>> solver_options;
    std::optional<double> tstop;        // replaces the .tran stop time
    const StopRequest* stop = nullptr;  // honoured at every integrator step
};

struct SensitivityOptions;
struct SensitivityResult;
class LoadedNetlist;
SensitivityResult sensitivities(const LoadedNetlist& netlist, const SensitivityOptions& options);

class LoadedNetlist {
public:
    // Parse and check; throw NetlistError with every diagnostic on bad input.
    // With `strict` (as --strict, or the netlist's .options strict) every
    // warning is an error there, and at every run.
    static LoadedNetlist from_file(const std::filesystem::path& path, const std::vector<Override>& parameters = {},
                                   bool strict = false);
    static LoadedNetlist from_text(const std::string& text, const std::string& name,
                                   const std::vector<Override>& parameters = {}, bool strict = false);

    // Every analysis the netlist asks for. Throws NetlistError for bad
    // parameters, SimulationError when an analysis fails, Interrupted when
    // options.stop was requested. Safe to call from several threads at once.
    [[nodiscard]] RunResult run(const RunOptions& options = {}) const;

    [[nodiscard]] const std::string& name() const;
    // The warnings found at load (parse, elaboration and the model checks,
    // with the parameters given to the load), each with its place and
    // followed by its notes; and the same as the compiler-style text the CLI prints.
    [[nodiscard]] const std::vector<Diagnostic>& warnings() const;
    [[nodiscard]] const std::string& rendered_warnings() const;
    // Whether `message` is one of those warnings (a run's result repeats them).
    [[nodiscard]] bool warned(const std::string& message) const;
    // The top-level .param names, in order.
    [[nodiscard]] std::vector<std::string> parameter_names() const;
    // Their values (lower-case names) as elaborated with these overrides.
    [[nodiscard]] std::vector<std::pair<std::string, double>> parameter_values(
        const std::vector<Override>& parameters = {}) const;

    struct State;

private:
    friend class CoSimulation;
    friend SensitivityResult sensitivities(const LoadedNetlist& netlist, const SensitivityOptions& options);
    explicit LoadedNetlist(std::shared_ptr<const State> state) : state_(std::move(state)) {}
    static LoadedNetlist checked(std::string name, const std::vector<Override>& parameters, bool strict,
                                 const std::function<netlist::Netlist(SourceManager&, Diagnostics&)>& parse);
    std::shared_ptr<const State> state_;
};

}  // namespace gravelsim::api
