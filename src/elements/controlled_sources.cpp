// E, G, F and H: linear controlled sources.
#include <cctype>

#include <fmt/format.h>

#include "builders.hpp"
#include "controlling_branch.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

// E: v(a) - v(b) = gain * (v(c) - v(d)), with its own branch current.
class Vcvs final : public Element {
public:
    Vcvs(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown c, Unknown d, Unknown k, double gain)
        : Element(std::move(name), loc), a_(a), b_(b), c_(c), d_(d), k_(k), gain_(gain) {}
    const char* kind() const override { return "voltage-controlled voltage source"; }
    void stamp(Stamper& s) const override {
        s.branch_incidence(k_, a_, b_);
        s.add_g(k_, c_, -gain_);
        s.add_g(k_, d_, gain_);
    }
    void describe_topology(TopologyGraph& g) const override {
        g.dc_path(a_, b_, *this);
        g.voltage_constraint(a_, b_, *this);
        g.senses(c_, *this);
        g.senses(d_, *this);
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override { return s.value(k_); }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{k_, 1.0}}}; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }
    std::optional<Unknown> branch() const override { return k_; }

private:
    Unknown a_, b_, c_, d_, k_;
    double gain_;
};

// G: a current gm * (v(c) - v(d)) from a through the source to b.
class Vccs final : public Element {
public:
    Vccs(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown c, Unknown d, double gm,
         const char* kind = "voltage-controlled current source")
        : Element(std::move(name), loc), a_(a), b_(b), c_(c), d_(d), gm_(gm), kind_(kind) {}
    const char* kind() const override { return kind_; }
    void stamp(Stamper& s) const override {
        s.add_g(a_, c_, gm_);
        s.add_g(a_, d_, -gm_);
        s.add_g(b_, c_, -gm_);
        s.add_g(b_, d_, gm_);
    }
    void describe_topology(TopologyGraph& g) const override {
        g.touches(a_, *this);
        g.touches(b_, *this);
        g.senses(c_, *this);
        g.senses(d_, *this);
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        return gm_ * (s.value(c_) - s.value(d_));
    }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{c_, gm_}, {d_, -gm_}}}; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }

private:
    Unknown a_, b_, c_, d_;
    double gm_;
    const char* kind_;
};

// F and H are controlled by the branch current of a named element, found
// after all elements exist (it may be defined further down the netlist).
class CurrentControlled : public Element {
public:
    CurrentControlled(std::string name, SourceLoc loc, Unknown a, Unknown b, std::string controller,
                      SourceLoc controller_loc, double gain)
        : Element(std::move(name), loc), a_(a), b_(b), controller_(std::move(controller)),
          controller_loc_(controller_loc), gain_(gain) {}
    void resolve(const Circuit& circuit, Diagnostics& diags) override {
        if (auto branch = controlling_branch(circuit, diags, name(), controller_, controller_loc_)) control_ = *branch;
    }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }

protected:
    Unknown a_, b_;
    Unknown control_ = ground;
    std::string controller_;
    SourceLoc controller_loc_;
    double gain_;
};

class Cccs final : public CurrentControlled {
public:
    using CurrentControlled::CurrentControlled;
    const char* kind() const override { return "current-controlled current source"; }
    void stamp(Stamper& s) const override {
        s.add_g(a_, control_, gain_);
        s.add_g(b_, control_, -gain_);
    }
    void describe_topology(TopologyGraph& g) const override {
        g.touches(a_, *this);
        g.touches(b_, *this);
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        return gain_ * s.value(control_);
    }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{control_, gain_}}}; }
};

class Ccvs final : public CurrentControlled {
public:
    Ccvs(std::string name, SourceLoc loc, Unknown a, Unknown b, std::string controller, SourceLoc controller_loc,
         double gain, Unknown k)
        : CurrentControlled(std::move(name), loc, a, b, std::move(controller), controller_loc, gain), k_(k) {}
    const char* kind() const override { return "current-controlled voltage source"; }
    void stamp(Stamper& s) const override {
        s.branch_incidence(k_, a_, b_);
        s.add_g(k_, control_, -gain_);
    }
    void describe_topology(TopologyGraph& g) const override {
        g.dc_path(a_, b_, *this);
        g.voltage_constraint(a_, b_, *this);
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override { return s.value(k_); }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{k_, 1.0}}}; }
    std::optional<Unknown> branch() const override { return k_; }

private:
    Unknown k_;
};

// ngspice's TABLE form stands where the controlling nodes or the controlling
// source would: said precisely, rather than as a node that is not one.
bool refuse_unsupported_form(CardReader& reader) {
    const netlist::Item* next = reader.peek();
    if (next == nullptr) return false;
    const bool call = next->kind == netlist::Item::Kind::call;
    const std::string& word = call ? next->name : next->value.text;
    if (!(iequals(word, "table") && (call || !next->value.braced))) return false;
    const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(reader.name()[0])));
    reader.error(call ? next->name_loc : next->loc,
                 fmt::format("{}: the TABLE form of {} is not supported; write the table as a B source with pwl(), "
                             "e.g. V={{pwl(v(a), 0, 0, 1, 2)}}",
                             reader.name(), letter));
    while (reader.next() != nullptr) {
    }
    return true;
}

struct FourTerminal {
    Unknown a, b, c, d;
    double gain;
};

