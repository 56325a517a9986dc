#include "gravelsim/driver/loaded_netlist.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "gravelsim/netlist/parser.hpp"
#include "gravelsim/output/table_writer.hpp"
#include "gravelsim/util/suggest.hpp"
#include "analysis_outputs.hpp"
#include "netlist_state.hpp"
#include "run_checks.hpp"

namespace gravelsim::api {

using detail::apply_solver_options;
using detail::elaborate_with;
using detail::throw_bad_input;
using detail::Elaborated;

namespace {

const char* severity_name(Severity s) {
    return s == Severity::error ? "error" : s == Severity::warning ? "warning" : "note";
}

// Every entry, or with `warnings_only` the warnings and the notes that follow them.
std::vector<Diagnostic> diagnostics_of(const Diagnostics& diags, const SourceManager& sources,
                                       bool warnings_only = false) {
    std::vector<Diagnostic> out;
    bool kept = false;
    for (const auto& d : diags.entries()) {
        if (d.severity != Severity::note) kept = d.severity == Severity::warning;
        if (warnings_only && !kept) continue;
        Diagnostic item;
        if (d.loc.valid()) {
            item.file = sources.path(d.loc.file);
            item.line = d.loc.line;
            item.column = d.loc.col;
        }
        item.severity = severity_name(d.severity);
        item.message = d.message;
        out.push_back(std::move(item));
    }
    return out;
}

}  // namespace

void detail::throw_bad_input(const Diagnostics& diags, const SourceManager& sources) {
    throw NetlistError(diags.render(sources), diagnostics_of(diags, sources));
}

namespace detail {

Elaborated elaborate_with(const LoadedNetlist::State& state, const std::vector<Override>& extra,
                          std::vector<ExternalInput> inputs, std::optional<double> temperature) {
    Elaborated e{state.sources, Diagnostics{}, nullptr};
    std::vector<Override> all = state.parameters;
    for (const auto& o : extra) {
        auto same = std::find_if(all.begin(), all.end(), [&](const Override& a) { return a.name == o.name; });
        if (same != all.end()) *same = o;
        else all.push_back(o);
    }
    std::vector<std::string> written;
    for (const auto& o : all) written.push_back(o.name + "=" + o.value);
    auto overrides = read_overrides(written, "<parameters>", e.sources, e.diags);
    if (!overrides) throw_bad_input(e.diags, e.sources);
    ElaborationOptions options;
    options.overrides = std::move(*overrides);
    options.sources = &e.sources;
    options.external_inputs = std::move(inputs);
    options.temperature = temperature;
    e.circuit = elaborate(state.parsed, options, e.diags);
    if (e.circuit) check_runnable(*e.circuit, state.parsed.title_loc, state.strict, e.diags);
    if (e.diags.has_errors()) throw_bad_input(e.diags, e.sources);
    return e;
}

// As the .options card sets them (set_solver_option), from a caller instead;
// maxrows is left out: the rows are counted when the netlist is elaborated.
void apply_solver_options(const std::vector<std::pair<std::string, double>>& given, SolverOptions& o) {
    for (const auto& [written, value] : given) {
        std::string key = written;
        std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
        if (!is_solver_option(key) || key == "maxrows")
            throw std::invalid_argument(fmt::format("unknown option '{}'; one of reltol, abstol, vntol, gmin, maxsteps, "
                                                    "itl1, gminsteps, srcsteps",
                                                    written));
        if (!std::isfinite(value))
            throw std::invalid_argument(fmt::format("option '{}' must be positive and finite, got {}", written, value));
        if (std::string problem = set_solver_option(o, key, value); !problem.empty())
            throw std::invalid_argument(problem);
    }
    if (o.reltol >= 1) throw std::invalid_argument("reltol must be below 1");
}

}  // namespace detail

namespace {

Table table_of(MemoryTable& memory) {
    Table t;
    t.columns = memory.columns();
    t.labels = memory.labels();
    t.values = memory.take_values();
    return t;
}

}  // namespace

LoadedNetlist LoadedNetlist::from_file(const std::filesystem::path& path, const std::vector<Override>& parameters,
                                       bool strict) {
    return checked(path.string(), parameters, strict, [&](SourceManager& sources, Diagnostics& diags) {
        return netlist::parse_file(path, sources, diags);
    });
}

LoadedNetlist LoadedNetlist::from_text(const std::string& text, const std::string& name,
                                       const std::vector<Override>& parameters, bool strict) {
    return checked(name, parameters, strict, [&](SourceManager& sources, Diagnostics& diags) {
        return netlist::parse_text(name, text, sources, diags);
    });
}

// Parsed, then elaborated once so that every error in the netlist is raised
// at load time, and every warning is known.
LoadedNetlist LoadedNetlist::checked(
    std::string name, const std::vector<Override>& parameters, bool strict,
    const std::function<netlist::Netlist(SourceManager&, Diagnostics&)>& parse) {
    auto state = std::make_shared<State>();
    state->name = std::move(name);
    state->parameters = parameters;
    state->strict = strict;
    Diagnostics diags;
    state->parsed = parse(state->sources, diags);
    if (strict) diags.make_warnings_errors();
    if (diags.has_errors()) throw_bad_input(diags, state->sources);
    const Elaborated e = elaborate_with(*state, {});
    state->warnings = diagnostics_of(diags, state->sources, true);
    const std::vector<Diagnostic> elaborated = diagnostics_of(e.diags, e.sources, true);
    state->warnings.insert(state->warnings.end(), elaborated.begin(), elaborated.end());
    state->rendered_warnings = diags.render(state->sources) + e.diags.render(e.sources);
    return LoadedNetlist(state);
}

const std::string& LoadedNetlist::name() const { return state_->name; }
const std::vector<Diagnostic>& LoadedNetlist::warnings() const { return state_->warnings; }
const std::string& LoadedNetlist::rendered_warnings() const { return state_->rendered_warnings; }
bool LoadedNetlist::warned(const std::string& message) const {
    return std::any_of(state_->warnings.begin(), state_->warnings.end(),
                       [&](const Diagnostic& d) { return d.severity == "warning" && d.message == message; });
}

std::vector<std::string> LoadedNetlist::parameter_names() const {
    std::vector<std::string> names;
    for (const auto& statement : state_->parsed.top.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card == nullptr || card->command != "param") continue;
        for (const auto& item : card->items)
            if (item.kind == netlist::Item::Kind::assignment) names.push_back(item.name);
    }
    return names;
}

