#include "source_spec.hpp"

#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

std::optional<WaveformPtr> read_function(CardReader& reader, const netlist::Item& call, bool spice_suffixes) {
    std::string kind = to_lower(call.name);
    static constexpr const char* known[] = {"sin", "pulse", "pwl"};
    if (kind != "sin" && kind != "pulse" && kind != "pwl") {
        std::vector<std::string> names(std::begin(known), std::end(known));
        reader.error(call.name_loc, fmt::format("{}: unknown source function '{}'{}", reader.name(), call.name,
                                                did_you_mean(kind, names)));
        return std::nullopt;
    }
    std::vector<double> args;
    args.reserve(call.args.size());
    bool ok = true;
    for (const auto& a : call.args) {
        auto v = reader.context().evaluate(a, spice_suffixes);
        if (v) args.push_back(*v);
        else ok = false;
    }
    if (!ok) return std::nullopt;
    std::string problem = check_waveform_args(kind, args);
    if (!problem.empty()) {
        // The arguments may come from instance parameters: name the instance path.
        reader.error(call.loc, fmt::format("{}: {}", reader.context().qualified(reader.name()), problem));
        return std::nullopt;
    }
    const TranTiming& timing = reader.context().timing();
    if (kind == "sin") return make_sin(args, timing);
    if (kind == "pulse") return make_pulse(args, timing);
    return make_pwl(args);
}

}  // namespace

std::optional<SourceSpec> read_source_spec(CardReader& reader, bool spice_suffixes) {
    SourceSpec spec;
    bool ok = true;
    bool have_dc = false;
    while (const netlist::Item* item = reader.peek()) {
        if (item->kind == netlist::Item::Kind::call) {
            reader.next();
            if (spec.transient) {
                reader.error(item->loc, fmt::format("{}: a second transient function; only one is allowed", reader.name()));
                ok = false;
                continue;
            }
            auto w = read_function(reader, *item, spice_suffixes);
            if (w) spec.transient = *w;
            else ok = false;
            continue;
        }
        if (reader.accept_keyword("dc")) {
            auto v = reader.next_number("DC value", spice_suffixes);
            if (v) { spec.dc = *v; have_dc = true; }
            else ok = false;
            continue;
        }
        if (reader.accept_keyword("ac")) {
            auto mag = reader.next_number("AC magnitude", spice_suffixes);
            if (!mag) { ok = false; continue; }
            spec.ac_magnitude = *mag;
            const netlist::Item* next = reader.peek();
            // An AC phase is the next plain value, if it is not a keyword or function.
            if (next != nullptr && next->kind == netlist::Item::Kind::value && !iequals(next->value.text, "dc") &&
                !iequals(next->value.text, "ac")) {
                auto phase = reader.next_number("AC phase", spice_suffixes);
                if (phase) spec.ac_phase_degrees = *phase;
                else ok = false;
            }
            continue;
        }
        if (have_dc) break;  // leftovers are reported by finish()
        auto v = reader.next_number("value", spice_suffixes);
        if (v) { spec.dc = *v; have_dc = true; }
        else ok = false;
    }
    if (!ok) return std::nullopt;
    if (!spec.transient) spec.transient = make_dc(spec.dc);
    return spec;
}

}  // namespace gravelsim::elements
