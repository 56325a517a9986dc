#include "gravelsim/elaborate/elaborator.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <fmt/format.h>

#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/expr/number.hpp"

#include "elaborator_impl.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {

std::unique_ptr<Circuit> elaborate(const netlist::Netlist& netlist, const ElaborationOptions& options,
                                   Diagnostics& diags) {
    Elaborator elaborator(options, diags);
    return elaborator.run(netlist);
}

std::unique_ptr<Circuit> elaborate_consuming(netlist::Netlist& netlist, const ElaborationOptions& options,
                                             Diagnostics& diags) {
    Elaborator elaborator(options, diags);
    elaborator.release_after_building(netlist.top);
    return elaborator.run(netlist);
}

Elaborator::Elaborator(const ElaborationOptions& options, Diagnostics& diags)
    : options_(options), diags_(diags), circuit_(std::make_unique<Circuit>()),
      override_used_(options.overrides.size(), false) {}

std::unique_ptr<Circuit> Elaborator::run(const netlist::Netlist& netlist) {
    Frame top;
    top.params = &globals_;
    top.definitions.push_back(&netlist.top);
    frame_ = &top;

    read_steps(netlist.top);
    define_stepped_parameters(netlist.top);
    read_functions(netlist.top, globals_);
    read_parameters(netlist.top, globals_, true);
    for (std::size_t i = 0; i < options_.overrides.size(); ++i) {
        if (override_used_[i]) continue;
        const auto& o = options_.overrides[i];
        diags_.error(o.name_loc.valid() ? o.name_loc : o.value.loc,
                     fmt::format("--param '{}' matches no top-level .param{}", o.name,
                                              did_you_mean(o.name, globals_.parameter_names())));
    }
    read_timing(netlist.top);
    read_roads(netlist.top);
    read_models(netlist.top);
    expand(netlist.top);
    for (auto& e : circuit_->elements()) e->resolve(*circuit_, diags_);
    read_analysis_cards(netlist.top);
    if (circuit_->analysis.ac) circuit_->analysis.ac->wavelength = wavelength_;
    check_psd_inputs();
    check_output_rows();
    SolverOptions& o = circuit_->analysis.options;
    if (has_mechanical_ && !o.abstol_given) o.abstol = mechanical_abstol;
    circuit_->notes.mechanical = has_mechanical_;
    report_unused_parameters();
    note_subcircuits(netlist);
    report_unrun_measurements();
    report_unbound_inputs();
    frame_ = nullptr;
    return std::move(circuit_);
}

void Elaborator::report_unrun_measurements() {
    const AnalysisSpec& spec = circuit_->analysis;
    for (const auto& m : circuit_->measurements) {
        if (!spec.tran)
            diags_.warning(m.loc, fmt::format("'.meas tran {}' is not measured: the netlist has no .tran card", m.name));
    }
    for (const auto& m : circuit_->ac_measurements) {
        if (!spec.ac)
            diags_.warning(m.loc, fmt::format("'.meas ac {}' is not measured: the netlist has no .ac card", m.name));
    }
    for (const auto& m : circuit_->dc_measurements) {
        if (!spec.dc)
            diags_.warning(m.loc, fmt::format("'.meas dc {}' is not measured: the netlist has no .dc card", m.name));
        else if (spec.dc->reelaborates())
            // Its probes are bound to one elaboration, and each TEMP or PARAM point is another.
            diags_.error(m.loc, fmt::format("'.meas dc {}' is not measured over a .dc TEMP or PARAM sweep in this "
                                            "version of gravelsim; sweep a V or I source",
                                            m.name));
    }
    for (const auto& m : circuit_->psd_measurements) {
        if (!spec.psd)
            diags_.warning(m.loc, fmt::format("'.meas psd {}' is not measured: the netlist has no .psd card", m.name));
    }
}

