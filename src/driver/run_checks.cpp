#include "run_checks.hpp"

#include <fmt/format.h>

#include "gravelsim/checks/model_checks.hpp"
#include "gravelsim/mna/topology_check.hpp"

namespace gravelsim {

std::optional<std::vector<ParameterOverride>> read_overrides(const std::vector<std::string>& written,
                                                             std::string_view pseudo_file, SourceManager& sources,
                                                             Diagnostics& diags) {
    std::string text;
    for (const auto& w : written) text += w + "\n";
    const std::uint32_t file = sources.add(std::string(pseudo_file), text);
    std::vector<ParameterOverride> overrides;
    bool ok = true;
    for (std::size_t i = 0; i < written.size(); ++i) {
        const std::string& w = written[i];
        const auto line = static_cast<std::uint32_t>(i + 1);
        const auto eq = w.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == w.size()) {
            diags.error(SourceLoc{file, line, 1, static_cast<std::uint32_t>(w.size())},
                        fmt::format("--param expects NAME=VALUE, got '{}'", w));
            ok = false;
            continue;
        }
        netlist::Value value{w.substr(eq + 1), SourceLoc{file, line, static_cast<std::uint32_t>(eq + 2),
                                                         static_cast<std::uint32_t>(w.size() - eq - 1)}};
        overrides.push_back({w.substr(0, eq), std::move(value), SourceLoc{file, line, 1, static_cast<std::uint32_t>(eq)}});
    }
    if (!ok) return std::nullopt;
    return overrides;
}

void check_runnable(const Circuit& circuit, SourceLoc title_loc, bool strict, Diagnostics& diags) {
    if (!diags.has_errors()) {
        const AnalysisSpec& spec = circuit.analysis;
        const bool needs_dc_operating_point = (spec.tran && !spec.tran->uic) || spec.op || spec.dc;
        const ModelCheckOutcome outcome = run_model_checks(circuit, needs_dc_operating_point, diags);
        check_topology(circuit, needs_dc_operating_point, diags, outcome.floating_nodes);
        if (!diags.has_errors() && !spec.tran && !spec.ac && !spec.psd && !spec.op && !spec.modes && !spec.dc)
            diags.error(title_loc, "nothing to run: the netlist has no .tran, .ac, .dc, .psd, .op or .modes card");
    }
    if (strict || circuit.notes.strict) diags.make_warnings_errors();
}

}  // namespace gravelsim
