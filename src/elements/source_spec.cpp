#include "source_spec.hpp"

#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

constexpr const char* source_functions[] = {"sin", "pulse", "pwl", "exp", "sffm", "am", "trnoise", "trrandom"};

// ngspice's inputs of its .disto analysis: DISTOF1 [mag [phase]], DISTOF2 ...
bool is_distortion_keyword(std::string_view word) { return iequals(word, "distof1") || iequals(word, "distof2"); }

// ngspice 39 reads `sine` as another spelling of `sin` (decks from PSpice
// and LTspice users write it so).
bool is_sin_alias(std::string_view word) { return iequals(word, "sine"); }

bool is_source_function(std::string_view word) {
    if (is_sin_alias(word)) return true;
    for (const char* f : source_functions)
        if (iequals(word, f)) return true;
    return false;
}

// The function's kind, lower-case, with aliases resolved.
std::string function_kind(std::string_view written) { return is_sin_alias(written) ? "sin" : to_lower(written); }

// The next item begins another part of the source's description (a keyword
// or a transient function), or there is no next item: a bare `DC` or `AC`
// before it has no value written.
bool starts_next_part(const netlist::Item* next) {
    if (next == nullptr || next->kind == netlist::Item::Kind::call) return true;
    if (next->kind != netlist::Item::Kind::value || next->value.braced) return false;
    const std::string& word = next->value.text;
    return iequals(word, "dc") || iequals(word, "ac") || is_source_function(word) || is_distortion_keyword(word);
}

// The function's arguments, numbers as written (the call's, or the values
// after a bare function name).
std::optional<WaveformPtr> make_function(CardReader& reader, const std::string& kind, const std::vector<double>& args,
                                         SourceLoc loc, PwlTiming pwl_timing, double dc) {
    std::string problem = check_waveform_args(kind, args);
    if (!problem.empty()) {
        // The arguments may come from instance parameters: name the instance path.
        reader.error(loc, fmt::format("{}: {}", reader.context().qualified(reader.name()), problem));
        return std::nullopt;
    }
    const TranTiming& timing = reader.context().timing();
    try {
        if (kind == "sin") return make_sin(args, timing);
        if (kind == "pulse") return make_pulse(args, timing);
        if (kind == "exp") return make_exp(args, timing);
        if (kind == "sffm") return make_sffm(args, timing);
        if (kind == "am") {
            if (args.size() > 5 && args[5] != 0.0)
                reader.context().diags().warning(
                    loc, fmt::format("{}: AM's PHASEC ({}) is ignored, as ngspice 39 ignores it: both the carrier and "
                                     "the envelope take PHASES (the 7th value)",
                                     reader.context().qualified(reader.name()), args[5]));
            return make_am(args);
        }
        if (kind == "trnoise" || kind == "trrandom") {
            const NoiseStream stream{reader.context().noise_seed(), reader.context().qualified(reader.name())};
            return kind == "trnoise" ? make_trnoise(args, timing, stream, dc) : make_trrandom(args, timing, stream, dc);
        }
        return make_pwl(args, pwl_timing);
    } catch (const std::invalid_argument& e) {
        reader.error(loc, fmt::format("{}: {}", reader.context().qualified(reader.name()), e.what()));
        return std::nullopt;
    }
}

std::optional<std::vector<double>> evaluate_all(CardReader& reader, const std::vector<netlist::Value>& written,
                                                bool spice_suffixes) {
    std::vector<double> args;
    args.reserve(written.size());
    bool ok = true;
    for (const auto& a : written) {
        auto v = reader.context().evaluate(a, spice_suffixes);
        if (v) args.push_back(*v);
        else ok = false;
    }
    if (!ok) return std::nullopt;
    return args;
}

// A function's written form: its kind, where it is, and its arguments.
struct FunctionText {
    std::string kind;  // lower-case
    std::string written;
    SourceLoc name_loc, loc;
    std::vector<netlist::Value> args;
};

bool is_plain_value(const netlist::Item* item) {
    return item != nullptr && item->kind == netlist::Item::Kind::value && !item->value.braced &&
           !iequals(item->value.text, "dc") && !iequals(item->value.text, "ac") &&
           !is_source_function(item->value.text) && !is_distortion_keyword(item->value.text);
}

// Read and set aside: gravelsim runs no distortion analysis (.disto is ignored too).
bool skip_distortion_input(CardReader& reader, const netlist::Item& keyword, bool spice_suffixes) {
    bool ok = true;
    for (int i = 0; i < 2 && is_plain_value(reader.peek()); ++i) ok = reader.next_number("DISTOF value", spice_suffixes).has_value() && ok;
    reader.context().diags().warning(
        keyword.loc, fmt::format("{}: {} (an input of ngspice's .disto analysis, which gravelsim does not run) is "
                                 "ignored",
                                 reader.name(), to_lower(keyword.value.text)));
    return ok;
}

