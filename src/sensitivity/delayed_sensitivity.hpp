#pragma once
// Internal to the sensitivity network: what delay lines add to the
// sensitivity equations.
#include <string>
#include <unordered_map>
#include <vector>

#include "gravelsim/circuit/delayed_signals.hpp"
#include "gravelsim/circuit/element.hpp"

namespace gravelsim {

// The accepted past as another element's: a perturbed elaboration's delay
// line reads the base line's history (the same sensed signal of the same
// solution, at its own delay), so its difference from the base is its own
// dependence on the parameter (gain, delay, the sensed source) alone.
class ForwardedHistory final : public DelayedSignals {
public:
    ForwardedHistory(const DelayedSignals* real, const std::unordered_map<const Element*, const Element*>* owners)
        : real_(real), owners_(owners) {}
    [[nodiscard]] double value(const Element& owner, double t) const override {
        return real_->value(*owners_->at(&owner), t);
    }
    [[nodiscard]] double rate(const Element& owner, double t) const override {
        return real_->rate(*owners_->at(&owner), t);
    }

private:
    const DelayedSignals* real_;
    const std::unordered_map<const Element*, const Element*>* owners_;
};

// gain * s_sense(t - delay) on s_k's rows of a delay line: the line's own
// output law, applied to the history of its sensed signal along s_k, which
// the integrator keeps for this element (delay_spec) as for the line.
class DelayedSensitivity final : public Element {
public:
    DelayedSensitivity(std::string name, const Element& line, const LinearSignal& sense, double delay, Unknown offset,
                       std::size_t size);

    const char* kind() const override { return "delay line sensitivity"; }
    void stamp(Stamper&) const override {}
    bool has_sources() const override { return true; }
    void add_sources(const SourceContext& ctx, SourceVector& b) const override;
    std::optional<DelaySpec> delay_spec() const override { return DelaySpec{&sense_, delay_}; }
    void describe_topology(TopologyGraph&) const override {}
    std::optional<double> current(const SolutionView&, const SourceContext&) const override { return std::nullopt; }
    bool has_through_current() const override { return false; }
    std::pair<Unknown, Unknown> terminals() const override { return {ground, ground}; }

private:
    const Element& line_;
    LinearSignal sense_;  // the line's sensed state, on s_k's unknowns; no source part
    double delay_;
    Unknown offset_;
    mutable std::vector<double> with_, without_;
};

}  // namespace gravelsim