void Elaborator::read_parameters(const netlist::Scope& scope, ParamScope& params, bool top_level) {
    for (const auto& statement : scope.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card == nullptr || card->command != "param") continue;
        for (const auto& item : card->items) {
            if (item.kind == netlist::Item::Kind::assignment && item.key_is_call) continue;  // read_functions
            if (item.kind != netlist::Item::Kind::assignment) {
                diags_.error(item.loc, "expected NAME=VALUE on a .param card");
                continue;
            }
            std::string name = to_lower(item.name);
            const netlist::Value* value = &item.value;
            if (top_level) {
                for (std::size_t i = 0; i < options_.overrides.size(); ++i) {
                    if (to_lower(options_.overrides[i].name) == name) {
                        value = &options_.overrides[i].value;
                        override_used_[i] = true;
                        overridden_.insert(name);
                    }
                }
            }
            auto v = evaluate_value(*value, params, diags_);
            if (!v) continue;
            params.set(name, *v, item.name_loc, value);
            if (top_level) {
                const bool derived = !expr::parse_spice_number(item.value.text).has_value();
                auto& all = circuit_->parameters;
                auto same = std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.name == name; });
                if (same != all.end()) *same = {name, *v, derived, item.name_loc};
                else all.push_back({name, *v, derived, item.name_loc});
            }
        }
    }
}

void Elaborator::read_functions(const netlist::Scope& scope, ParamScope& params) {
    for (const auto& statement : scope.statements) {
        const auto* card = std::get_if<netlist::DotCard>(&statement);
        if (card == nullptr) continue;
        // ngspice (and HSPICE, Xyce) also define a function on a .param card: .param f(x)={2*x}.
        if (card->command == "param") {
            for (const auto& item : card->items)
                if (item.kind == netlist::Item::Kind::assignment && item.key_is_call) define_function(item, item.value, params);
            continue;
        }
        if (card->command != "func") continue;
        const auto& items = card->items;
        // name(args)={body}, or name(args) {body}.
        const netlist::Item* head = items.empty() ? nullptr : &items[0];
        const netlist::Value* body = nullptr;
        if (head != nullptr && head->kind == netlist::Item::Kind::assignment && head->key_is_call && items.size() == 1) {
            body = &head->value;
        } else if (head != nullptr && head->kind == netlist::Item::Kind::call && items.size() == 2 &&
                   items[1].kind == netlist::Item::Kind::value) {
            body = &items[1].value;
        }
        if (body == nullptr) {
            diags_.error(head != nullptr ? head->loc : card->loc,
                         "expected '.func NAME(ARG, ...) {EXPRESSION}' (or NAME(ARG, ...)={EXPRESSION})");
            continue;
        }
        define_function(*head, *body, params);
    }
}

void Elaborator::define_function(const netlist::Item& head, const netlist::Value& body, ParamScope& params) {
    expr::UserFunction f;
    f.loc = head.name_loc;
    bool ok = true;
    for (const auto& arg : head.args) {
        std::string name = to_lower(arg.text);
        const bool identifier = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
        if (!identifier || std::find(f.parameters.begin(), f.parameters.end(), name) != f.parameters.end()) {
            diags_.error(arg.loc, identifier ? fmt::format(".func {}: argument '{}' is named twice", head.name, arg.text)
                                             : fmt::format(".func {}: '{}' is not an argument name", head.name,
                                                           arg.text));
            ok = false;
        }
        f.parameters.push_back(std::move(name));
    }
    const auto builtins = expr::builtin_function_names();
    if (std::any_of(builtins.begin(), builtins.end(), [&](const std::string& b) { return iequals(b, head.name); })) {
        diags_.error(head.name_loc, fmt::format(".func {}: a built-in function of that name exists", head.name));
        ok = false;
    }
    f.body = expr::parse(body.text, body.loc, diags_);
    if (!f.body || !ok) return;
    params.define_function(to_lower(head.name), std::move(f));
}

// Only top-level parameters: a subcircuit's own may be needed by some
// instances and not by others.
WaveformPtr Elaborator::external_or(const std::string& qualified_name, WaveformPtr written) {
    for (const auto& input : options_.external_inputs) {
        if (input.element != qualified_name) continue;
        input.signal->bind(written ? written->value(0.0) : 0.0);
        return make_external_waveform(input.signal);
    }
    return written;
}

void Elaborator::report_unbound_inputs() {
    std::vector<std::string> sources;
    for (const auto& e : circuit_->elements())
        if (e->has_sources()) sources.push_back(e->name());
    for (const auto& input : options_.external_inputs) {
        if (input.signal->bound()) continue;
        std::string hint = did_you_mean(input.element, sources);
        if (hint.empty() && !sources.empty()) {
            hint = "; its sources are ";
            for (std::size_t i = 0; i < std::min<std::size_t>(sources.size(), 10); ++i)
                hint += (i ? ", " : "") + sources[i];
            if (sources.size() > 10) hint += ", ...";
        }
        diags_.error(SourceLoc{}, fmt::format("input '{}' is no independent source of the netlist (V, I, force, "
                                              "velocity, displacement or roadforce){}",
                                              input.element, hint));
    }
}

