// .meas tran|ac NAME ...: reads ngspice's measurement syntax into a Measurement.
//   statistics  FUNC signal [FROM=] [TO=] [TD=] [WEIGHTING=]
//   SEAT        SEAT surface base [FROM=] [TO=] [TD=] [WEIGHTING=]
//   VTV         VTV axis=signal ... [POINT=] [PURPOSE=] (measure_total_card.cpp)
//   FIND        FIND signal AT=x | FIND signal WHEN cond [options]
//   WHEN        WHEN cond [options]
//   TRIG/TARG   TRIG signal VAL=v [options] | TRIG AT=x, then TARG signal VAL=v [options] | TARG AT=x
// where a signal is a probe call, a {expression} or ngspice's par('expression'),
// cond is signal=value or signal=signal and options are RISE=n|FALL=n|
// CROSS=n (n a count or LAST), a bare LAST, TD=, FROM=, TO=.
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "column_quantity.hpp"
#include "elaborator_impl.hpp"
#include "written_call.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/expr/forwarding_binder.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

using Item = netlist::Item;

const char* const usage =
    ".meas tran|ac NAME MAX|MIN|PP|AVG|RMS|INTEG|MIN_AT|MAX_AT|AW|VDV|MTVV|CREST signal [FROM=] [TO=] [TD=], "
    "or SEAT surface base [WEIGHTING=], or VTV x=signal [y=] [z=] [rx=] [ry=] [rz=] [POINT=] [PURPOSE=], "
    "or FIND signal AT=x, or FIND signal WHEN signal=value [RISE|FALL|CROSS=n|LAST] [TD=], or WHEN signal=value ..., "
    "or TRIG signal VAL=v [RISE|FALL|CROSS=n] [TD=] TARG signal VAL=v [...]";

std::string upper(std::string word) {
    for (char& c : word) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return word;
}

bool is_word(const Item& item, const char* word) {
    return item.kind == Item::Kind::value && !item.value.braced && iequals(item.value.text, word);
}

// Names in a PARAM= formula: the measurements defined before it (their
// results, run-time slots), then parameters.
class MeasureFormulaBinder final : public expr::ForwardingBinder {
public:
    MeasureFormulaBinder(const ParamScope& params, const std::vector<Measurement>& earlier,
                         std::vector<std::size_t>& inputs)
        : ForwardingBinder(params), earlier_(earlier), inputs_(inputs) {}
    std::vector<std::string> parameter_names() const override {
        std::vector<std::string> names = ForwardingBinder::parameter_names();
        for (const auto& m : earlier_) names.push_back(m.name);
        return names;
    }
    std::optional<std::size_t> bind_variable(std::string_view name) override {
        // The latest measurement of that name (a name may be measured again).
        for (std::size_t i = earlier_.size(); i-- > 0;) {
            if (!iequals(earlier_[i].name, name)) continue;
            for (std::size_t slot = 0; slot < inputs_.size(); ++slot)
                if (inputs_[slot] == i) return slot;
            inputs_.push_back(i);
            return inputs_.size() - 1;
        }
        return std::nullopt;
    }

private:
    const std::vector<Measurement>& earlier_;
    std::vector<std::size_t>& inputs_;
};

}  // namespace

// Reads one card; on any error reports it and adds nothing.
std::optional<comfort::Weighting> Elaborator::read_weighting(const netlist::Value& value) {
    auto w = comfort::parse_weighting(to_lower(value.text));
    if (!w)
        diags_.error(value.loc, fmt::format("unknown weighting '{}'{}", value.text,
                                            did_you_mean(to_lower(value.text), comfort::weighting_names())));
    return w;
}