std::vector<std::pair<std::string, double>> LoadedNetlist::parameter_values(
    const std::vector<Override>& parameters) const {
    const Elaborated e = elaborate_with(*state_, parameters);
    std::vector<std::pair<std::string, double>> values;
    for (const auto& p : e.circuit->parameters) values.emplace_back(p.name, p.value);
    return values;
}

RunResult LoadedNetlist::run(const RunOptions& options) const {
    Elaborated e = elaborate_with(*state_, options.parameters);
    Circuit& circuit = *e.circuit;
    RunResult result;
    for (const auto& d : e.diags.entries())
        if (d.severity == Severity::warning) result.warnings.push_back(d.message);
    if (options.tstop && circuit.analysis.tran) {
        if (!(*options.tstop > circuit.analysis.tran->tstart))
            throw std::invalid_argument(fmt::format("tstop must be after the .tran start ({:g} s), got {:g}",
                                                    circuit.analysis.tran->tstart, *options.tstop));
        circuit.analysis.tran->tstop = *options.tstop;
    }
    apply_solver_options(options.solver_options, circuit.analysis.options);
    RunReport report{nullptr, false, &result.warnings};
    throw_if_stopped(options.stop);
    MnaSystem system(circuit);
    const AnalysisSpec& spec = circuit.analysis;
    std::vector<double> tran_measured, ac_measured, psd_measured, dc_measured;
    if (spec.op) {
        MemoryTable table;
        write_operating_point(system, table, report);
        result.op = table_of(table);
    }
    if (spec.dc) {
        MemoryTable table;
        // A TEMP or PARAM point is the netlist elaborated again, as a run's --param elaborates it.
        const DcElaboration dc_at = [&](const DcPointSettings& point) {
            std::vector<Override> parameters = options.parameters;
            for (const auto& swept : point.parameters) {
                std::erase_if(parameters, [&](const Override& o) { return iequals(o.name, swept.first); });
                parameters.push_back({swept.first, fmt::format("{:.17g}", swept.second)});
            }
            return elaborate_with(*state_, parameters, {}, point.temperature).circuit;
        };
        dc_measured = write_dc(system, &table, report, dc_at);
        result.dc = table_of(table);
    }
    if (spec.tran) {
        MemoryTable table;
        tran_measured = write_transient(circuit, system, &table, report, options.stop);
        result.tran = table_of(table);
    }
    if (spec.ac) {
        MemoryTable table;
        ac_measured = write_ac(system, table, report);
        result.ac = table_of(table);
    }
    if (spec.psd) {
        MemoryTable table;
        psd_measured = write_psd(system, &table, report);
        result.psd = table_of(table);
    }
    if (spec.modes) {
        MemoryTable table;
        write_modes(system, table, report);
        result.modes = table_of(table);
    }
    for (std::size_t i = 0; i < tran_measured.size() && i < circuit.measurements.size(); ++i)
        result.measurements.push_back({circuit.measurements[i].name, tran_measured[i]});
    for (std::size_t i = 0; i < ac_measured.size() && i < circuit.ac_measurements.size(); ++i)
        result.measurements.push_back({circuit.ac_measurements[i].name, ac_measured[i]});
    for (std::size_t i = 0; i < psd_measured.size() && i < circuit.psd_measurements.size(); ++i)
        result.measurements.push_back({circuit.psd_measurements[i].name, psd_measured[i]});
    for (std::size_t i = 0; i < dc_measured.size() && i < circuit.dc_measurements.size(); ++i)
        result.measurements.push_back({circuit.dc_measurements[i].name, dc_measured[i]});
    return result;
}

}  // namespace gravelsim::api