void Elaborator::report_unused_parameters() {
    for (const auto& p : globals_.unused()) {
        const auto& steps = circuit_->analysis.steps;
        auto stepped = std::find_if(steps.begin(), steps.end(), [&](const StepAxis& a) { return a.name == p.name; });
        if (stepped != steps.end()) {
            // Every point would be the same run: most likely a misspelt name.
            std::vector<std::string> others = globals_.parameter_names();
            std::erase(others, p.name);
            diags_.error(stepped->name_loc, fmt::format(".step sweeps parameter '{}', which nothing in the netlist uses{}",
                                                        p.name, did_you_mean(p.name, others)));
            continue;
        }
        diags_.warning(p.loc, fmt::format("parameter '{}' is never used{}", p.name,
                                          overridden_.count(p.name) != 0 ? " (so its --param has no effect)" : ""));
    }
}

void Elaborator::note_subcircuits(const netlist::Netlist& netlist) {
    for (const auto& def : netlist.top.subckts) {
        if (def->loc.file != netlist.title_loc.file) continue;
        circuit_->notes.definitions.push_back({Definition::Kind::subcircuit, def->name, def->name_loc,
                                               used_subckts_.count(def.get()) != 0});
    }
}

void Elaborator::expand(const netlist::Scope& scope) {
    for (std::size_t i = 0; i < scope.statements.size(); ++i) {
        const auto& statement = scope.statements[i];
        if (diags_.saturated()) return;
        if (const auto* card = std::get_if<netlist::ElementCard>(&statement)) {
            if (circuit_->elements().size() >= options_.max_elements) {
                if (!element_limit_reported_) {
                    diags_.error(card->loc, fmt::format("the flattened netlist exceeds {} elements (nested subcircuit "
                                                        "instances multiply); stopping here",
                                                        options_.max_elements));
                    element_limit_reported_ = true;
                }
                return;
            }
            build_element(*card);
            if (&scope == releasable_) {
                // Elements keep nothing that points into their card.
                std::vector<netlist::Item>().swap(std::get<netlist::ElementCard>(releasable_->statements[i]).items);
            }
        }
    }
}

void Elaborator::build_element(const netlist::ElementCard& card) {
    std::string first = to_lower(card.name);
    const ElementKind* kind = find_element_kind(first);
    if (kind == nullptr && !first.empty() && first[0] == 'x') {
        expand_instance(card);
        return;
    }
    if (kind == nullptr) {
        std::vector<std::string> keywords;
        for (const auto& k : element_kinds())
            if (k.keyword) keywords.emplace_back(k.key);
        std::string hint = did_you_mean(first, keywords);
        diags_.error(card.loc, fmt::format("unknown element type '{}' of '{}'{}; gravelsim knows R C L K V I E F G H B D S W "
                                           "and X (subcircuits){}",
                                           card.name.substr(0, 1), card.name, hint,
                                           keywords.empty() ? "" : " and the mechanical keywords"));
        return;
    }
    std::size_t first_item = 0;
    if (kind->keyword) {
        has_mechanical_ = true;
        if (card.items.empty() || card.items[0].kind != netlist::Item::Kind::value || card.items[0].value.braced) {
            diags_.error(card.loc, fmt::format("'{}' needs an instance name: {}", card.name, kind->usage));
            return;
        }
        first_item = 1;
    }
    if (frame_->multiplicity != 1.0 && !accepts_multiplicity(*kind, card)) return;
    CardReader reader(card, *this, first_item);
    std::unique_ptr<Element> element = kind->build(reader);
    if (!element) return;
    SourceLoc loc = element->loc();
    std::string name = element->name();
    if (!circuit_->add_element(std::move(element))) {
        diags_.error(loc, fmt::format("duplicate element name '{}'", name));
        diags_.note(circuit_->find_element(name)->loc(), "first defined here");
    }
}