std::optional<FourTerminal> read_voltage_controlled(CardReader& reader, std::string_view gain_name,
                                                   std::optional<Unknown> a, std::optional<Unknown> b) {
    if (refuse_unsupported_form(reader)) return std::nullopt;
    auto c = reader.next_node("positive controlling node");
    auto d = reader.next_node("negative controlling node");
    auto gain = reader.next_number(gain_name);
    if (!a || !b || !c || !d || !gain) return std::nullopt;
    return FourTerminal{*a, *b, *c, *d, *gain};
}

struct CurrentControl {
    Unknown a, b;
    std::string controller;
    SourceLoc controller_loc;
    double gain;
};

std::optional<CurrentControl> read_current_controlled(CardReader& reader, std::string_view gain_name,
                                                     std::optional<Unknown> a, std::optional<Unknown> b) {
    if (refuse_unsupported_form(reader)) return std::nullopt;
    const netlist::Value* controller = reader.next_value("controlling source name");
    auto gain = reader.next_number(gain_name);
    if (!a || !b || !controller || !gain) return std::nullopt;
    return CurrentControl{*a, *b, reader.context().qualified(controller->text), controller->loc, *gain};
}

// The output nodes; with ngspice's POLY(n) after them, the whole element.
struct Outputs {
    std::optional<Unknown> a, b;
    bool polynomial = false;
    std::unique_ptr<Element> element;
};

Outputs read_outputs(CardReader& reader) {
    Outputs out;
    out.a = reader.next_node("positive output node");
    out.b = reader.next_node("negative output node");
    if (has_polynomial_form(reader)) {
        out.polynomial = true;
        if (out.a && out.b) out.element = build_polynomial_source(reader, *out.a, *out.b);
    }
    return out;
}

// Inside an X instance with m= (BuildContext::multiplicity), the forms whose
// copies gravelsim does not build: refused with what to write instead.
bool refuse_multiplied_form(CardReader& reader, std::string_view form) {
    const double copies = reader.context().multiplicity();
    if (copies == 1.0) return false;
    reader.error(reader.loc(), fmt::format("{}: the {} form inside a subcircuit instance with m={:g} is not "
                                           "multiplied by gravelsim (ngspice 39 takes {:g} copies in parallel): "
                                           "write the law multiplied by {:g}, or drop m= from the instance",
                                           reader.context().qualified(reader.name()), form, copies, copies, copies));
    return true;
}

}  // namespace

std::unique_ptr<Element> build_vcvs(CardReader& reader) {
    if (has_value_expression(reader)) return build_value_source(reader, true);
    Outputs out = read_outputs(reader);
    if (out.polynomial) return std::move(out.element);
    if (has_table_form(reader)) return out.a && out.b ? build_table_source(reader, *out.a, *out.b, true) : nullptr;
    auto t = read_voltage_controlled(reader, "voltage gain", out.a, out.b);
    bool clean = reader.finish();
    if (!t || !clean) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown k = reader.context().circuit().add_branch("i(" + name + ")");
    return std::make_unique<Vcvs>(std::move(name), reader.loc(), t->a, t->b, t->c, t->d, k, t->gain);
}

std::unique_ptr<Element> build_vccs(CardReader& reader) {
    if (has_value_expression(reader))
        return refuse_multiplied_form(reader, "VALUE=") ? nullptr : build_value_source(reader, false);
    Outputs out = read_outputs(reader);
    if (out.polynomial) return refuse_multiplied_form(reader, "POLY") ? nullptr : std::move(out.element);
    if (has_table_form(reader)) {
        if (!out.a || !out.b || refuse_multiplied_form(reader, "TABLE")) return nullptr;
        return build_table_source(reader, *out.a, *out.b, false);
    }
    auto t = read_voltage_controlled(reader, "transconductance", out.a, out.b);
    // ngspice's m= (parallel copies) exists on G and F, not on E and H.
    auto m = reader.option("m");
    bool clean = reader.finish({"m"});
    if (!t || !clean) return nullptr;
    return std::make_unique<Vccs>(reader.context().qualified(reader.name()), reader.loc(), t->a, t->b, t->c, t->d,
                                  t->gain * m.value_or(1.0) * reader.context().multiplicity());
}

std::unique_ptr<Element> build_cccs(CardReader& reader) {
    Outputs out = read_outputs(reader);
    if (out.polynomial) return refuse_multiplied_form(reader, "POLY") ? nullptr : std::move(out.element);
    auto t = read_current_controlled(reader, "current gain", out.a, out.b);
    auto m = reader.option("m");
    bool clean = reader.finish({"m"});
    if (!t || !clean) return nullptr;
    return std::make_unique<Cccs>(reader.context().qualified(reader.name()), reader.loc(), t->a, t->b,
                                  std::move(t->controller), t->controller_loc,
                                  t->gain * m.value_or(1.0) * reader.context().multiplicity());
}

std::unique_ptr<Element> build_ccvs(CardReader& reader) {
    Outputs out = read_outputs(reader);
    if (out.polynomial) return std::move(out.element);
    auto t = read_current_controlled(reader, "transresistance", out.a, out.b);
    bool clean = reader.finish();
    if (!t || !clean) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown k = reader.context().circuit().add_branch("i(" + name + ")");
    return std::make_unique<Ccvs>(std::move(name), reader.loc(), t->a, t->b, std::move(t->controller),
                                  t->controller_loc, t->gain, k);
}

std::unique_ptr<Element> make_vccs(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown c, Unknown d,
                                   double gm, const char* kind) {
    return std::make_unique<Vccs>(std::move(name), loc, a, b, c, d, gm, kind);
}

}  // namespace gravelsim::elements
