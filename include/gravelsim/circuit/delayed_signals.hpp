#pragma once

namespace gravelsim {

class Element;

// What a delayed element reads of the past: the state part of the signal it
// senses, at an earlier time, and that part's rate. The network layer only
// asks; the analysis that owns the solution answers (the transient from its
// recorded history, a network without states by solving at that instant).
class DelayedSignals {
public:
    virtual ~DelayedSignals() = default;
    [[nodiscard]] virtual double value(const Element& owner, double t) const = 0;
    [[nodiscard]] virtual double rate(const Element& owner, double t) const = 0;
};

}  // namespace gravelsim
