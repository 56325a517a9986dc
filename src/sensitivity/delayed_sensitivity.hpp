#pragma once
// Internal to the sensitivity network: what delay lines add to the
// sensitivity equations.
#include <string>

#include "gravelsim/circuit/element.hpp"

namespace gravelsim {

// The history of a delay line's sensed signal along s_k: this element only
// asks the integrator to keep it (delay_spec), as it keeps the line's; the
// perturbed lines read it through PerturbedHistory.
class DelayedSensitivity final : public Element {
public:
    DelayedSensitivity(std::string name, const Element& line, const LinearSignal& sense, double delay, Unknown offset);

    const char* kind() const override { return "delay line sensitivity"; }
    void stamp(Stamper&) const override {}
    std::optional<DelaySpec> delay_spec() const override { return DelaySpec{&sense_, delay_}; }
    void describe_topology(TopologyGraph&) const override {}
    std::optional<double> current(const SolutionView&, const SourceContext&) const override { return std::nullopt; }
    bool has_through_current() const override { return false; }
    std::pair<Unknown, Unknown> terminals() const override { return {ground, ground}; }

private:
    LinearSignal sense_;  // the line's sensed state, on s_k's unknowns; no source part
    double delay_;
};

}  // namespace gravelsim
