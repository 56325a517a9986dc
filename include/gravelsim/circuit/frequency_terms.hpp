#pragma once
#include <complex>
#include <span>
#include <vector>

#include "gravelsim/circuit/stamp.hpp"

namespace gravelsim {

// What an element adds to the small-signal equations beyond the
// linearisation every analysis builds from its loads, G + dF/dx +
// j omega (C + dQ/dx): the few terms that depend on the frequency itself,
// and the AC sources. Most elements have none (Element::frequency_terms()
// is nullptr); independent sources and delay lines do.
class FrequencyTerms {
public:
    using Complex = std::complex<double>;
    struct Entry {
        Unknown row, col;
        Complex value;
    };
    virtual ~FrequencyTerms() = default;

    // Matrix entries at angular frequency omega (a delay line's
    // -gain e^{-j omega tau}). At omega = 0 they are the DC operating point's
    // as well, where u(t - tau) = u(t) and only their real parts enter.
    virtual void ac_entries(double /*omega*/, std::vector<Entry>& /*out*/) const {}
    // Entries of the small-signal matrix alone, never of an operating point:
    // a resistor's ac= resistance, as the difference of its two conductances.
    virtual void small_signal_entries(std::vector<Entry>& /*out*/) const {}
    // The source phasors (AC mag [phase]) added into b.
    virtual void add_ac_sources(double /*omega*/, std::span<Complex> /*b*/) const {}
    // The phasor of an independent source's own current (what a sensor on it reads in AC).
    [[nodiscard]] virtual Complex ac_source_current(double /*omega*/) const { return {}; }
    // For an element whose current is known in AC although it is no
    // LinearSignal (a delayed actuator: gain * sense * e^{-j omega delay}):
    // has_ac_current(), and the phasor from the solution phasors x.
    [[nodiscard]] virtual bool has_ac_current() const { return false; }
    [[nodiscard]] virtual Complex ac_current(double /*omega*/, std::span<const Complex> /*x*/) const { return {}; }
};

}  // namespace gravelsim
