#pragma once
#include <complex>
#include <memory>
#include <vector>
#include <span>
#include <string>

#include "gravelsim/circuit/element.hpp"

namespace gravelsim {

// A real quantity read off the AC solution phasors at one frequency.
class AcProbe {
public:
    virtual ~AcProbe() = default;
    [[nodiscard]] virtual double value(double omega, std::span<const std::complex<double>> x) const = 0;
    // The complex quantity whose part value() reads (.psd needs the phasor
    // itself, to add the responses to correlated inputs before squaring).
    [[nodiscard]] virtual std::complex<double> phasor(double omega, std::span<const std::complex<double>> x) const = 0;
};
using AcProbePtr = std::unique_ptr<AcProbe>;

// Which phasor a probe reads: a node voltage difference (velocity), its
// integral (displacement, V / j omega), its derivative (acceleration,
// j omega V), or an element current (force).
enum class AcQuantity { voltage, displacement, acceleration, current };
// ngspice's parts: vm magnitude, vp phase in radians, vdb 20 log10 |.|, vr, vi.
enum class AcPart { magnitude, phase, decibel, real, imaginary };

AcProbePtr make_node_ac_probe(AcQuantity quantity, AcPart part, Unknown a, Unknown b);
// nullptr if the element's current is not a linear function of the state.
AcProbePtr make_current_ac_probe(const Element& element, AcPart part);
// sum_k gains[k] terms[k]: the phasor of a linear combination of probes
// ({x(a)-0.5*x(b)} of .print psd); value() is its magnitude.
AcProbePtr make_linear_combination_ac_probe(std::vector<AcProbePtr> terms, std::vector<double> gains);

struct AcOutputColumn {
    std::string header;
    AcProbePtr probe;
};

}  // namespace gravelsim
