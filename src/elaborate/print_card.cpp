// .print tran: the CSV columns, each bound to a probe on the flat circuit.
#include <algorithm>

#include <fmt/format.h>

#include "column_quantity.hpp"
#include "elaborator_impl.hpp"
#include "gravelsim/expr/forwarding_binder.hpp"
#include "gravelsim/util/suggest.hpp"
#include "value_eval.hpp"

namespace gravelsim {
namespace {

// Probe functions usable in .print and inside named expressions.
class ProbeFactory {
public:
    ProbeFactory(Circuit& circuit, Diagnostics& diags) : circuit_(circuit), diags_(diags) {}

    static bool is_probe_name(std::string_view lower) {
        // w() is Xyce's name for p(), an element's power.
        return lower == "v" || lower == "i" || lower == "x" || lower == "a" || lower == "p" || lower == "w" ||
               lower == "e" || lower == "contact" || lower == "airtime";
    }
    static std::vector<std::string> probe_names() { return {"v", "i", "x", "a", "p", "e", "contact", "airtime"}; }

    // `args` are node or element names as written.
    ProbePtr make(const std::string& function, SourceLoc loc, const std::vector<std::pair<std::string, SourceLoc>>& args) {
        if (function == "v" || function == "x" || function == "a") {
            if (args.empty() || args.size() > 2) {
                diags_.error(loc, fmt::format("{}() takes one node, or two for a difference: {}(a) or {}(a,b)", function,
                                              function, function));
                return nullptr;
            }
            auto a = find_node(args[0]);
            auto b = args.size() == 2 ? find_node(args[1]) : std::optional<Unknown>(ground);
            if (!a || !b) return nullptr;
            if (function == "v") return std::make_unique<VoltageProbe>(*a, *b);
            if (function == "a") return std::make_unique<RateProbe>(*a, *b);
            return integral_of(std::make_unique<VoltageProbe>(*a, *b));
        }
        if (args.size() != 1) {
            diags_.error(loc, fmt::format("{}() takes one element name: {}(name)", function, function));
            return nullptr;
        }
        std::string name = hierarchical(to_lower(args[0].first));
        const Element* e = circuit_.find_element(name);
        if (e == nullptr) {
            diags_.error(args[0].second, fmt::format("unknown element '{}' in {}(){}", args[0].first, function,
                                                     did_you_mean(name, circuit_.element_names())));
            return nullptr;
        }
        if (function == "contact" || function == "airtime") return contact_probe(function, args[0], *e);
        if (!e->has_through_current()) {
            diags_.error(args[0].second, fmt::format("{} '{}' carries no single through force; probe its nodes "
                                                     "instead (v(), x(), a())",
                                                     e->kind(), e->name()));
            return nullptr;
        }
        if (function == "i") return std::make_unique<CurrentProbe>(*e);
        if (function == "p" || function == "w") return std::make_unique<PowerProbe>(*e);
        return integral_of(std::make_unique<PowerProbe>(*e));
    }

private:
    // Xyce writes x1:r1 for the flattened x1.r1.
    static std::string hierarchical(std::string name) {
        std::replace(name.begin(), name.end(), ':', '.');
        return name;
    }

    std::optional<Unknown> find_node(const std::pair<std::string, SourceLoc>& written) {
        std::string name = hierarchical(to_lower(written.first));
        auto node = circuit_.find_node(name);
        if (!node) {
            diags_.error(written.second, fmt::format("unknown node '{}'{}", written.first,
                                                     did_you_mean(name, circuit_.node_names())));
        } else {
            circuit_.notes.probed_nodes.push_back(*node);
        }
        return node;
    }

    // contact(NAME): 1 while a tyre or stop is closed (compression delta > 0),
    // else 0; airtime(NAME): the seconds it has been open since t = 0,
    // integrated by IDAS between the located touch-downs and lift-offs.
    ProbePtr contact_probe(const std::string& function, const std::pair<std::string, SourceLoc>& written,
                           const Element& e) {
        const std::string label = "delta(" + e.name() + ")";
        std::optional<Unknown> delta;
        for (std::size_t u = 0; u < circuit_.unknown_count(); ++u)
            if (circuit_.unknown_name(static_cast<Unknown>(u)) == label) delta = static_cast<Unknown>(u);
        if (!delta) {
            diags_.error(written.second, fmt::format("{}() reads a tyre or a stop; '{}' is a {}", function, e.name(),
                                                     e.kind()));
            return nullptr;
        }
        if (function == "contact") return std::make_unique<ContactProbe>(*delta, false);
        return integral_of(std::make_unique<ContactProbe>(*delta, true));
    }