void Elaborator::expand_instance(const netlist::ElementCard& card) {
    // X name node... subckt [k=v ...]: the last plain value names the subcircuit.
    std::vector<const netlist::Item*> positional;
    std::vector<const netlist::Item*> assignments;
    for (const auto& item : card.items) {
        if (item.kind == netlist::Item::Kind::assignment) assignments.push_back(&item);
        else if (item.kind == netlist::Item::Kind::value && !item.value.braced && item.value.text != "params:") positional.push_back(&item);
        else if (item.kind != netlist::Item::Kind::value || item.value.text != "params:") {
            diags_.error(item.loc, fmt::format("{}: unexpected '{}' on a subcircuit instance", card.name,
                                               item.kind == netlist::Item::Kind::call ? item.name : item.value.text));
        }
    }
    if (positional.empty()) {
        diags_.error(card.loc, fmt::format("{}: missing subcircuit name (X name nodes... subckt [k=v ...])", card.name));
        return;
    }
    const netlist::Item& name_item = *positional.back();
    positional.pop_back();
    std::string subckt_name = to_lower(name_item.value.text);
    const netlist::SubcktDef* def = find_subckt(subckt_name);
    if (def == nullptr) {
        diags_.error(name_item.loc, fmt::format("unknown subcircuit '{}'{}", name_item.value.text,
                                                did_you_mean(subckt_name, visible_subckt_names())));
        return;
    }
    if (positional.size() != def->pins.size()) {
        diags_.error(card.loc, fmt::format("{}: subcircuit '{}' has {} pin{}, but {} node{} given", card.name, def->name,
                                           def->pins.size(), def->pins.size() == 1 ? "" : "s", positional.size(),
                                           positional.size() == 1 ? " is" : "s are"));
        diags_.note(def->loc, fmt::format("'{}' is defined here", def->name));
        return;
    }
    used_subckts_.insert(def);
    for (std::size_t depth = 0; depth < active_.size(); ++depth) {
        if (active_[depth] != def) continue;
        std::string chain;
        for (std::size_t k = depth; k < active_.size(); ++k) chain += active_[k]->name + " -> ";
        diags_.error(card.loc, fmt::format("recursive subcircuit: {}{}", chain, def->name));
        return;
    }
    // Expansion recurses once per level: a chain of distinct definitions
    // thousands deep would overflow the stack.
    if (active_.size() >= options_.max_instance_depth) {
        diags_.error(card.loc, fmt::format("{}: subcircuit instances are nested deeper than {}", card.name,
                                           options_.max_instance_depth));
        diags_.note(def->loc, fmt::format("'{}' is defined here", def->name));
        return;
    }
    // Instances without elements multiply too (ten instances of ten instances of ...).
    if (instance_count_ >= options_.max_elements) {
        if (!element_limit_reported_) {
            diags_.error(card.loc, fmt::format("the flattened netlist exceeds {} subcircuit instances (nested subcircuit "
                                               "instances multiply); stopping here",
                                               options_.max_elements));
            element_limit_reported_ = true;
        }
        return;
    }
    ++instance_count_;

    // The instance's parameters: defaults from the definition, then the
    // overrides written on the card (evaluated where the card stands).
    ParamScope params(&globals_);
    std::vector<std::string> declared;
    const netlist::Item* m_item = nullptr;
    auto declares_m = std::any_of(def->params.begin(), def->params.end(), [](const netlist::Item& p) { return iequals(p.name, "m"); });
    for (const auto* a : assignments)
        if (!declares_m && iequals(a->name, "m")) m_item = a;
    std::optional<double> multiplicity = instance_multiplicity(m_item, !active_.empty());
    if (!multiplicity) return;
    for (const auto& p : def->params) {
        declared.push_back(to_lower(p.name));
        const netlist::Item* given = nullptr;
        for (const auto* a : assignments)
            if (iequals(a->name, p.name)) given = a;
        std::optional<double> v = given ? evaluate(given->value) : evaluate_value(p.value, params, diags_);
        if (v) params.set(to_lower(p.name), *v);
    }
    for (const auto* a : assignments) {
        if (a == m_item || std::find(declared.begin(), declared.end(), to_lower(a->name)) != declared.end()) continue;
        diags_.error(a->name_loc, fmt::format("{}: subcircuit '{}' has no parameter '{}'{}", card.name, def->name,
                                              a->name, did_you_mean(to_lower(a->name), declared)));
    }

    Frame inner;
    inner.prefix = frame_->prefix + to_lower(card.name) + ".";
    inner.params = &params;
    inner.parent = frame_;
    inner.multiplicity = frame_->multiplicity * *multiplicity;
    for (std::size_t i = 0; i < def->pins.size(); ++i) {
        inner.ports[to_lower(def->pins[i].text)] = node(positional[i]->value);
    }
    inner.definitions.push_back(&def->body);
    inner.definitions.insert(inner.definitions.end(), frame_->definitions.begin(), frame_->definitions.end());

    Frame* outer = frame_;
    frame_ = &inner;
    active_.push_back(def);
    read_functions(def->body, params);
    read_parameters(def->body, params, false);
    for (const auto& statement : def->body.statements) {
        const auto* dot = std::get_if<netlist::DotCard>(&statement);
        if (dot != nullptr && dot->command == "model") read_model(*dot, inner.models, params);
    }
    std::vector<const netlist::DotCard*> starting_values;  // .ic and .nodeset, read once the nodes exist
    for (const auto& statement : def->body.statements) {
        const auto* dot = std::get_if<netlist::DotCard>(&statement);
        if (dot == nullptr || dot->command == "param" || dot->command == "func" || dot->command == "model") continue;
        if (dot->command == "ic" || dot->command == "nodeset") starting_values.push_back(dot);
        else diags_.error(dot->loc, fmt::format("'.{}' is not allowed inside a subcircuit", dot->command));
    }
    expand(def->body);
    for (const netlist::DotCard* dot : starting_values) read_initial_conditions(*dot);
    active_.pop_back();
    frame_ = outer;
}