// A bare function name (`SIN 0 1 1K`, ngspice's form without parentheses)
// takes the plain values after it, up to a keyword or an assignment.
FunctionText bare_function(CardReader& reader, const netlist::Item& name) {
    FunctionText f{function_kind(name.value.text), name.value.text, name.loc, name.loc, {}};
    while (const netlist::Item* next = reader.peek()) {
        if (next->kind != netlist::Item::Kind::value) break;
        const std::string& word = next->value.text;
        if (!next->value.braced && (iequals(word, "dc") || iequals(word, "ac") || is_source_function(word) ||
                                    is_distortion_keyword(word)))
            break;
        f.args.push_back(next->value);
        reader.next();
    }
    return f;
}

}  // namespace}  // namespace

std::optional<SourceSpec> read_source_spec(CardReader& reader, bool spice_suffixes) {
    SourceSpec spec;
    bool ok = true;
    bool have_dc = false;
    std::optional<FunctionText> function;
    PwlTiming pwl_timing;
    auto take_function = [&](FunctionText f) {
        if (function) {
            reader.error(f.loc, fmt::format("{}: a second transient function; only one is allowed", reader.name()));
            ok = false;
            return;
        }
        if (!is_source_function(f.kind)) {
            std::vector<std::string> names(std::begin(source_functions), std::end(source_functions));
            reader.error(f.name_loc, fmt::format("{}: unknown source function '{}'{}", reader.name(), f.written,
                                                 did_you_mean(f.kind, names)));
            ok = false;
            return;
        }
        function = std::move(f);
    };
    while (const netlist::Item* item = reader.peek()) {
        if (item->kind == netlist::Item::Kind::call) {
            reader.next();
            take_function(FunctionText{function_kind(item->name), item->name, item->name_loc, item->loc, item->args});
            continue;
        }
        if (!item->value.braced && is_source_function(item->value.text)) {
            reader.next();
            take_function(bare_function(reader, *item));
            continue;
        }
        if (item->kind == netlist::Item::Kind::value && !item->value.braced &&
            is_distortion_keyword(item->value.text)) {
            reader.next();
            ok = skip_distortion_input(reader, *item, spice_suffixes) && ok;
            continue;
        }
        if (reader.accept_keyword("dc")) {
            // ngspice 39: a `DC` with no value before the next part is DC 0.
            if (starts_next_part(reader.peek())) {
                spec.dc = 0;
                have_dc = true;
                continue;
            }
            auto v = reader.next_number("DC value", spice_suffixes);
            if (v) { spec.dc = *v; have_dc = true; }
            else ok = false;
            continue;
        }
        if (reader.accept_keyword("ac")) {
            // ngspice 39: an `AC` with no magnitude (`AC SIN(...)`) is AC 1.
            if (starts_next_part(reader.peek())) {
                spec.ac_magnitude = 1;
                continue;
            }
            auto mag = reader.next_number("AC magnitude", spice_suffixes);
            if (!mag) { ok = false; continue; }
            spec.ac_magnitude = *mag;
            const netlist::Item* next = reader.peek();
            // An AC phase is the next plain value, if it is not a keyword or function.
            if (!starts_next_part(next) && next->kind == netlist::Item::Kind::value) {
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
    // ngspice's keyword forms: dc=, ac= (acmag=) and acphase=, and a PWL's TD= and R=.
    ok = reader.option_into("dc", spec.dc, spice_suffixes) && ok;
    for (const char* key : {"ac", "acmag"}) ok = reader.option_into(key, spec.ac_magnitude, spice_suffixes) && ok;
    ok = reader.option_into("acphase", spec.ac_phase_degrees, spice_suffixes) && ok;
    if (function && function->kind == "pwl") {
        ok = reader.option_into("td", pwl_timing.delay, spice_suffixes) && ok;
        ok = reader.option_into("r", pwl_timing.repeat_from, spice_suffixes) && ok;
    }
    if (function && ok) {
        auto args = evaluate_all(reader, function->args, spice_suffixes);
        if (!args) return std::nullopt;
        auto w = make_function(reader, function->kind, *args, function->loc, pwl_timing, spec.dc);
        if (!w) return std::nullopt;
        spec.transient = *w;
    }
    if (!ok) return std::nullopt;
    if (!spec.transient) spec.transient = make_dc(spec.dc);
    spec.transient = reader.context().external_or(reader.context().qualified(reader.name()), spec.transient);
    return spec;
}

}  // namespace gravelsim::elements