    ProbePtr integral_of(ProbePtr integrand) {
        circuit_.integrands.push_back(std::move(integrand));
        return std::make_unique<IntegralProbe>(circuit_.integrands.size() - 1);
    }

    Circuit& circuit_;
    Diagnostics& diags_;
};

// Xyce's wildcards: v(*), v(b*), i(x1*), with * any run of characters and ?
// one character, matched against the flattened lower-case names.
bool glob_match(std::string_view pattern, std::string_view name) {
    if (pattern.empty()) return name.empty();
    if (pattern[0] == '*')
        return glob_match(pattern.substr(1), name) || (!name.empty() && glob_match(pattern, name.substr(1)));
    return !name.empty() && (pattern[0] == '?' || pattern[0] == name[0]) && glob_match(pattern.substr(1), name.substr(1));
}

bool is_wildcard(const netlist::Item& item) {
    return item.kind == netlist::Item::Kind::call && item.args.size() == 1 &&
           item.args[0].text.find_first_of("*?") != std::string::npos;
}

// The names a wildcard of a node probe (v, vm, x, ...) or of an element probe
// (i, p, im, ...) matches, in the circuit's order.
std::vector<std::string> wildcard_names(const Circuit& circuit, const netlist::Item& item) {
    std::string pattern = to_lower(item.args[0].text);
    std::replace(pattern.begin(), pattern.end(), ':', '.');
    std::vector<std::string> names;
    // v, x, a (and their AC parts vm, xm, am, ...) read nodes; i, p, w, e elements.
    const char kind = static_cast<char>(std::tolower(static_cast<unsigned char>(item.name[0])));
    if (kind == 'v' || kind == 'x' || kind == 'a') {
        for (std::size_t u = 0; u < circuit.unknown_count(); ++u) {
            const auto unknown = static_cast<Unknown>(u);
            if (!circuit.is_node(unknown)) continue;
            const std::string& label = circuit.unknown_name(unknown);  // v(name)
            std::string name = label.substr(2, label.size() - 3);
            if (glob_match(pattern, name)) names.push_back(std::move(name));
        }
    } else {
        for (const auto& e : circuit.elements())
            if (e->has_through_current() && glob_match(pattern, e->name())) names.push_back(e->name());
    }
    return names;
}

void warn_empty_wildcard(const netlist::Item& item, Diagnostics& diags) {
    diags.warning(item.loc, fmt::format("{}({}) matches nothing; no column written", to_lower(item.name),
                                        item.args[0].text));
}

// Binds v(...) and i(...) inside a named expression to sub-probes.
class ExpressionBinder final : public expr::ForwardingBinder {
public:
    ExpressionBinder(const ParamScope& params, ProbeFactory& factory) : ForwardingBinder(params), factory_(factory) {}
    bool is_probe(std::string_view name) const override { return ProbeFactory::is_probe_name(to_lower(name)); }
    std::optional<std::size_t> bind_probe(const expr::Node& call, Diagnostics&) override {
        std::vector<std::pair<std::string, SourceLoc>> args;
        for (const auto& child : call.children) args.emplace_back(child->raw.empty() ? child->text : child->raw, child->loc);
        ProbePtr probe = factory_.make(to_lower(call.text), call.loc, args);
        if (!probe) return std::nullopt;
        inputs_.push_back(std::move(probe));
        return inputs_.size() - 1;
    }
    std::vector<ProbePtr> take_inputs() { return std::move(inputs_); }

private:
    ProbeFactory& factory_;
    std::vector<ProbePtr> inputs_;
};

std::string call_header(const netlist::Item& item) {
    std::string header = to_lower(item.name) + "(";
    for (std::size_t i = 0; i < item.args.size(); ++i) {
        if (i > 0) header += ',';
        header += to_lower(item.args[i].text);
    }
    return header + ")";
}

}  // namespace

void Elaborator::read_print(const netlist::DotCard& card) {
    if (!card.items.empty() && card.items[0].kind == netlist::Item::Kind::value && iequals(card.items[0].value.text, "ac")) {
        read_print_ac(card);
        return;
    }
    if (!card.items.empty() && card.items[0].kind == netlist::Item::Kind::value && iequals(card.items[0].value.text, "psd")) {
        read_print_psd(card);
        return;
    }
    const bool dc = !card.items.empty() && card.items[0].kind == netlist::Item::Kind::value &&
                    iequals(card.items[0].value.text, "dc");
    if (!dc && (card.items.empty() || card.items[0].kind != netlist::Item::Kind::value ||
                !iequals(card.items[0].value.text, "tran"))) {
        diags_.warning(card.loc, "only '.print tran ...', '.print dc ...', '.print ac ...' and '.print psd ...' are used "
                       "by gravelsim; this .print is ignored");
        return;
    }
    // .print dc takes the same probes, read at each point of the sweep.
    std::vector<OutputColumn>& outputs = dc ? circuit_->dc_outputs : circuit_->outputs;
    ProbeFactory factory(*circuit_, diags_);
    for (std::size_t k = 1; k < card.items.size(); ++k) {
        const auto& item = card.items[k];
        if (item.kind == netlist::Item::Kind::call && iequals(item.name, "par") && item.args.size() == 1) {
            // ngspice's par('expression'): a column of that expression, headed by it.
            if (ProbePtr probe = read_tran_expression(item.args[0])) {
                expr::NodePtr tree = expr::parse(item.args[0].text, item.args[0].loc, diags_);
                outputs.push_back({to_lower(item.args[0].text), std::move(probe), item.loc,
                                   tree ? expression_quantity(*circuit_, *tree) : Quantity::unknown});
            }
            continue;
        }
        if (is_wildcard(item)) {
            const std::vector<std::string> names = wildcard_names(*circuit_, item);
            if (names.empty()) warn_empty_wildcard(item, diags_);
            const std::string function = to_lower(item.name);
            for (const auto& name : names)
                if (auto probe = factory.make(function, item.name_loc, {{name, item.args[0].loc}}))
                    outputs.push_back({function + "(" + name + ")", std::move(probe), item.loc,
                                       call_quantity(*circuit_, function, name)});
            continue;
        }
        if (item.kind == netlist::Item::Kind::call) {
            std::string function = to_lower(item.name);
            if (!ProbeFactory::is_probe_name(function)) {
                diags_.error(item.name_loc, fmt::format("unknown probe '{}()'{}; probes are v() i() x() a() p() e() contact() airtime()",
                                                        item.name, did_you_mean(function, ProbeFactory::probe_names())));
                continue;
            }
            std::vector<std::pair<std::string, SourceLoc>> args;
            for (const auto& a : item.args) args.emplace_back(a.text, a.loc);
            if (auto probe = factory.make(function, item.name_loc, args))
                outputs.push_back({call_header(item), std::move(probe), item.loc,
                                   call_quantity(*circuit_, function, args.empty() ? "" : args[0].first)});
            continue;
        }
        if (skip_xyce_print_option(item)) continue;
        if (item.kind == netlist::Item::Kind::value && !item.value.braced && iequals(item.value.text, "all")) {
            circuit_->add_every_signal_column(outputs);
            for (std::size_t u = 0; u < circuit_->unknown_count(); ++u)
                if (circuit_->is_node(static_cast<Unknown>(u))) circuit_->notes.probed_nodes.push_back(static_cast<Unknown>(u));
            continue;
        }
        // name={expression} or a bare {expression}.
        const netlist::Value& text = item.value;
        std::string header = item.kind == netlist::Item::Kind::assignment ? to_lower(item.name) : to_lower(text.text);
        if (skip_xyce_device_parameter(item)) continue;
        if (item.kind == netlist::Item::Kind::value && !text.braced) {
            diags_.error(item.loc, fmt::format("'{}' is not a probe; write v(node), i(element), x(node), a(node), "
                                               "p(element), e(element) or name={{expression}}",
                                               text.text));
            continue;
        }
        expr::NodePtr tree = expr::parse(text.text, text.loc, diags_);
        if (!tree) continue;
        ExpressionBinder binder(globals_, factory);
        auto program = expr::compile(*tree, binder, diags_);
        if (!program) continue;
        outputs.push_back({header, std::make_unique<ExpressionProbe>(std::move(*program), binder.take_inputs()),
                           item.loc, expression_quantity(*circuit_, *tree)});
    }
}

// Xyce's output options: gravelsim always writes CSV, to -o FILE or standard
// output. Warned about and consumed; false for every other item.
bool Elaborator::skip_xyce_print_option(const netlist::Item& item) {
    if (item.kind != netlist::Item::Kind::assignment || item.value.braced) return false;
    if (!(iequals(item.name, "format") || iequals(item.name, "file") || iequals(item.name, "delimiter") ||
          iequals(item.name, "precision") || iequals(item.name, "width")))
        return false;
    diags_.warning(item.name_loc, fmt::format("Xyce's .print option {}={} is ignored: gravelsim writes CSV, "
                                              "to the file given with -o (or to standard output)",
                                              to_lower(item.name), item.value.text));
    return true;
}

// Xyce's device-parameter columns (R1:R): warned about and consumed.
bool Elaborator::skip_xyce_device_parameter(const netlist::Item& item) {
    if (item.kind != netlist::Item::Kind::value || item.value.braced ||
        item.value.text.find(':') == std::string::npos)
        return false;
    diags_.warning(item.loc, fmt::format("'{}' (Xyce's output of a device parameter) is not written by gravelsim; "
                                         "column skipped",
                                         item.value.text));
    return true;
}

// .print ac: ngspice's vm vp vdb vr vi (node voltages) and im ip idb ir ii
// (element currents), plus the mechanical xm xp xdb (displacement V/jw) and
// am ap adb (acceleration jwV).
void Elaborator::read_print_ac(const netlist::DotCard& card) {
    for (std::size_t k = 1; k < card.items.size(); ++k) {
        const auto& item = card.items[k];
        if (skip_xyce_print_option(item)) continue;
        if (item.kind == netlist::Item::Kind::value && item.value.braced) {
            diags_.warning(item.loc, fmt::format("the expression column {{{}}} of .print ac is not written: gravelsim's "
                                                 ".print ac takes probes (vm(), vp(), vdb(), vr(), vi(), im(), ...)",
                                                 item.value.text));
            continue;
        }
        if (skip_xyce_device_parameter(item)) continue;
        if (item.kind != netlist::Item::Kind::call) {
            diags_.error(item.loc, "expected an AC probe such as vm(node), vp(node), vdb(a,b), im(element), xm(node)");
            continue;
        }
        if (is_wildcard(item)) {
            const std::vector<std::string> names = wildcard_names(*circuit_, item);
            if (names.empty()) warn_empty_wildcard(item, diags_);
            for (const auto& name : names) {
                const netlist::Value arg{name, item.args[0].loc, false};
                if (AcProbePtr p = read_ac_signal(item.name, item.name_loc, item.loc, {arg}))
                    circuit_->ac_outputs.push_back({to_lower(item.name) + "(" + name + ")", std::move(p)});
            }
            continue;
        }
        if (AcProbePtr p = read_ac_signal(item.name, item.name_loc, item.loc, item.args))
            circuit_->ac_outputs.push_back({call_header(item), std::move(p)});
    }
}

AcProbePtr Elaborator::read_ac_signal(const std::string& written_function, SourceLoc name_loc, SourceLoc loc,
                                      const std::vector<netlist::Value>& args) {
    struct Probe {
        const char* name;
        AcQuantity quantity;
        AcPart part;
    };
    static const Probe probes[] = {
        {"vm", AcQuantity::voltage, AcPart::magnitude},      {"vp", AcQuantity::voltage, AcPart::phase},
        {"vdb", AcQuantity::voltage, AcPart::decibel},       {"vr", AcQuantity::voltage, AcPart::real},
        {"vi", AcQuantity::voltage, AcPart::imaginary},      {"im", AcQuantity::current, AcPart::magnitude},
        {"ip", AcQuantity::current, AcPart::phase},          {"idb", AcQuantity::current, AcPart::decibel},
        {"ir", AcQuantity::current, AcPart::real},           {"ii", AcQuantity::current, AcPart::imaginary},
        {"xm", AcQuantity::displacement, AcPart::magnitude}, {"xp", AcQuantity::displacement, AcPart::phase},
        {"xdb", AcQuantity::displacement, AcPart::decibel},  {"am", AcQuantity::acceleration, AcPart::magnitude},
        {"ap", AcQuantity::acceleration, AcPart::phase},     {"adb", AcQuantity::acceleration, AcPart::decibel},
    };
    std::vector<std::string> names;
    for (const auto& p : probes) names.emplace_back(p.name);
    std::string function = to_lower(written_function);
    // A bare v() or i() in .print ac means its magnitude.
    std::string lookup = function == "v" ? "vm" : function == "i" ? "im" : function;
    const Probe* probe = nullptr;
    for (const auto& p : probes)
        if (lookup == p.name) probe = &p;
    if (probe == nullptr) {
        diags_.error(name_loc, fmt::format("unknown AC probe '{}()'{}", written_function, did_you_mean(function, names)));
        return nullptr;
    }
    if (probe->quantity == AcQuantity::current) {
        if (args.size() != 1) {
            diags_.error(loc, fmt::format("{}() takes one element name", function));
            return nullptr;
        }
        std::string element = to_lower(args[0].text);
        const Element* e = circuit_->find_element(element);
        if (e == nullptr) {
            diags_.error(args[0].loc, fmt::format("unknown element '{}'{}", args[0].text,
                                                  did_you_mean(element, circuit_->element_names())));
            return nullptr;
        }
        AcProbePtr p = make_current_ac_probe(*e, probe->part);
        if (!p) {
            diags_.error(args[0].loc, fmt::format("{}() of {} '{}' is not available; probe a node voltage instead",
                                                  function, e->kind(), e->name()));
        }
        return p;
    }
    if (args.empty() || args.size() > 2) {
        diags_.error(loc, fmt::format("{}() takes one node, or two for a difference", function));
        return nullptr;
    }
    std::optional<Unknown> nodes[2] = {std::nullopt, ground};
    bool ok = true;
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string name = to_lower(args[i].text);
        nodes[i] = circuit_->find_node(name);
        if (!nodes[i]) {
            diags_.error(args[i].loc, fmt::format("unknown node '{}'{}", args[i].text,
                                                  did_you_mean(name, circuit_->node_names())));
            ok = false;
        } else {
            circuit_->notes.probed_nodes.push_back(*nodes[i]);
        }
    }
    if (!ok) return nullptr;
    return make_node_ac_probe(probe->quantity, probe->part, *nodes[0], *nodes[1]);
}

ProbePtr Elaborator::read_tran_signal(const std::string& function, SourceLoc name_loc,
                                      const std::vector<netlist::Value>& args) {
    std::string lower = to_lower(function);
    if (!ProbeFactory::is_probe_name(lower)) {
        diags_.error(name_loc, fmt::format("unknown probe '{}()'{}; probes are v() i() x() a() p() e() contact() airtime()", function,
                                           did_you_mean(lower, ProbeFactory::probe_names())));
        return nullptr;
    }
    ProbeFactory factory(*circuit_, diags_);
    std::vector<std::pair<std::string, SourceLoc>> written;
    for (const auto& a : args) written.emplace_back(a.text, a.loc);
    return factory.make(lower, name_loc, written);
}

ProbePtr Elaborator::read_tran_expression(const netlist::Value& text) {
    expr::NodePtr tree = expr::parse(text.text, text.loc, diags_);
    if (!tree) return nullptr;
    ProbeFactory factory(*circuit_, diags_);
    ExpressionBinder binder(globals_, factory);
    auto program = expr::compile(*tree, binder, diags_);
    if (!program) return nullptr;
    return std::make_unique<ExpressionProbe>(std::move(*program), binder.take_inputs());
}

}  // namespace gravelsim
