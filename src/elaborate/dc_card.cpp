// .dc SRC START STOP STEP [SRC2 START2 STOP2 STEP2]: ngspice's DC transfer
// curve over independent V and I sources, or TEMP (the circuit temperature).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "gravelsim/output/csv_writer.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

constexpr const char* dc_usage =
    ".dc SRC|TEMP|PARAM NAME START STOP STEP [SRC2|TEMP|PARAM NAME2 START2 STOP2 STEP2]";

bool is_param_keyword(const netlist::Item& item) {
    return item.kind == netlist::Item::Kind::value && !item.value.braced && iequals(item.value.text, "param");
}

// The independent sources a .dc may sweep, for did-you-mean.
std::vector<std::string> source_names(const Circuit& circuit) {
    std::vector<std::string> names{"temp"};
    for (const auto& e : circuit.elements())
        if (e->source_waveform() != nullptr) names.push_back(e->name());
    return names;
}

// Where each axis's items begin: 4 values each, 5 with PARAM's keyword.
std::vector<std::size_t> axis_starts(const std::vector<netlist::Item>& items) {
    std::vector<std::size_t> starts;
    for (std::size_t k = 0; k < items.size(); k += is_param_keyword(items[k]) ? 5 : 4) starts.push_back(k);
    return starts;
}

}  // namespace

void Elaborator::read_dc(const netlist::DotCard& card) {
    if (circuit_->analysis.dc) {
        diags_.error(card.loc, "a second .dc card; only one DC sweep per netlist");
        diags_.note(circuit_->analysis.dc->loc, "the first .dc is here");
        return;
    }
    const auto& items = card.items;
    const std::vector<std::size_t> firsts = axis_starts(items);
    const std::size_t width = firsts.empty() || !is_param_keyword(items[firsts.back()]) ? 4 : 5;
    if (firsts.empty() || firsts.size() > 2 || firsts.back() + width != items.size()) {
        const SourceLoc at = firsts.size() > 2 ? items[firsts[2]].loc : firsts.size() == 2 ? items[firsts[1]].loc : card.loc;
        diags_.error(at, fmt::format("expected {}", dc_usage));
        return;
    }
    DcSpec spec;
    spec.loc = card.loc;
    for (std::size_t first : firsts) {
        std::optional<DcAxis> axis = read_dc_axis(card, first);
        if (!axis) return;
        if (!spec.axes.empty() && spec.axes[0].source == axis->source && spec.axes[0].kind == axis->kind) {
            diags_.error(axis->loc, fmt::format("'{}' is swept twice by this .dc", axis->source));
            return;
        }
        spec.axes.push_back(std::move(*axis));
    }
    double points = 1;
    for (const DcAxis& a : spec.axes) points *= std::floor((a.stop - a.start) / a.step + 1e-9) + 1;
    const std::size_t limit = circuit_->analysis.options.max_rows;
    if (points > static_cast<double>(limit)) {
        diags_.error(card.loc, fmt::format(".dc gives {:.0f} points, more than the limit of {}; raise it with "
                                           ".options maxrows=N",
                                           points, limit));
        return;
    }
    circuit_->analysis.dc = std::move(spec);
}

std::optional<DcAxis> Elaborator::read_dc_axis(const netlist::DotCard& card, std::size_t first) {
    const auto& items = card.items;
    DcAxis axis;
    if (is_param_keyword(items[first])) {
        axis.kind = DcAxis::Kind::parameter;
        ++first;
    }
    for (std::size_t k = first; k < first + 4; ++k) {
        if (items[k].kind != netlist::Item::Kind::value || (k == first && items[k].value.braced)) {
            diags_.error(items[k].loc, fmt::format("expected {}", dc_usage));
            return std::nullopt;
        }
    }
    axis.loc = items[first].loc;
    axis.source = to_lower(items[first].value.text);
    if (axis.kind == DcAxis::Kind::parameter) {
        // Swept by elaborating the netlist at each value, as --param sets it.
        const std::vector<std::string> names = globals_.parameter_names();
        if (std::find(names.begin(), names.end(), axis.source) == names.end()) {
            diags_.error(axis.loc, fmt::format("'.dc param {}' matches no top-level .param{}", items[first].value.text,
                                               did_you_mean(axis.source, names)));
            return std::nullopt;
        }
    } else if (axis.source == "temp") {
        // The elements' temperature laws are applied when they are built:
        // each temperature is an elaboration of its own (the driver's).
        axis.kind = DcAxis::Kind::temperature;
    } else {
        const Element* e = circuit_->find_element(axis.source);
        if (e == nullptr) {
            diags_.error(axis.loc, fmt::format("unknown source '{}'{}; .dc sweeps independent V and I sources or TEMP",
                                               items[first].value.text, did_you_mean(axis.source, source_names(*circuit_))));
            return std::nullopt;
        }
        if (e->source_waveform() == nullptr) {
            diags_.error(axis.loc, fmt::format("'{}' is a {}; .dc sweeps independent V and I sources or TEMP",
                                               items[first].value.text, e->kind()));
            return std::nullopt;
        }
    }
    double numbers[3] = {};
    for (std::size_t k = 0; k < 3; ++k) {
        auto v = evaluate_value(items[first + 1 + k].value, globals_, diags_);
        if (!v) return std::nullopt;
        numbers[k] = *v;
    }
    axis.start = numbers[0];
    axis.stop = numbers[1];
    axis.step = numbers[2];
    const SourceLoc step_loc = items[first + 3].loc;
    if (axis.step == 0) {
        diags_.error(step_loc, "the STEP of a .dc sweep is zero");
        return std::nullopt;
    }
    if ((axis.stop - axis.start) * axis.step < 0) {
        diags_.error(step_loc, fmt::format("STEP {} moves away from STOP {} (START is {})", format_number(axis.step),
                                           format_number(axis.stop), format_number(axis.start)));
        return std::nullopt;
    }
    return axis;
}

}  // namespace gravelsim
