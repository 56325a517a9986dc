#include "passive_value.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

namespace gravelsim::elements {
namespace {


struct KindTraits {
    const char* quantity;       // "resistance"
    const char* keyword;        // its value keyword, R=
    const char* model_type;     // .model NAME R
    const char* element;        // for messages
    const char* default_value;  // the model's default value parameter
    bool m_divides;             // m= parallel devices divide R and L
    bool geometric;             // L= and W= give the value from the model
};

KindTraits traits(PassiveKind kind) {
    switch (kind) {
        case PassiveKind::resistor: return {"resistance", "r", "r", "resistor", "R", true, true};
        case PassiveKind::capacitor: return {"capacitance", "c", "c", "capacitor", "CAP", false, true};
        default: return {"inductance", "l", "l", "inductor", "IND", true, false};
    }
}

bool given(double v) { return !std::isnan(v); }

// A value from the model's geometry: R = RSH (L - 2 SHORT) / (W - 2 NARROW),
// C = CJ (L - SHORT)(W - NARROW) + 2 CJSW ((L - SHORT) + (W - NARROW)), as
// ngspice 39 computes them (checked against its `show` of both).
std::optional<double> geometric_value(CardReader& reader, PassiveKind kind, const DeviceModel& model,
                                      std::optional<double> length, std::optional<double> width) {
    const std::string who = reader.context().qualified(reader.name());
    const bool resistor = kind == PassiveKind::resistor;
    const char* per_area = resistor ? "RSH" : "CJ";
    if (!given(model.get(per_area))) return std::nullopt;
    if (!length && !resistor && given(model.get("DEFL"))) length = model.get("DEFL");
    if (!length) {
        reader.error(reader.loc(), fmt::format("{}: its model '{}' gives {} but the element no length L=", who,
                                               model.name, per_area));
        return std::nullopt;
    }
    const double w = width.value_or(model.get("DEFW"));
    const double l_eff = *length - (resistor ? 2.0 : 1.0) * model.get("SHORT");
    const double w_eff = w - (resistor ? 2.0 : 1.0) * model.get("NARROW");
    if (!(l_eff > 0) || !(w_eff > 0)) {
        reader.error(reader.loc(), fmt::format("{}: the effective length {:g} m and width {:g} m (after SHORT and "
                                               "NARROW of model '{}') must be positive",
                                               who, l_eff, w_eff, model.name));
        return std::nullopt;
    }
    if (resistor) return model.get("RSH") * l_eff / w_eff;
    return model.get("CJ") * l_eff * w_eff + 2.0 * model.get("CJSW") * (l_eff + w_eff);
}

// 1 + TC1 dT + TC2 dT^2 (a resistor's TCE instead: 1.01^(TCE dT)), dT from
// the model's TNOM to the instance's TEMP= (or 27 C + DTEMP=).
std::optional<double> temperature_factor(CardReader& reader, PassiveKind kind, const DeviceModel* model) {
    auto from_model = [&](const char* p, double fallback) { return model != nullptr ? model->get(p) : fallback; };
    double tc1 = from_model("TC1", 0.0), tc2 = from_model("TC2", 0.0);
    double dtemp = 0.0;
    std::optional<double> temp;
    bool ok = reader.option_into("tc1", tc1);
    ok = reader.option_into("tc2", tc2) && ok;
    ok = reader.option_into("dtemp", dtemp) && ok;
    ok = reader.option_into("temp", temp) && ok;
    if (!ok) return std::nullopt;
    // TEMP= is the instance's temperature; DTEMP= is relative to the circuit's
    // (.options temp=); a model's TNOM defaults to .options tnom=.
    const double temperature = temp.value_or(reader.context().circuit_temperature() + dtemp);
    const double tnom = model != nullptr && model->was_given("TNOM") ? model->get("TNOM")
                                                                      : reader.context().nominal_temperature();
    const double dt = temperature - tnom;
    const double tce = kind == PassiveKind::resistor ? from_model("TCE", 0.0) : 0.0;
    if (tce != 0.0) return std::pow(1.01, tce * dt);
    return 1.0 + tc1 * dt + tc2 * dt * dt;
}

}  // namespace

std::vector<std::string> passive_options(PassiveKind kind) {
    KindTraits t = traits(kind);
    std::vector<std::string> known{t.keyword, "m", "scale", "tc1", "tc2", "temp", "dtemp"};
    if (t.geometric) {
        known.emplace_back("l");
        known.emplace_back("w");
    }
    return known;
}

std::optional<TwoTerminal> read_two_terminal(CardReader& reader, PassiveKind kind) {
    const KindTraits t = traits(kind);
    auto a = reader.next_node("positive node");
    auto b = reader.next_node("negative node");
    // Positional: the value and a model name, in either order (ngspice takes
    // "1k RMOD" on an R, "CMOD 1u" on a C); a name is a model's if a .model
    // of that name is visible, else an expression.
    std::optional<double> value;
    const netlist::Value* model_name = nullptr;
    bool value_read = false, ok = true;
    for (int positional = 0; positional < 2; ++positional) {
        const netlist::Item* next = reader.peek();
        if (next == nullptr || next->kind != netlist::Item::Kind::value) break;
        if (model_name == nullptr && !next->value.braced && reader.context().has_model(next->value.text)) {
            model_name = &next->value;
            reader.next();
            continue;
        }
        if (value_read) break;
        value = reader.next_number(t.quantity);
        value_read = true;
        ok = ok && value.has_value();
    }
    if (!value_read && reader.find_option(t.keyword) != nullptr) {
        value = reader.option(t.keyword);
        value_read = true;
        ok = ok && value.has_value();
    }
    DeviceModelPtr model;
    if (model_name != nullptr) {
        model = reader.context().model(*model_name, t.model_type, t.element);
        ok = ok && model != nullptr;
    }
    std::optional<double> length, width;
    if (t.geometric) {
        ok = reader.option_into("l", length) && ok;
        ok = reader.option_into("w", width) && ok;
    }
    auto factor = temperature_factor(reader, kind, model.get());
    ok = ok && factor.has_value();
    if (ok && !value_read) {
        if (model == nullptr) {
            value = reader.next_number(t.quantity);  // reports what stands where the value should
            ok = value.has_value();
        } else if (given(model->get(t.default_value))) {
            value = model->get(t.default_value);
        } else if (t.geometric && given(model->get(kind == PassiveKind::resistor ? "RSH" : "CJ"))) {
            value = geometric_value(reader, kind, *model, length, width);
            ok = value.has_value();
        } else {
            const char* hint = kind == PassiveKind::resistor    ? "R=, or RSH= with L= on the element"
                               : kind == PassiveKind::capacitor ? "CAP=, or CJ= with L= on the element"
                                                                : "IND=";
            reader.error(reader.loc(), fmt::format("{}: no {}: neither the element nor its model '{}' gives one ({})",
                                                   reader.context().qualified(reader.name()), t.quantity, model->name,
                                                   hint));
            ok = false;
        }
    }
    std::optional<double> ac_value;
    if (kind == PassiveKind::resistor) ok = reader.option_into("ac", ac_value) && ok;
    if (ok && value) *value *= *factor;
    if (ok && ac_value) *ac_value *= *factor;
    for (const char* name : {"scale", "m"}) {
        if (reader.find_option(name) == nullptr) continue;
        auto f = reader.option(name);
        if (!f) {
            ok = false;
            continue;
        }
        if (!(*f > 0) || !std::isfinite(*f)) {
            reader.error(reader.find_option(name)->value.loc,
                         fmt::format("{}: {}= must be positive, got {}", reader.context().qualified(reader.name()), name,
                                     *f));
            return std::nullopt;
        }
        for (std::optional<double>* v : {&value, &ac_value})
            if (*v) **v = std::string_view(name) == "m" && t.m_divides ? **v / *f : **v * *f;
    }
    // The m= of enclosing X instances, as ngspice 39 applies it.
    if (const double copies = reader.context().multiplicity(); copies != 1.0)
        for (std::optional<double>* v : {&value, &ac_value})
            if (*v) **v = t.m_divides ? **v / copies : **v * copies;
    if (!a || !b || !ok || !value) return std::nullopt;
    return TwoTerminal{*a, *b, *value, ac_value};
}

}  // namespace gravelsim::elements
