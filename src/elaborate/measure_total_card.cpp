// .meas tran NAME VTV axis=signal ... [POINT=seat|back|feet] [PURPOSE=comfort|health] [FROM=] [TO=] [TD=]
// The ISO 2631-1 vibration total value of one measuring point: each axis
// (x, y, z, rx, ry, rz) names the probe or {expression} of its acceleration;
// the point and purpose choose each axis's weighting and factor k
// (comfort::axis_rule). An axis the standard does not rate there is an
// error at its key, so that a misplaced rx= on the seat back is caught
// before the run rather than as a NaN after it.
#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "written_call.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

using Item = netlist::Item;

constexpr const char* vtv_usage =
    ".meas tran NAME VTV x=signal [y=signal] [z=signal] [rx=signal] [ry=signal] [rz=signal] "
    "[POINT=seat|back|feet] [PURPOSE=comfort|health] [FROM=t] [TO=t] [TD=t]";

std::string list_of(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
}

}  // namespace

bool Elaborator::read_total_value_measure(const std::vector<Item>& items, std::size_t k, const Item& function_item,
                                          Measurement& m) {
    struct Given {
        comfort::Axis axis;
        SourceLoc key_loc;
    };
    std::vector<Given> given;
    bool ok = true;
    for (; k < items.size(); ++k) {
        const Item& item = items[k];
        if (item.kind != Item::Kind::assignment || item.key_is_call) {
            diags_.error(item.loc, fmt::format("unexpected item in '.meas {}'; expected {}", m.name, vtv_usage));
            return false;
        }
        const std::string key = to_lower(item.name);
        if (auto axis = comfort::parse_axis(key)) {
            ProbePtr probe;
            if (item.value.braced) {
                probe = read_tran_expression(item.value);
            } else if (auto written = split_written_call(item.value)) {
                probe = read_tran_signal(written->function, written->name_loc, written->args);
            } else {
                diags_.error(item.value.loc, fmt::format("{}= needs the axis's acceleration: a probe such as a(seat) "
                                                         "or a {{expression}}, not '{}'",
                                                         item.name, item.value.text));
                return false;
            }
            if (!probe) return false;
            for (const Given& g : given) {
                if (g.axis != *axis) continue;
                diags_.error(item.name_loc, fmt::format("axis {} is given twice in '.meas {}'", key, m.name));
                return false;
            }
            if (given.empty()) m.signal = std::move(probe);
            else m.more_signals.push_back(std::move(probe));
            given.push_back({*axis, item.name_loc});
            m.axes.push_back(*axis);
        } else if (key == "point" || key == "purpose") {
            const std::string word = to_lower(item.value.text);
            const bool point = key == "point";
            const auto p = comfort::parse_point(word);
            const auto q = comfort::parse_purpose(word);
            if ((point && !p) || (!point && !q)) {
                const auto known = point ? comfort::point_names() : comfort::purpose_names();
                diags_.error(item.value.loc, fmt::format("unknown {} '{}'{}; one of {}", key, item.value.text,
                                                         did_you_mean(word, known), list_of(known)));
                return false;
            }
            if (point) m.point = *p;
            else m.purpose = *q;
        } else if (key == "from" || key == "to" || key == "td") {
            auto v = evaluate_value(item.value, globals_, diags_);
            if (!v) return false;
            if (key == "to") m.to = *v;
            else m.from = m.from && key == "td" ? std::max(*m.from, *v) : *v;
        } else {
            std::vector<std::string> known = comfort::axis_names();
            known.insert(known.end(), {"point", "purpose", "from", "to", "td"});
            diags_.error(item.name_loc, fmt::format("'.meas {}' takes {} here, not '{}'{}", m.name,
                                                    list_of(known), item.name, did_you_mean(key, known)));
            return false;
        }
    }
    if (given.empty()) {
        diags_.error(function_item.loc,
                     fmt::format("'.meas {}': VTV needs at least one axis; expected {}", m.name, vtv_usage));
        return false;
    }
    // Checked once the whole card is read: POINT= and PURPOSE= may come after the axes.
    for (const Given& g : given) {
        if (comfort::axis_rule(m.point, g.axis, m.purpose)) continue;
        std::vector<std::string> rated;
        for (comfort::Axis a : comfort::rated_axes(m.point, m.purpose)) rated.emplace_back(comfort::name(a));
        diags_.error(g.key_loc, fmt::format("ISO 2631-1 gives no weighting for axis {} at the {} for {}; it rates {} "
                                            "there",
                                            comfort::name(g.axis), comfort::name(m.point), comfort::name(m.purpose),
                                            list_of(rated)));
        ok = false;
    }
    return ok;
}

}  // namespace gravelsim
