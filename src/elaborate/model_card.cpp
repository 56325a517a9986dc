// .model NAME TYPE(P=V ...) and .model NAME TYPE P=V ...: checked against
// the model types of device_model.cpp before any element is built, so an
// element may use a model defined further down, as in SPICE.
#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

const ModelType* find_type(std::string_view key) {
    for (const auto& t : model_types())
        if (iequals(t.key, key)) return &t;
    return nullptr;
}

const ModelParameter* find_parameter(const ModelType& type, std::string_view name) {
    for (const auto& p : type.parameters) {
        if (iequals(p.name, name)) return &p;
        for (auto alias : p.aliases)
            if (iequals(alias, name)) return &p;
    }
    return nullptr;
}

// One `P=V` of the card, from an assignment item or a call argument.
struct Assignment {
    std::string name;
    SourceLoc name_loc;
    netlist::Value value;
};

std::optional<Assignment> split_argument(const netlist::Value& arg) {
    const std::size_t eq = arg.text.find('=');
    if (eq == std::string::npos) return std::nullopt;
    auto trim = [](std::string s) {
        const auto b = s.find_first_not_of(" \t");
        const auto e = s.find_last_not_of(" \t");
        return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
    };
    Assignment a;
    a.name = trim(arg.text.substr(0, eq));
    a.name_loc = arg.loc;
    a.name_loc.length = static_cast<std::uint32_t>(std::max<std::size_t>(1, a.name.size()));
    std::size_t value_start = arg.text.find_first_not_of(" \t", eq + 1);
    if (value_start == std::string::npos) value_start = arg.text.size();
    a.value = netlist::Value{trim(arg.text.substr(value_start)), arg.loc.advanced(static_cast<std::uint32_t>(value_start)),
                             false};
    // IS={expression} or IS='expression' (a subcircuit's parameters in it): the expression inside.
    const std::string& v = a.value.text;
    if (v.size() >= 2 && ((v.front() == '{' && v.back() == '}') || (v.front() == '\'' && v.back() == '\''))) {
        a.value.text = v.substr(1, v.size() - 2);
        a.value.loc = a.value.loc.advanced(1);
        a.value.braced = true;
    }
    a.value.loc.length = static_cast<std::uint32_t>(std::max<std::size_t>(1, a.value.text.size()));
    return a;
}

}  // namespace

void Elaborator::read_models(const netlist::Scope& scope) {
    for (const auto& statement : scope.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card == nullptr || card->command != "model") continue;
        read_model(*card, models_, globals_);
    }
}

void Elaborator::read_model(const netlist::DotCard& card, std::unordered_map<std::string, DeviceModelPtr>& into,
                            ParamScope& params) {
    const char* usage = "expected .model NAME TYPE(PARAMETER=VALUE ...)";
    if (card.items.size() < 2 || card.items[0].kind != netlist::Item::Kind::value) {
        diags_.error(card.items.empty() ? card.loc : card.items[0].loc, usage);
        return;
    }
    const netlist::Item& name_item = card.items[0];
    const netlist::Item& type_item = card.items[1];
    const std::string type_text = type_item.kind == netlist::Item::Kind::call ? type_item.name : type_item.value.text;
    const SourceLoc type_loc = type_item.kind == netlist::Item::Kind::call ? type_item.name_loc : type_item.loc;
    const ModelType* type = type_item.kind == netlist::Item::Kind::assignment ? nullptr : find_type(type_text);
    if (type == nullptr) {
        std::vector<std::string> keys;
        std::string list;
        for (const auto& t : model_types()) {
            keys.emplace_back(t.key);
            list += (list.empty() ? "" : ", ") + to_upper(std::string(t.key)) + " (" + std::string(t.summary) + ")";
        }
        diags_.error(type_loc, fmt::format("model type '{}' of '{}' is not supported{}; gravelsim knows {}", type_text,
                                           name_item.value.text, did_you_mean(to_lower(type_text), keys), list));
        return;
    }
    DeviceModel model;
    model.name = to_lower(name_item.value.text);
    model.type = std::string(type->key);
    model.loc = name_item.loc;
    for (const auto& p : type->parameters) model.values.emplace_back(std::string(p.name), p.fallback);

    std::vector<Assignment> assignments;
    bool clean = true;
    if (type_item.kind == netlist::Item::Kind::call) {
        for (const auto& arg : type_item.args) {
            auto a = split_argument(arg);
            if (!a) {
                diags_.error(arg.loc, fmt::format("{}: expected PARAMETER=VALUE in the model's list, got '{}'",
                                                  model.name, arg.text));
                clean = false;
                continue;
            }
            assignments.push_back(*a);
        }
    }
    for (std::size_t i = 2; i < card.items.size(); ++i) {
        const auto& item = card.items[i];
        if (item.kind != netlist::Item::Kind::assignment || item.key_is_call) {
            diags_.error(item.loc, fmt::format("{}: expected PARAMETER=VALUE, got '{}'", model.name,
                                               item.kind == netlist::Item::Kind::call ? item.name : item.value.text));
            clean = false;
            continue;
        }
        assignments.push_back(Assignment{item.name, item.name_loc, item.value});
    }
    std::vector<std::string> known;
    for (const auto& p : type->parameters) known.emplace_back(p.name);
    for (const auto& a : assignments) {
        const ModelParameter* p = find_parameter(*type, a.name);
        if (p == nullptr) {
            bool descriptive = false;
            for (auto name : type->descriptive) descriptive = descriptive || iequals(name, a.name);
            if (descriptive) continue;
            bool ignored = false;
            for (auto name : type->ignored) ignored = ignored || iequals(name, a.name);
            if (ignored) {
                const bool flag = (model.type == "c" && iequals(a.name, "c")) || (model.type == "l" && iequals(a.name, "l"));
                const char* why = flag                        ? "in ngspice only a flag naming the device kind"
                                  : model.type == "d"         ? "no noise, sidewall terms or temperature coefficients "
                                                                "beyond those of IS, VJ and CJO"
                                  : iequals(a.name, "level") ? "ngspice has one level of this model"
                                                              : "noise and breakdown limits are not modelled";
                diags_.warning(a.name_loc, fmt::format("{}: model parameter '{}' is not modelled by gravelsim ({}); "
                                                       "ignored",
                                                       model.name, a.name, why));
                continue;
            }
            if (model.type == "l") {
                bool geometry = false;
                for (const char* g : {"NT", "CSECT", "LENGTH", "DIA", "MU"}) geometry = geometry || iequals(g, a.name);
                if (geometry) {
                    diags_.error(a.name_loc, fmt::format("{}: an inductance from the coil's geometry (NT, CSECT, "
                                                         "LENGTH, DIA, MU) is not supported; give IND= or the "
                                                         "inductance on the element",
                                                         model.name));
                    clean = false;
                    continue;
                }
            }
            diags_.error(a.name_loc, fmt::format("{}: unknown {} model parameter '{}'{}", model.name,
                                                 to_upper(std::string(type->key)), a.name, did_you_mean(a.name, known)));
            clean = false;
            continue;
        }
        auto v = evaluate_value(a.value, params, diags_);
        if (!v) {
            clean = false;
            continue;
        }
        for (auto& [name, value] : model.values)
            if (name == p->name) value = *v;
        model.given.emplace_back(p->name);
    }
    if (!clean) return;
    if (!check_model(model, card)) return;
    std::string key = model.name;  // not model.name itself: the model is moved from in the same call
    if (!into.emplace(std::move(key), std::make_shared<const DeviceModel>(std::move(model))).second) {
        diags_.error(name_item.loc, fmt::format("model '{}' is defined twice", name_item.value.text));
    }
}

