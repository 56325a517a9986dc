#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/circuit/element.hpp"
#include "gravelsim/circuit/quantity.hpp"
#include "gravelsim/circuit/stamp.hpp"
#include "gravelsim/expr/expr.hpp"

namespace gravelsim {

// The unknowns something reads from a solution: 1 at each whose value
// (values) or rate x' (rates) it reads.
struct ReadSet {
    explicit ReadSet(std::size_t unknowns) : values(unknowns, 0), rates(unknowns, 0) {}
    std::vector<char> values, rates;
    void value(Unknown u) {
        if (u != ground) values[static_cast<std::size_t>(u)] = 1;
    }
    void rate(Unknown u) {
        if (u != ground) rates[static_cast<std::size_t>(u)] = 1;
    }
};

// Marks what element.current() reads; false when it cannot say. Exact for
// an element whose current is linear in the unknowns and their rates
// (every linear element), found by moving each one alone.
bool add_current_reads(const Element& element, ReadSet& reads);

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
    // Marks the unknowns value() reads; false when it cannot say (then any may be).
    [[nodiscard]] virtual bool add_reads(ReadSet& /*reads*/) const { return false; }
};
using ProbePtr = std::unique_ptr<Probe>;

// v(a) or v(a, b).
class VoltageProbe final : public Probe {
public:
    VoltageProbe(Unknown a, Unknown b) : a_(a), b_(b) {}
    double value(const SolutionView& s, const SourceContext&) const override { return s.value(a_) - s.value(b_); }
    std::optional<std::pair<Unknown, Unknown>> voltage_terminals() const override { return std::pair{a_, b_}; }
    bool add_reads(ReadSet& reads) const override {
        reads.value(a_);
        reads.value(b_);
        return true;
    }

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
    bool add_reads(ReadSet& reads) const override { return add_current_reads(element_, reads); }

private:
    const Element& element_;
};

// a(node): dv/dt, the acceleration in the mechanical analogue, from the integrator.
class RateProbe final : public Probe {
public:
    RateProbe(Unknown a, Unknown b) : a_(a), b_(b) {}
    double value(const SolutionView& s, const SourceContext&) const override { return s.rate(a_) - s.rate(b_); }
    bool needs_rates() const override { return true; }
    bool add_reads(ReadSet& reads) const override {
        reads.rate(a_);
        reads.rate(b_);
        return true;
    }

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
    bool add_reads(ReadSet& reads) const override {
        auto [a, b] = element_.terminals();
        reads.value(a);
        reads.value(b);
        return add_current_reads(element_, reads);
    }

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
    bool add_reads(ReadSet& reads) const override {
        reads.value(delta_);
        return true;
    }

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
    bool add_reads(ReadSet& reads) const override;

private:
    expr::Program program_;
    std::vector<ProbePtr> inputs_;
};

struct OutputColumn {
    std::string header;  // as written, lower-cased: "v(nf)", "zc"
    ProbePtr probe;
    SourceLoc loc;
    Quantity quantity = Quantity::unknown;  // what it measures, for an FMU's unit
};

}  // namespace gravelsim