void Elaborator::read_measure(const netlist::DotCard& card) {
    const auto& items = card.items;
    if (items.size() < 3 || items[0].kind != Item::Kind::value || items[1].kind != Item::Kind::value ||
        items[1].value.braced) {
        diags_.error(card.loc, fmt::format("expected {}", usage));
        return;
    }
    if (iequals(items[0].value.text, "psd")) {
        read_measure_psd(card);
        return;
    }
    Measurement m;
    const std::string analysis = to_lower(items[0].value.text);
    if (analysis == "ac") m.analysis = Measurement::Analysis::ac;
    else if (analysis == "dc") m.analysis = Measurement::Analysis::dc;
    else if (analysis != "tran") {
        diags_.warning(card.loc, fmt::format("only '.meas tran', '.meas dc', '.meas ac' and '.meas psd' are run by gravelsim; "
                                             "'.meas {}' is ignored",
                                             items[0].value.text));
        return;
    }
    const bool ac = m.analysis == Measurement::Analysis::ac;
    // The list this measurement joins (and whose earlier results a PARAM= reads).
    std::vector<Measurement>& same_analysis = ac ? circuit_->ac_measurements
                                              : m.analysis == Measurement::Analysis::dc ? circuit_->dc_measurements
                                                                                         : circuit_->measurements;
    m.name = to_lower(items[1].value.text);
    m.loc = card.loc;
    m.where = options_.sources != nullptr
                  ? fmt::format("{}:{}:{}", options_.sources->path(card.loc.file), card.loc.line, card.loc.col)
                  : fmt::format("{}:{}", card.loc.line, card.loc.col);
    for (const auto* list : {&circuit_->measurements, &circuit_->ac_measurements, &circuit_->dc_measurements}) {
        for (const auto& other : *list) {
            if (other.name == m.name) {
                diags_.warning(items[1].loc, fmt::format("a second measurement named '{}': as in ngspice both are "
                                                         "measured and reported, and formulas after this card read "
                                                         "this one",
                                                         m.name));
                break;
            }
        }
    }

    bool ok = true;
    std::size_t k = 2;
    // A new tran channel for a {expression} (or par('expression')); its index, or nullopt after an error.
    auto add_expression_channel = [&](const netlist::Value& text, bool measured) -> std::optional<std::size_t> {
        ProbePtr p = read_tran_expression(text);
        if (!p) return std::nullopt;
        if (measured) {
            m.signal = std::move(p);
            // The text compiled, so it parses again without a message.
            if (expr::NodePtr tree = expr::parse(text.text, text.loc, diags_))
                m.quantity = expression_quantity(*circuit_, *tree);
            return 0;
        }
        m.more_signals.push_back(std::move(p));
        return m.more_signals.size();
    };
    // A new channel for a probe call, or ngspice's par('expression'), which
    // spells a {expression}; its index, or nullopt after an error.
    auto add_channel = [&](const std::string& function, SourceLoc name_loc, SourceLoc loc,
                           const std::vector<netlist::Value>& args, bool measured) -> std::optional<std::size_t> {
        if (!ac && iequals(function, "par") && args.size() == 1) return add_expression_channel(args[0], measured);
        if (ac) {
            AcProbePtr p = read_ac_signal(function, name_loc, loc, args);
            if (!p) return std::nullopt;
            if (m.ac_signals.empty()) m.ac_signals.emplace_back();  // channel 0, the measured signal
            if (measured) {
                m.ac_signals[0] = std::move(p);
                return 0;
            }
            m.ac_signals.push_back(std::move(p));
            return m.ac_signals.size() - 1;
        }
        ProbePtr p = read_tran_signal(function, name_loc, args);
        if (!p) return std::nullopt;
        if (measured) {
            m.signal = std::move(p);
            m.quantity = call_quantity(*circuit_, to_lower(function), args.empty() ? "" : args[0].text);
            return 0;
        }
        m.more_signals.push_back(std::move(p));
        return m.more_signals.size();
    };
    auto signal_item = [&](bool measured) -> std::optional<std::size_t> {
        if (k >= items.size()) {
            diags_.error(items.back().loc, fmt::format("'.meas {}': a signal is missing here; expected {}", m.name,
                                                       ac ? "an AC probe such as vdb(out)" : "a probe such as v(out)"));
            return std::nullopt;
        }
        const Item& item = items[k++];
        if (item.kind == Item::Kind::call) return add_channel(item.name, item.name_loc, item.loc, item.args, measured);
        if (!ac && item.kind == Item::Kind::value && item.value.braced) return add_expression_channel(item.value, measured);
        diags_.error(item.loc, ac ? "expected an AC probe such as vm(out), vdb(out) or vp(out)"
                                  : "expected a probe such as v(out) or a {expression}");
        return std::nullopt;
    };
    auto number = [&](const netlist::Value& v) { return evaluate_value(v, globals_, diags_); };
    // RISE=, FALL=, CROSS=, LAST, TD= (and FROM=/TO= for the measurement) after a condition.
    auto read_options = [&](CrossingSpec* c, bool allow_window) {
        bool edge_given = false;
        while (k < items.size() && !is_word(items[k], "targ")) {
            const Item& item = items[k];
            if (c != nullptr && is_word(item, "last")) {
                c->last = true;
                ++k;
                continue;
            }
            if (item.kind != Item::Kind::assignment || item.key_is_call) {
                diags_.error(item.loc, fmt::format("unexpected '{}' in '.meas {}'; expected {}",
                                                   item.kind == Item::Kind::call ? item.name + "(...)" : item.value.text,
                                                   m.name, usage));
                ok = false;
                return;
            }
            ++k;
            std::string key = to_lower(item.name);
            if (c != nullptr && (key == "rise" || key == "fall" || key == "cross")) {
                if (edge_given) {
                    diags_.error(item.name_loc, "give only one of RISE=, FALL= and CROSS=");
                    ok = false;
                    return;
                }
                edge_given = true;
                c->edge = key == "rise" ? CrossingEdge::rise : key == "fall" ? CrossingEdge::fall : CrossingEdge::any;
                if (iequals(item.value.text, "last")) {
                    c->last = true;
                    continue;
                }
                auto n = number(item.value);
                if (!n) {
                    ok = false;
                    return;
                }
                if (*n < 1 || *n != std::floor(*n) || *n > 1e9) {
                    diags_.error(item.value.loc, fmt::format("{}= needs a count 1, 2, ... or LAST, not '{}'",
                                                             item.name, item.value.text));
                    ok = false;
                    return;
                }
                c->count = static_cast<int>(*n);
            } else if (key == "td" && !ac) {
                auto v = number(item.value);
                if (!v) {
                    ok = false;
                    return;
                }
                if (c != nullptr) c->from = *v;
                else m.from = m.from ? std::max(*m.from, *v) : *v;
            } else if (allow_window && (key == "from" || key == "to")) {
                auto v = number(item.value);
                if (!v) {
                    ok = false;
                    return;
                }
                (key == "from" ? m.from : m.to) = *v;
            } else if (c == nullptr && !ac && key == "weighting") {
                auto w = read_weighting(item.value);
                if (!w) {
                    ok = false;
                    return;
                }
                m.weighting = *w;
            } else {
                std::vector<std::string> known;
                if (c != nullptr) known = {"rise", "fall", "cross"};
                if (!ac) known.push_back("td");
                if (allow_window) known.insert(known.end(), {"from", "to"});
                if (c == nullptr && !ac) known.push_back("weighting");
                std::string list;
                for (const auto& word : known) list += (list.empty() ? "" : ", ") + upper(word) + "=";
                diags_.error(item.name_loc, fmt::format("'.meas {}' takes {} here, not '{}'{}", m.name, list, item.name,
                                                        did_you_mean(key, known)));
                ok = false;
                return;
            }
        }
    };
    // cond: signal=value or signal=signal, one assignment item.
    auto read_condition = [&](CrossingSpec& c) {
        if (k >= items.size() || items[k].kind != Item::Kind::assignment || !items[k].key_is_call) {
            diags_.error(k < items.size() ? items[k].loc : items.back().loc,
                         fmt::format("'.meas {}': expected a condition such as {}=0.5 here", m.name,
                                     ac ? "vdb(out)" : "v(out)"));
            ok = false;
            return;
        }
        const Item& item = items[k++];
        auto channel = add_channel(item.name, item.name_loc, item.loc, item.args, false);
        if (!channel) {
            ok = false;
            return;
        }
        c.signal = *channel;
        if (auto call = split_written_call(item.value)) {
            auto level = add_channel(call->function, item.value.loc, item.value.loc, call->args, false);
            if (!level) {
                ok = false;
                return;
            }
            c.level_signal = *level;
            return;
        }
        auto v = number(item.value);
        if (!v) {
            ok = false;
            return;
        }
        c.level = *v;
    };
    // TRIG/TARG: AT=x, or signal VAL=v.
    auto read_event = [&](CrossingSpec& c, const char* keyword) {
        if (k < items.size() && items[k].kind == Item::Kind::assignment && !items[k].key_is_call &&
            iequals(items[k].name, "at")) {
            auto v = number(items[k].value);
            ++k;
            if (!v) {
                ok = false;
                return;
            }
            c.at = *v;
            return;
        }
        auto channel = signal_item(false);
        if (!channel) {
            ok = false;
            return;
        }
        c.signal = *channel;
        if (k >= items.size() || items[k].kind != Item::Kind::assignment || !iequals(items[k].name, "val")) {
            diags_.error(k < items.size() ? items[k].loc : items.back().loc,
                         fmt::format("'.meas {}': {} needs VAL=value after its signal", m.name, keyword));
            ok = false;
            return;
        }
        auto v = number(items[k].value);
        ++k;
        if (!v) {
            ok = false;
            return;
        }
        c.level = *v;
        read_options(&c, false);
    };

    // PARAM='expression': a formula of the measurements before it and parameters.
    if (items[k].kind == Item::Kind::assignment && !items[k].key_is_call && iequals(items[k].name, "param")) {
        const Item& formula = items[k];
        if (items.size() > k + 1) {
            diags_.error(items[k + 1].loc, fmt::format("unexpected item in '.meas {}' after its PARAM=", m.name));
            return;
        }
        m.kind = Measurement::Kind::param;
        MeasureFormulaBinder binder(globals_, same_analysis, m.formula_inputs);
        expr::NodePtr tree = expr::parse(formula.value.text, formula.value.loc, diags_);
        if (!tree) return;
        auto program = expr::compile(*tree, binder, diags_);
        if (!program) return;
        m.formula = std::move(*program);
        same_analysis.push_back(std::move(m));
        return;
    }
    const Item& function_item = items[k];
    if (function_item.kind != Item::Kind::value || function_item.value.braced) {
        diags_.error(function_item.loc, fmt::format("expected a measurement function here; {}", usage));
        return;
    }
    const std::string function = to_lower(function_item.value.text);
    ++k;
    if (function == "find") {
        if (!signal_item(true)) return;
        if (k < items.size() && items[k].kind == Item::Kind::assignment && iequals(items[k].name, "at")) {
            auto v = number(items[k].value);
            if (!v) return;
            ++k;
            m.kind = Measurement::Kind::find_at;
            m.at = *v;
            read_options(nullptr, false);
        } else if (k < items.size() && is_word(items[k], "when")) {
            ++k;
            m.kind = Measurement::Kind::find_when;
            read_condition(m.when);
            if (ok) read_options(&m.when, false);
        } else {
            diags_.error(k < items.size() ? items[k].loc : function_item.loc,
                         fmt::format("'.meas {}': FIND needs AT=x or WHEN condition after its signal", m.name));
            return;
        }
    } else if (function == "when") {
        m.kind = Measurement::Kind::when;
        read_condition(m.when);
        if (ok) read_options(&m.when, false);
    } else if (function == "trig") {
        m.kind = Measurement::Kind::trig_targ;
        read_event(m.when, "TRIG");
        if (!ok) return;
        if (k >= items.size() || !is_word(items[k], "targ")) {
            diags_.error(k < items.size() ? items[k].loc : items.back().loc,
                         fmt::format("'.meas {}': TRIG needs a TARG part: TARG signal VAL=value", m.name));
            return;
        }
        ++k;
        read_event(m.targ, "TARG");
    } else {
        auto kind = parse_measurement_kind(function);
        if (!kind) {
            std::vector<std::string> names = measurement_kind_names();
            names.insert(names.end(), {"find", "when", "trig"});
            diags_.error(function_item.loc, fmt::format("unknown measurement '{}'{}; expected {}",
                                                        function_item.value.text, did_you_mean(function, names), usage));
            return;
        }
        m.kind = *kind;
        const bool comfort = m.kind == Measurement::Kind::aw || m.kind == Measurement::Kind::vdv ||
                             m.kind == Measurement::Kind::mtvv || m.kind == Measurement::Kind::crest ||
                             m.kind == Measurement::Kind::vtv || m.kind == Measurement::Kind::seat;
        if (comfort && m.analysis != Measurement::Analysis::tran) {
            diags_.error(function_item.loc, fmt::format("'{}' measures a transient signal; use '.meas tran'",
                                                        function_item.value.text));
            return;
        }
        if (m.kind == Measurement::Kind::vtv) {
            if (!read_total_value_measure(items, k, function_item, m)) return;
            k = items.size();
        } else {
            if (!signal_item(true)) return;
            // SEAT: the seat surface, then its base (channel 1).
            if (m.kind == Measurement::Kind::seat && !signal_item(false)) return;
            read_options(nullptr, true);
        }
    }
    if (!ok) return;
    if (k < items.size()) {
        diags_.error(items[k].loc, fmt::format("unexpected item in '.meas {}'; expected {}", m.name, usage));
        return;
    }
    if (m.from && m.to && *m.to < *m.from) {
        diags_.error(card.loc, fmt::format(".meas {}: TO must not be before FROM", m.name));
        return;
    }
    same_analysis.push_back(std::move(m));
}

}  // namespace gravelsim
