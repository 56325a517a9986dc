#include "dc_elaboration.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/util/suggest.hpp"
#include "run_checks.hpp"

namespace gravelsim {

bool dc_reelaborates(const netlist::Netlist& parsed) {
    for (const auto& statement : parsed.top.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card == nullptr || card->command != "dc") continue;
        for (const auto& item : card->items)
            if (item.kind == netlist::Item::Kind::value && (iequals(item.value.text, "temp") || iequals(item.value.text, "param")))
                return true;
    }
    return false;
}

DcElaboration dc_elaboration(const netlist::Netlist& parsed, std::vector<ParameterOverride> given,
                             const SourceManager& sources, bool strict) {
    return [&parsed, given = std::move(given), &sources, strict](const DcPointSettings& point) {
        ElaborationOptions options;
        options.overrides = given;
        // Not a structured binding: clang (the fuzzer's build) refuses one captured by the lambda below.
        for (const auto& swept : point.parameters) {
            const auto& name = swept.first;
            const auto& value = swept.second;
            std::erase_if(options.overrides, [&](const ParameterOverride& o) { return iequals(o.name, name); });
            // Written to 17 digits, the text reads back as the very value swept.
            options.overrides.push_back({.name = name, .value = {.text = fmt::format("{:.17g}", value)}});
        }
        options.temperature = point.temperature;
        options.sources = &sources;
        Diagnostics diags;
        std::unique_ptr<Circuit> circuit = elaborate(parsed, options, diags);
        if (circuit) check_runnable(*circuit, parsed.title_loc, strict, diags);
        if (diags.has_errors() || !circuit) throw SimulationError(diags.render(sources));
        return circuit;
    };
}

}  // namespace gravelsim
