// R, C and L: the two-terminal passive elements (negative values allowed:
// the mutual mass of a rigid body is a negative capacitor).
#include <cmath>

#include <fmt/format.h>

#include "builders.hpp"
#include "passive_value.hpp"

namespace gravelsim::elements {
namespace {

// Stored as a conductance so a damper of b = 0 (no damping) is exact.
class Resistor final : public Element {
public:
    Resistor(std::string name, SourceLoc loc, Unknown a, Unknown b, double g, const char* kind)
        : Element(std::move(name), loc), a_(a), b_(b), g_(g), kind_(kind) {}
    const char* kind() const override { return kind_; }
    void stamp(Stamper& s) const override { s.conductance(a_, b_, g_); }
    void describe_topology(TopologyGraph& g) const override { g.dc_path(a_, b_, *this); }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        return g_ * (s.value(a_) - s.value(b_));
    }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{a_, g_}, {b_, -g_}}}; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }

private:
    Unknown a_, b_;
    double g_;
    const char* kind_;
};

class Capacitor final : public Element {
public:
    Capacitor(std::string name, SourceLoc loc, Unknown a, Unknown b, double c, std::optional<double> ic,
              const char* kind)
        : Element(std::move(name), loc), a_(a), b_(b), c_(c), ic_(ic), kind_(kind) {}
    const char* kind() const override { return kind_; }
    void stamp(Stamper& s) const override { s.capacitance(a_, b_, c_); }
    void describe_topology(TopologyGraph& g) const override { g.capacitive(a_, b_, *this); }
    void add_initial_charge(std::span<const double> x0, std::span<double> charge) const override {
        if (!ic_) return;
        auto at = [&](Unknown u) { return u == ground ? 0.0 : x0[static_cast<std::size_t>(u)]; };
        const double dq = c_ * (*ic_ - (at(a_) - at(b_)));
        if (a_ != ground) charge[static_cast<std::size_t>(a_)] += dq;
        if (b_ != ground) charge[static_cast<std::size_t>(b_)] -= dq;
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        return c_ * (s.rate(a_) - s.rate(b_));
    }
    bool current_needs_rates() const override { return true; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }

private:
    Unknown a_, b_;
    double c_;
    std::optional<double> ic_;
    const char* kind_;
};

// Branch equation v(a) - v(b) - L di/dt = 0 with the current as an unknown,
// so i(L) is exact and a DC operating point sees the inductor as a short.
class Inductor final : public Element {
public:
    Inductor(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown k, double l, std::optional<double> ic,
             const char* kind)
        : Element(std::move(name), loc), a_(a), b_(b), k_(k), l_(l), ic_(ic), kind_(kind) {}
    const char* kind() const override { return kind_; }
    void stamp(Stamper& s) const override {
        s.branch_incidence(k_, a_, b_);
        s.add_c(k_, k_, -l_);
    }
    void describe_topology(TopologyGraph& g) const override { g.inductive(a_, b_, *this); }
    // The branch row's C entry is -L: its flux row is -L i.
    void add_initial_charge(std::span<const double> x0, std::span<double> charge) const override {
        if (ic_) charge[static_cast<std::size_t>(k_)] -= l_ * (*ic_ - x0[static_cast<std::size_t>(k_)]);
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override { return s.value(k_); }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{k_, 1.0}}}; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }
    std::optional<Unknown> branch() const override { return k_; }

private:
    Unknown a_, b_, k_;
    double l_;
    std::optional<double> ic_;
    const char* kind_;
};

bool check_nonzero(CardReader& reader, double value, std::string_view quantity) {
    if (value != 0.0) return true;
    // The value may come from an instance parameter: name the instance path.
    reader.error(reader.loc(),
                 fmt::format("{}: {} must not be zero", reader.context().qualified(reader.name()), quantity));
    return false;
}

}  // namespace

std::unique_ptr<Element> make_conductance(std::string name, SourceLoc loc, Unknown a, Unknown b, double g,
                                          const char* kind) {
    return std::make_unique<Resistor>(std::move(name), loc, a, b, g, kind);
}

std::unique_ptr<Element> make_capacitor(std::string name, SourceLoc loc, Unknown a, Unknown b, double c,
                                        std::optional<double> ic, const char* kind) {
    return std::make_unique<Capacitor>(std::move(name), loc, a, b, c, ic, kind);
}

std::unique_ptr<Element> make_inductor(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown branch,
                                       double l, std::optional<double> ic, const char* kind) {
    return std::make_unique<Inductor>(std::move(name), loc, a, b, branch, l, ic, kind);
}

std::unique_ptr<Element> build_resistor(CardReader& reader) {
    auto t = read_two_terminal(reader, PassiveKind::resistor);
    if (const netlist::Item* ac = reader.find_option("ac")) {
        reader.error(ac->name_loc, fmt::format("{}: ac= (a resistance for .ac alone) is not supported; the .ac "
                                               "analysis uses the resistance itself",
                                               reader.context().qualified(reader.name())));
        reader.option_text("ac");
        return nullptr;
    }
    bool clean = reader.finish(passive_options(PassiveKind::resistor));
    if (!t || !clean || !check_nonzero(reader, t->value, "resistance")) return nullptr;
    if (!std::isfinite(1.0 / t->value)) {
        reader.error(reader.loc(), fmt::format("{}: resistance {} is too small: its conductance overflows",
                                               reader.context().qualified(reader.name()), t->value));
        return nullptr;
    }
    return make_conductance(reader.context().qualified(reader.name()), reader.loc(), t->a, t->b, 1.0 / t->value,
                            "resistor");
}

std::unique_ptr<Element> build_capacitor(CardReader& reader) {
    auto t = read_two_terminal(reader, PassiveKind::capacitor);
    auto ic = reader.option("ic");
    std::vector<std::string> known = passive_options(PassiveKind::capacitor);
    known.emplace_back("ic");
    bool clean = reader.finish(known);
    if (!t || !clean || !check_nonzero(reader, t->value, "capacitance")) return nullptr;
    return make_capacitor(reader.context().qualified(reader.name()), reader.loc(), t->a, t->b, t->value, ic, "capacitor");
}

std::unique_ptr<Element> build_inductor(CardReader& reader) {
    auto t = read_two_terminal(reader, PassiveKind::inductor);
    auto ic = reader.option("ic");
    std::vector<std::string> known = passive_options(PassiveKind::inductor);
    known.emplace_back("ic");
    bool clean = reader.finish(known);
    if (!t || !clean || !check_nonzero(reader, t->value, "inductance")) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown k = reader.context().circuit().add_branch("i(" + name + ")");
    return make_inductor(std::move(name), reader.loc(), t->a, t->b, k, t->value, ic, "inductor");
}

}  // namespace gravelsim::elements
