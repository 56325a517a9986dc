#include "gravelsim/circuit/ac_probe.hpp"

#include <cmath>
#include <vector>

#include "gravelsim/circuit/stamp.hpp"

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
    double value(double omega, std::span<const Complex> x) const override { return part_of(phasor(omega, x), part_); }
    Complex phasor(double omega, std::span<const Complex> x) const override {
        Complex v = at(x, a_) - at(x, b_);
        const Complex jw(0.0, omega);
        if (quantity_ == AcQuantity::displacement) v /= jw;
        else if (quantity_ == AcQuantity::acceleration) v *= jw;
        return v;
    }

private:
    AcQuantity quantity_;
    AcPart part_;
    Unknown a_, b_;
};

class CurrentAcProbe final : public AcProbe {
public:
    CurrentAcProbe(const Element& e, LinearSignal signal, AcPart p) : element_(e), signal_(std::move(signal)), part_(p) {}
    double value(double omega, std::span<const Complex> x) const override { return part_of(phasor(omega, x), part_); }
    Complex phasor(double omega, std::span<const Complex> x) const override {
        Complex i{};
        for (const auto& [u, c] : signal_.terms) i += c * at(x, u);
        if (signal_.source != nullptr) {
            if (const FrequencyTerms* terms = signal_.source->frequency_terms())
                i += signal_.source_gain * terms->ac_source_current(omega);
        }
        return i;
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
    double value(double omega, std::span<const Complex> x) const override { return part_of(phasor(omega, x), part_); }
    Complex phasor(double omega, std::span<const Complex> x) const override {
        return element_.frequency_terms()->ac_current(omega, x);
    }

private:
    const Element& element_;
    AcPart part_;
};

// A linear element whose current is a rate (a capacitor, a mass): the row of
// its admittance G + jwC at one terminal, applied to the solution phasors.
class AdmittanceAcProbe final : public AcProbe {
public:
    AdmittanceAcProbe(std::vector<MatrixEntry> g, std::vector<MatrixEntry> c, double sign, AcPart p)
        : g_(std::move(g)), c_(std::move(c)), sign_(sign), part_(p) {}
    double value(double omega, std::span<const Complex> x) const override { return part_of(phasor(omega, x), part_); }
    Complex phasor(double omega, std::span<const Complex> x) const override {
        Complex i{};
        for (const auto& e : g_) i += e.value * at(x, e.col);
        for (const auto& e : c_) i += Complex(0.0, omega) * e.value * at(x, e.col);
        return sign_ * i;
    }

private:
    std::vector<MatrixEntry> g_, c_;
    double sign_;
    AcPart part_;
};

AcProbePtr admittance_probe(const Element& element, AcPart part) {
    Stamper s;
    element.stamp(s);
    // The current from n+ through the element is what its stamp takes out of
    // n+'s equation (or puts into n-'s where n+ is ground).
    const auto [a, b] = element.terminals();
    const Unknown row = a != ground ? a : b;
    const double sign = a != ground ? 1.0 : -1.0;
    if (row == ground) return nullptr;
    std::vector<MatrixEntry> g, c;
    for (const auto& e : s.g_entries())
        if (e.row == row) g.push_back(e);
    for (const auto& e : s.c_entries())
        if (e.row == row) c.push_back(e);
    return std::make_unique<AdmittanceAcProbe>(std::move(g), std::move(c), sign, part);
}

class LinearCombinationAcProbe final : public AcProbe {
public:
    LinearCombinationAcProbe(std::vector<AcProbePtr> terms, std::vector<double> gains)
        : terms_(std::move(terms)), gains_(std::move(gains)) {}
    double value(double omega, std::span<const Complex> x) const override { return std::abs(phasor(omega, x)); }
    Complex phasor(double omega, std::span<const Complex> x) const override {
        Complex sum{};
        for (std::size_t k = 0; k < terms_.size(); ++k) sum += gains_[k] * terms_[k]->phasor(omega, x);
        return sum;
    }

private:
    std::vector<AcProbePtr> terms_;
    std::vector<double> gains_;
};

}  // namespace

AcProbePtr make_linear_combination_ac_probe(std::vector<AcProbePtr> terms, std::vector<double> gains) {
    return std::make_unique<LinearCombinationAcProbe>(std::move(terms), std::move(gains));
}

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
    if (element.current_needs_rates() && element.nonlinear() == nullptr) return admittance_probe(element, part);
    return nullptr;
}

}  // namespace gravelsim
