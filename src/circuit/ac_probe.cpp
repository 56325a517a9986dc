#include "gravelsim/circuit/ac_probe.hpp"

#include <cmath>

namespace gravelsim {
namespace {

using Complex = std::complex<double>;

double part_of(Complex z, AcPart part) {
    switch (part) {
        case AcPart::magnitude: return std::abs(z);
        case AcPart::phase: return std::arg(z);
        case AcPart::decibel: return 20.0 * std::log10(std::abs(z));
        case AcPart::real: return z.real();
        case AcPart::imaginary: return z.imag();
    }
    return 0.0;
}

Complex at(std::span<const Complex> x, Unknown u) { return u == ground ? Complex{} : x[static_cast<std::size_t>(u)]; }

class NodeAcProbe final : public AcProbe {
public:
    NodeAcProbe(AcQuantity q, AcPart p, Unknown a, Unknown b) : quantity_(q), part_(p), a_(a), b_(b) {}
    double value(double omega, std::span<const Complex> x) const override {
        Complex v = at(x, a_) - at(x, b_);
        const Complex jw(0.0, omega);
        if (quantity_ == AcQuantity::displacement) v /= jw;
        else if (quantity_ == AcQuantity::acceleration) v *= jw;
        return part_of(v, part_);
    }

private:
    AcQuantity quantity_;
    AcPart part_;
    Unknown a_, b_;
};

class CurrentAcProbe final : public AcProbe {
public:
    CurrentAcProbe(const Element& e, LinearSignal signal, AcPart p) : element_(e), signal_(std::move(signal)), part_(p) {}
    double value(double omega, std::span<const Complex> x) const override {
        Complex i{};
        for (const auto& [u, c] : signal_.terms) i += c * at(x, u);
        if (signal_.source != nullptr) {
            if (const FrequencyTerms* terms = signal_.source->frequency_terms())
                i += signal_.source_gain * terms->ac_source_current(omega);
        }
        return part_of(i, part_);
    }

private:
    const Element& element_;
    LinearSignal signal_;
    AcPart part_;
};

// Asks the element itself for its current's phasor.
class ElementAcProbe final : public AcProbe {
public:
    ElementAcProbe(const Element& e, AcPart p) : element_(e), part_(p) {}
    double value(double omega, std::span<const Complex> x) const override {
        return part_of(element_.frequency_terms()->ac_current(omega, x), part_);
    }

private:
    const Element& element_;
    AcPart part_;
};

}  // namespace

AcProbePtr make_node_ac_probe(AcQuantity quantity, AcPart part, Unknown a, Unknown b) {
    return std::make_unique<NodeAcProbe>(quantity, part, a, b);
}

AcProbePtr make_current_ac_probe(const Element& element, AcPart part) {
    // Known in AC otherwise than as its linear signal (a delayed actuator, a
    // resistor with its own AC resistance): that first.
    if (const FrequencyTerms* terms = element.frequency_terms(); terms != nullptr && terms->has_ac_current())
        return std::make_unique<ElementAcProbe>(element, part);
    auto signal = element.linear_current();
    if (signal) return std::make_unique<CurrentAcProbe>(element, std::move(*signal), part);
    return nullptr;
}

}  // namespace gravelsim