// Ranges where a value outside would make the equations meaningless.
bool Elaborator::check_model(const DeviceModel& model, const netlist::DotCard& card) {
    auto positive = [&](std::string_view p) {
        if (model.get(p) > 0) return true;
        diags_.error(card.loc, fmt::format("{}: {} must be positive, got {:g}", model.name, p, model.get(p)));
        return false;
    };
    auto non_negative = [&](std::string_view p) {
        if (model.get(p) >= 0) return true;
        diags_.error(card.loc, fmt::format("{}: {} must not be negative, got {:g}", model.name, p, model.get(p)));
        return false;
    };
    if (model.type == "d") {
        bool ok = positive("IS") && positive("N") && non_negative("RS") && non_negative("CJO") && positive("VJ") &&
                  non_negative("TT") && positive("BV") && positive("IBV") && non_negative("IKF") &&
                  non_negative("IKR") && non_negative("ISR") && positive("NR") && positive("EG") &&
                  (!model.was_given("NBV") || positive("NBV"));
        if (ok && !(model.get("M") >= 0 && model.get("M") < 1)) {
            diags_.error(card.loc, fmt::format("{}: M must be in [0, 1), got {:g}", model.name, model.get("M")));
            ok = false;
        }
        if (ok && !(model.get("FC") >= 0 && model.get("FC") < 1)) {
            diags_.error(card.loc, fmt::format("{}: FC must be in [0, 1), got {:g}", model.name, model.get("FC")));
            ok = false;
        }
        return ok;
    }
    if (model.type == "sw") return positive("RON") && positive("ROFF") && non_negative("VH");
    if (model.type == "csw") return positive("RON") && positive("ROFF") && non_negative("IH");
    return true;
}

bool Elaborator::has_model(std::string_view written) const {
    const std::string name = to_lower(std::string(written));
    for (const Frame* f = frame_; f != nullptr; f = f->parent)
        if (f->models.count(name) != 0) return true;
    return models_.count(name) != 0;
}

DeviceModelPtr Elaborator::model(const netlist::Value& written, std::string_view type, std::string_view element_kind) {
    const std::string name = to_lower(written.text);
    // The innermost subcircuit's own models first, then the enclosing ones, then the top level's.
    auto it = models_.end();
    for (const Frame* f = frame_; f != nullptr && it == models_.end(); f = f->parent) {
        auto local = f->models.find(name);
        if (local != f->models.end()) {
            if (local->second->type != type) {
                diags_.error(written.loc, fmt::format("model '{}' is a {} model; a {} needs a model of type {}", written.text,
                                                      to_upper(local->second->type), element_kind,
                                                      to_upper(std::string(type))));
                return nullptr;
            }
            return local->second;
        }
    }
    it = models_.find(name);
    if (it == models_.end()) {
        std::vector<std::string> names;
        for (const Frame* f = frame_; f != nullptr; f = f->parent)
            for (const auto& [n, m] : f->models)
                if (m->type == type) names.push_back(n);
        for (const auto& [n, m] : models_)
            if (m->type == type) names.push_back(n);
        diags_.error(written.loc, fmt::format("unknown model '{}'{}; a {} needs a .model {} {}(...) card", written.text,
                                              did_you_mean(name, names), element_kind, written.text,
                                              to_upper(std::string(type))));
        return nullptr;
    }
    if (it->second->type != type) {
        diags_.error(written.loc, fmt::format("model '{}' is a {} model; a {} needs a model of type {}", written.text,
                                              to_upper(it->second->type), element_kind, to_upper(std::string(type))));
        return nullptr;
    }
    return it->second;
}

}  // namespace gravelsim