const netlist::SubcktDef* Elaborator::find_subckt(const std::string& lower_name) const {
    // One name table per scope, built on first use: an instance costs a
    // hash lookup per enclosing scope, not a scan of every definition.
    for (const netlist::Scope* scope : frame_->definitions) {
        auto [entry, fresh] = subckt_index_.try_emplace(scope);
        if (fresh) {
            for (const auto& def : scope->subckts) entry->second.try_emplace(to_lower(def->name), def.get());
        }
        if (auto it = entry->second.find(lower_name); it != entry->second.end()) return it->second;
    }
    return nullptr;
}

std::vector<std::string> Elaborator::visible_subckt_names() const {
    std::vector<std::string> names;
    for (const netlist::Scope* scope : frame_->definitions)
        for (const auto& def : scope->subckts) names.push_back(to_lower(def->name));
    return names;
}

std::optional<Unknown> Elaborator::find_node_here(const std::string& lower_name) const {
    if (Circuit::is_ground_name(lower_name)) return ground;
    if (auto port = frame_->ports.find(lower_name); port != frame_->ports.end()) return port->second;
    return circuit_->find_node(frame_->prefix + lower_name);
}

Unknown Elaborator::node(const netlist::Value& written) {
    std::string name = to_lower(written.text);
    if (Circuit::is_ground_name(name)) return ground;
    if (!frame_->ports.empty()) {
        auto port = frame_->ports.find(name);
        if (port != frame_->ports.end()) return port->second;
    }
    const Unknown u = circuit_->node(frame_->prefix.empty() ? name : frame_->prefix + name);
    auto& where = circuit_->notes.node_written;
    if (where.size() <= static_cast<std::size_t>(u)) where.resize(static_cast<std::size_t>(u) + 1);
    if (!where[static_cast<std::size_t>(u)].valid()) where[static_cast<std::size_t>(u)] = written.loc;
    return u;
}

std::optional<double> Elaborator::evaluate(const netlist::Value& written, bool spice_suffixes, std::string_view si_unit) {
    globals_.record_reads();
    auto value = evaluate_value(written, *frame_->params, diags_, spice_suffixes, si_unit);
    last_origins_ = globals_.take_reads();
    return value;
}

std::string Elaborator::file_path(const netlist::Value& written) {
    std::filesystem::path path = written.text;
    if (path.is_relative() && options_.sources != nullptr)
        path = std::filesystem::path(options_.sources->path(written.loc.file)).parent_path() / path;
    circuit_->data_files.push_back(path.string());
    return path.string();
}

std::string Elaborator::qualified(std::string_view local_name) const { return frame_->prefix + to_lower(local_name); }

}  // namespace gravelsim
