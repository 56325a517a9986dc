#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/circuit/element.hpp"
#include "gravelsim/circuit/stamp.hpp"
#include "gravelsim/expr/expr.hpp"

namespace gravelsim {

// A quantity computed from the solution at an output instant.
class Probe {
public:
    virtual ~Probe() = default;
    [[nodiscard]] virtual double value(const SolutionView& s, const SourceContext& ctx) const = 0;
    // The probe needs x'(t) (capacitor currents, accelerations).
    [[nodiscard]] virtual bool needs_rates() const { return false; }
    // v(a) - v(b) of two unknowns, for probes that are exactly that (so
    // their derivative is that of the unknowns); nullopt for the rest.
    [[nodiscard]] virtual std::optional<std::pair<Unknown, Unknown>> voltage_terminals() const { return std::nullopt; }
    // The value can jump as the unknowns move (contact(), an expression
    // with a comparison): it has no derivative with respect to them there.
    [[nodiscard]] virtual bool may_jump() const { return false; }
};
using ProbePtr = std::unique_ptr<Probe>;

// v(a) or v(a, b).
class VoltageProbe final : public Probe {
public:
    VoltageProbe(Unknown a, Unknown b) : a_(a), b_(b) {}
    double value(const SolutionView& s, const SourceContext&) const override { return s.value(a_) - s.value(b_); }
    std::optional<std::pair<Unknown, Unknown>> voltage_terminals() const override { return std::pair{a_, b_}; }

private:
    Unknown a_, b_;
};

// i(element), in SPICE's direction.
class CurrentProbe final : public Probe {
public:
    explicit CurrentProbe(const Element& element) : element_(element) {}
    double value(const SolutionView& s, const SourceContext& ctx) const override {
        return element_.current(s, ctx).value_or(0.0);
    }
    bool needs_rates() const override { return element_.current_needs_rates(); }

private:
    const Element& element_;
};

// a(node): dv/dt, the acceleration in the mechanical analogue, from the integrator.
class RateProbe final : public Probe {
public:
    RateProbe(Unknown a, Unknown b) : a_(a), b_(b) {}
    double value(const SolutionView& s, const SourceContext&) const override { return s.rate(a_) - s.rate(b_); }
    bool needs_rates() const override { return true; }

private:
    Unknown a_, b_;
};

// p(element) = v * i, the power the element absorbs (SPICE directions):
// positive in a damper, negative in a source feeding energy in.
class PowerProbe final : public Probe {
public:
    explicit PowerProbe(const Element& element) : element_(element) {}
    double value(const SolutionView& s, const SourceContext& ctx) const override {
        auto [a, b] = element_.terminals();
        return (s.value(a) - s.value(b)) * element_.current(s, ctx).value_or(0.0);
    }
    bool needs_rates() const override { return element_.current_needs_rates(); }

private:
    const Element& element_;
};

// contact(NAME) of a tyre or stop: 1 while its compression delta is
// positive, else 0 (with `open`, the reverse: the integrand of airtime()).
class ContactProbe final : public Probe {
public:
    ContactProbe(Unknown delta, bool open) : delta_(delta), open_(open) {}
    double value(const SolutionView& s, const SourceContext&) const override {
        return (s.value(delta_) > 0) != open_ ? 1.0 : 0.0;
    }
    bool may_jump() const override { return true; }

private:
    Unknown delta_;
    bool open_;
};

// The running integral of a Circuit integrand, integrated by IDAS itself
// (a quadrature with its own error control): x(node) = ∫v dt, e(element) = ∫p dt.
class IntegralProbe final : public Probe {
public:
    explicit IntegralProbe(std::size_t slot) : slot_(slot) {}
    double value(const SolutionView& s, const SourceContext&) const override { return s.integral(slot_); }

private:
    std::size_t slot_;
};

// name={expression over other probes}.
class ExpressionProbe final : public Probe {
public:
    ExpressionProbe(expr::Program program, std::vector<ProbePtr> inputs)
        : program_(std::move(program)), inputs_(std::move(inputs)) {}
    double value(const SolutionView& s, const SourceContext& ctx) const override;
    bool needs_rates() const override;
    bool may_jump() const override;

private:
    expr::Program program_;
    std::vector<ProbePtr> inputs_;
};

struct OutputColumn {
    std::string header;  // as written, lower-cased: "v(nf)", "zc"
    ProbePtr probe;
    SourceLoc loc;
};

}  // namespace gravelsim
