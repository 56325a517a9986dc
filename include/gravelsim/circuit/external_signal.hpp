#pragma once
// A source whose value comes from outside the netlist: an FMU's importer
// sets it at each communication point (FMI's real inputs). Each run owns its
// signals; elements read them through an ordinary Waveform.
#include <memory>
#include <string>

#include "gravelsim/circuit/waveform.hpp"

namespace gravelsim {

class ExternalSignal {
public:
    // From `since` on, value + slope * (t - since): held, or interpolated
    // linearly when the importer gives the input's derivative.
    void set(double since, double value, double slope) {
        since_ = since;
        value_ = value;
        slope_ = slope;
    }
    [[nodiscard]] double value(double t) const { return value_ + slope_ * (t - since_); }
    [[nodiscard]] double slope() const { return slope_; }

    // What the netlist's own card gives at t = 0: the input's start value.
    void bind(double netlist_value) {
        bound_ = true;
        netlist_value_ = netlist_value;
        set(0.0, netlist_value, 0.0);
    }
    [[nodiscard]] bool bound() const { return bound_; }
    [[nodiscard]] double netlist_value() const { return netlist_value_; }

private:
    double since_ = 0.0, value_ = 0.0, slope_ = 0.0;
    bool bound_ = false;
    double netlist_value_ = 0.0;
};
using ExternalSignalPtr = std::shared_ptr<ExternalSignal>;

// The signal as a source's time function (no breakpoints: where an input
// jumps, the co-simulation restarts the integration itself).
WaveformPtr make_external_waveform(ExternalSignalPtr signal);

// A source bound to an input: its (lower-case, flattened) element name.
struct ExternalInput {
    std::string element;
    ExternalSignalPtr signal;
};

}  // namespace gravelsim
