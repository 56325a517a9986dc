// The random-vibration analysis's cards:
//   .psd dec|oct|lin N FSTART FSTOP                 the printed frequency grid
//   .print psd PROBE ...                            one-sided PSDs on that grid
//   .meas psd NAME RMS PROBE [WEIGHTING=] [FROM=] [TO=]
// with PROBE one of v(a[,b]) x(a[,b]) a(a[,b]) i(element): the probes of
// .print ac, read as the complex quantity whose PSD is wanted (velocity,
// displacement, acceleration, force), or a linear {expression} of them
// (psd_expression.cpp); .print psd also takes name={expression}. Their inputs (the road-driven
// sources) are checked here, where the card locations are known.
#include <algorithm>

#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "gravelsim/circuit/road_inputs.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

const char* const psd_usage = ".psd dec|oct|lin N FSTART FSTOP";
const char* const meas_usage = ".meas psd NAME RMS PROBE [WEIGHTING=wk|wd|we|wc|wf] [FROM=f1] [TO=f2]";

// A column's name: the probe as written in lower case, an expression's text,
// or the name of name={expression}.
std::string probe_header(const netlist::Item& item) {
    if (item.kind == netlist::Item::Kind::assignment) return to_lower(item.name);
    if (item.kind == netlist::Item::Kind::value) return to_lower(item.value.text);
    std::string header = to_lower(item.name) + "(";
    for (std::size_t i = 0; i < item.args.size(); ++i) header += (i > 0 ? "," : "") + to_lower(item.args[i].text);
    return header + ")";
}

}  // namespace

void Elaborator::read_psd(const netlist::DotCard& card) {
    if (circuit_->analysis.psd) {
        diags_.error(card.loc, "a second .psd card; only one random-vibration analysis per netlist");
        return;
    }
    if (auto grid = read_frequency_grid(card, psd_usage, "PSD")) circuit_->analysis.psd = grid;
}

// v() x() a() i(): the quantity's phasor, as .print ac's vm() xm() am() im() read it.
AcProbePtr Elaborator::read_psd_signal(const netlist::Item& item) {
    static const std::vector<std::string> names = {"v", "x", "a", "i"};
    if (item.kind != netlist::Item::Kind::call && item.value.braced) return read_psd_expression(item.value);
    if (item.kind != netlist::Item::Kind::call) {
        diags_.error(item.loc, "expected a probe of .psd: v(node), x(node), a(node) (or of two nodes, a difference), "
                               "i(element), or {expression} of them");
        return nullptr;
    }
    const std::string function = to_lower(item.name);
    if (std::find(names.begin(), names.end(), function) == names.end()) {
        diags_.error(item.name_loc, fmt::format("unknown probe '{}()' of .psd{}; the probes are v() x() a() i()",
                                                item.name, did_you_mean(function, names)));
        return nullptr;
    }
    return read_ac_signal(function + "m", item.name_loc, item.loc, item.args);
}

void Elaborator::read_print_psd(const netlist::DotCard& card) {
    for (std::size_t k = 1; k < card.items.size(); ++k) {
        const auto& item = card.items[k];
        if (skip_xyce_print_option(item)) continue;
        if (AcProbePtr p = read_psd_signal(item)) circuit_->psd_outputs.push_back({probe_header(item), std::move(p)});
    }
}

void Elaborator::read_measure_psd(const netlist::DotCard& card) {
    const auto& items = card.items;
    if (items.size() < 4 || items[1].kind != netlist::Item::Kind::value || items[1].value.braced ||
        items[2].kind != netlist::Item::Kind::value) {
        diags_.error(card.loc, fmt::format("expected {}", meas_usage));
        return;
    }
    if (!iequals(items[2].value.text, "rms")) {
        diags_.error(items[2].loc, fmt::format("'.meas psd' measures RMS, not '{}'; expected {}", items[2].value.text,
                                               meas_usage));
        return;
    }
    PsdMeasurement m;
    m.name = to_lower(items[1].value.text);
    m.loc = card.loc;
    m.where = options_.sources != nullptr
                  ? fmt::format("{}:{}:{}", options_.sources->path(card.loc.file), card.loc.line, card.loc.col)
                  : fmt::format("{}:{}", card.loc.line, card.loc.col);
    m.signal = read_psd_signal(items[3]);
    bool ok = m.signal != nullptr;
    for (std::size_t k = 4; k < items.size(); ++k) {
        const auto& item = items[k];
        const std::string key = item.kind == netlist::Item::Kind::assignment ? to_lower(item.name) : "";
        if (key == "weighting") {
            auto w = read_weighting(item.value);
            if (!w) ok = false;
            m.weighting = w;
        } else if (key == "from" || key == "to") {
            auto v = evaluate_value(item.value, globals_, diags_);
            if (v && !(*v >= 0)) {
                diags_.error(item.value.loc, fmt::format("'.meas {}': {}= is a frequency (Hz), not negative", m.name,
                                                         key == "from" ? "FROM" : "TO"));
                v.reset();
            }
            if (!v) ok = false;
            (key == "from" ? m.from : m.to) = v;
        } else {
            const std::vector<std::string> known = {"weighting", "from", "to"};
            diags_.error(item.kind == netlist::Item::Kind::assignment ? item.name_loc : item.loc,
                         fmt::format("'.meas psd {}' takes WEIGHTING=, FROM= and TO=, not '{}'{}", m.name,
                                     item.kind == netlist::Item::Kind::assignment ? item.name : item.value.text,
                                     did_you_mean(key, known)));
            ok = false;
        }
    }
    if (ok && m.from && m.to && !(*m.to > *m.from)) {
        diags_.error(card.loc, fmt::format("'.meas {}': TO= ({} Hz) must be above FROM= ({} Hz)", m.name, *m.to,
                                           *m.from));
        ok = false;
    }
    if (ok) circuit_->psd_measurements.push_back(std::move(m));
}

// At the .psd card: no random input at all; at each source: one .psd cannot take.
void Elaborator::check_psd_inputs() {
    if (!circuit_->analysis.psd) return;
    for (const RoadInputProblem& p : psd_input_problems(*circuit_)) diags_.error(p.source->loc(), p.message);
    if (!has_psd_inputs(*circuit_))
        diags_.error(circuit_->analysis.psd->loc, ".psd needs a random input: a displacement or roadforce card with "
                                                  "road= an iso8608 road");
}

}  // namespace gravelsim
