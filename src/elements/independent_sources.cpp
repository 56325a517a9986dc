// V and I sources: a time function in SPICE's conventions.
#include "builders.hpp"
#include "source_spec.hpp"

namespace gravelsim::elements {
namespace {

// The part as reported: pointing at the road the source keeps.
MechanicalPart with_road(const SourcePart& source) {
    MechanicalPart part = source.part;
    part.road = source.road ? &*source.road : nullptr;
    return part;
}

// Branch row v(a) - v(b) = V(t); the branch current flows from a through the
// source to b, which is what ngspice reports as i(V).
class VoltageSource final : public Element, private FrequencyTerms {
public:
    VoltageSource(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown k, SourceSpec spec, const char* kind,
                  std::optional<SourcePart> part)
        : Element(std::move(name), loc), a_(a), b_(b), k_(k), spec_(std::move(spec)), kind_(kind),
          part_(std::move(part)) {}
    const char* kind() const override { return kind_; }
    void stamp(Stamper& s) const override { s.branch_incidence(k_, a_, b_); }
    bool has_sources() const override { return true; }
    bool sources_piecewise_linear() const override { return spec_.transient->piecewise_linear(); }
    void add_sources(const SourceContext& ctx, SourceVector& b) const override {
        if (ctx.operating_point && spec_.drives_displacement) return;
        b.add(k_, spec_.transient->nth_derivative(ctx.t, ctx.derivative));
    }
    const Waveform* source_waveform() const override { return spec_.transient.get(); }
    void add_source_weights(SourceVector& b) const override { b.add(k_, 1.0); }
    void add_breakpoints(double t0, double t1, std::vector<double>& out) const override {
        auto bp = spec_.transient->breakpoints(t0, t1);
        out.insert(out.end(), bp.begin(), bp.end());
    }
    double highest_frequency() const override { return spec_.transient->highest_frequency(); }
    const FrequencyTerms* frequency_terms() const override { return this; }
    void add_ac_sources(double omega, std::span<Complex> b) const override {
        b[static_cast<std::size_t>(k_)] += spec_.ac_phasor(omega);
    }
    void describe_topology(TopologyGraph& g) const override {
        g.dc_path(a_, b_, *this);
        g.voltage_constraint(a_, b_, *this);
        g.source(a_, b_, *this);
        if (part_) g.mechanical(with_road(*part_), *this);
    }
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override { return s.value(k_); }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{{k_, 1.0}}}; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }
    std::optional<Unknown> branch() const override { return k_; }

private:
    Unknown a_, b_, k_;
    SourceSpec spec_;
    const char* kind_;
    std::optional<SourcePart> part_;
};

class CurrentSource final : public Element, private FrequencyTerms {
public:
    CurrentSource(std::string name, SourceLoc loc, Unknown a, Unknown b, SourceSpec spec, const char* kind,
                  std::optional<SourcePart> part)
        : Element(std::move(name), loc), a_(a), b_(b), spec_(std::move(spec)), kind_(kind), part_(std::move(part)) {}
    const char* kind() const override { return kind_; }
    void stamp(Stamper&) const override {}
    bool has_sources() const override { return true; }
    bool sources_piecewise_linear() const override { return spec_.transient->piecewise_linear(); }
    void add_sources(const SourceContext& ctx, SourceVector& b) const override {
        b.current(a_, b_, spec_.transient->nth_derivative(ctx.t, ctx.derivative));
    }
    const Waveform* source_waveform() const override { return spec_.transient.get(); }
    void add_source_weights(SourceVector& b) const override { b.current(a_, b_, 1.0); }
    void add_breakpoints(double t0, double t1, std::vector<double>& out) const override {
        auto bp = spec_.transient->breakpoints(t0, t1);
        out.insert(out.end(), bp.begin(), bp.end());
    }
    double highest_frequency() const override { return spec_.transient->highest_frequency(); }
    const FrequencyTerms* frequency_terms() const override { return this; }
    void add_ac_sources(double omega, std::span<Complex> b) const override {
        const Complex p = spec_.ac_phasor(omega);
        if (a_ != ground) b[static_cast<std::size_t>(a_)] -= p;
        if (b_ != ground) b[static_cast<std::size_t>(b_)] += p;
    }
    Complex ac_source_current(double omega) const override { return spec_.ac_phasor(omega); }
    void describe_topology(TopologyGraph& g) const override {
        g.touches(a_, *this);
        g.touches(b_, *this);
        g.source(a_, b_, *this);
        if (part_) g.mechanical(with_road(*part_), *this);
    }
    // At the context's derivative order, so that a delay line sensing this
    // source can differentiate its own output exactly.
    std::optional<double> current(const SolutionView&, const SourceContext& ctx) const override {
        // At a .dc point the sweep's value, a constant there.
        for (const SweptSource& s : ctx.swept)
            if (s.source == this) return ctx.derivative == 0 ? s.value : 0.0;
        return spec_.transient->nth_derivative(ctx.t, ctx.derivative);
    }
    std::optional<LinearSignal> linear_current() const override { return LinearSignal{{}, this, 1.0}; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }

private:
    Unknown a_, b_;
    SourceSpec spec_;
    const char* kind_;
    std::optional<SourcePart> part_;
};

}  // namespace

std::unique_ptr<Element> make_voltage_source(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown branch,
                                             SourceSpec spec, const char* kind, std::optional<SourcePart> part) {
    return std::make_unique<VoltageSource>(std::move(name), loc, a, b, branch, std::move(spec), kind, std::move(part));
}

std::unique_ptr<Element> make_current_source(std::string name, SourceLoc loc, Unknown a, Unknown b, SourceSpec spec,
                                             const char* kind, std::optional<SourcePart> part) {
    return std::make_unique<CurrentSource>(std::move(name), loc, a, b, std::move(spec), kind, std::move(part));
}

std::unique_ptr<Element> build_voltage_source(CardReader& reader) {
    auto a = reader.next_node("positive node");
    auto b = reader.next_node("negative node");
    auto spec = read_source_spec(reader);
    bool clean = reader.finish();
    if (!a || !b || !spec || !clean) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown k = reader.context().circuit().add_branch("i(" + name + ")");
    return make_voltage_source(std::move(name), reader.loc(), *a, *b, k, std::move(*spec), "voltage source");
}

std::unique_ptr<Element> build_current_source(CardReader& reader) {
    auto a = reader.next_node("positive node");
    auto b = reader.next_node("negative node");
    auto spec = read_source_spec(reader);
    bool clean = reader.finish();
    if (!a || !b || !spec || !clean) return nullptr;
    return make_current_source(reader.context().qualified(reader.name()), reader.loc(), *a, *b, std::move(*spec),
                               "current source");
}

}  // namespace gravelsim::elements
