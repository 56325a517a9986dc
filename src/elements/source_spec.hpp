#pragma once
#include <complex>
#include <optional>

#include "gravelsim/circuit/waveform.hpp"
#include "gravelsim/elements/build_context.hpp"

namespace gravelsim::elements {

// What follows the nodes of a V or I card: [DC] value, AC mag [phase], and
// one transient function SIN(...)/PULSE(...)/PWL(...), in any order.
struct SourceSpec {
    double dc = 0;
    WaveformPtr transient;  // the DC value when no function is given
    double ac_magnitude = 0;
    double ac_phase_degrees = 0;
    // A displacement source drives the velocity dy/dt: its AC phasor is
    // j omega times the written displacement, and at a DC operating point
    // (a displacement held still) its velocity is zero.
    bool drives_displacement = false;

    [[nodiscard]] std::complex<double> ac_phasor(double omega) const {
        std::complex<double> p = std::polar(ac_magnitude, ac_phase_degrees * 3.14159265358979323846 / 180.0);
        return drives_displacement ? std::complex<double>(0.0, omega) * p : p;
    }
};

// With `spice_suffixes` false (mechanical sources) values are plain SI numbers.
std::optional<SourceSpec> read_source_spec(CardReader& reader, bool spice_suffixes = true);

}  // namespace gravelsim::elements
