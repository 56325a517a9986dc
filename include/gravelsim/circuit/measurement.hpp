#pragma once
#include <complex>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/circuit/ac_probe.hpp"
#include "gravelsim/circuit/probe.hpp"
#include "gravelsim/circuit/quantity.hpp"
#include "gravelsim/comfort/iso2631.hpp"
#include "gravelsim/comfort/total_value.hpp"
#include "gravelsim/expr/expr.hpp"

namespace gravelsim {

enum class CrossingEdge { any, rise, fall };

// The event WHEN, TRIG and TARG pick out: the count-th (or the last) time a
// channel crosses a level (or another channel) in the given direction, not
// before `from`; or, with `at`, simply that abscissa (TRIG AT=t).
struct CrossingSpec {
    std::size_t signal = 0;                   // channel index
    std::optional<std::size_t> level_signal;  // WHEN a=b: the level is another channel
    double level = 0;
    CrossingEdge edge = CrossingEdge::any;
    int count = 1;      // 1-based; unused when `last`
    bool last = false;  // RISE=LAST, FALL=LAST, CROSS=LAST
    double from = -std::numeric_limits<double>::infinity();  // TD=: earlier samples are skipped
    std::optional<double> at;
};

// .meas tran|ac NAME ...: one number computed from the output rows of the
// transient (abscissa: time) or of the AC sweep (abscissa: frequency).
// Channel 0 is the measured signal (statistics, FIND; absent for WHEN and
// TRIG/TARG), channels 1.. are the signals the crossing conditions watch.
struct Measurement {
    enum class Kind {
        max, min, pp, avg, rms, integ, min_at, max_at,  // statistics over FROM..TO
        aw, vdv, mtvv, crest,                           // ISO 2631-1 (tran only)
        vtv, seat,                                      // ISO 2631-1 total value, SEAT % (tran only)
        find_at, find_when, when, trig_targ,
        param,  // PARAM='expression' of earlier measurements and parameters
    };
    // dc: over the .dc sweep's first axis, with the transient's probes.
    enum class Analysis { tran, ac, dc };
    std::string name;  // lower-case
    Kind kind = Kind::max;
    Analysis analysis = Analysis::tran;
    ProbePtr signal;                      // tran channel 0 (may be null)
    Quantity quantity = Quantity::unknown;  // what tran channel 0 measures (an FMU output's unit)
    std::vector<ProbePtr> more_signals;   // tran channels 1..
    std::vector<AcProbePtr> ac_signals;   // ac channels 0.. (entry 0 may be null)
    std::optional<double> from, to;
    std::optional<double> at;             // FIND ... AT=
    CrossingSpec when;                    // WHEN, FIND ... WHEN, and TRIG of TRIG/TARG
    CrossingSpec targ;                    // TARG
    comfort::Weighting weighting = comfort::Weighting::wk;  // aw, vdv, mtvv, crest, seat
    // VTV: the axis each channel is (channel 0 the first, 1.. the rest), and
    // the measuring point and purpose that give their weightings and k.
    // SEAT: channel 0 is the seat surface, channel 1 its base.
    std::vector<comfort::Axis> axes;
    comfort::MeasuringPoint point = comfort::MeasuringPoint::seat;
    comfort::Purpose purpose = comfort::Purpose::comfort;
    SourceLoc loc;
    std::string where;  // "file:line:col" of the card, for run-time messages
    // PARAM=: the formula, and for each of its slots the index (in the same
    // list, tran or ac) of the earlier measurement it reads.
    std::optional<expr::Program> formula;
    std::vector<std::size_t> formula_inputs;
};

// .meas psd NAME RMS PROBE [WEIGHTING=] [FROM=] [TO=]: the RMS of a probe
// from the integral of its response PSD, weighted by |W(f)|^2 of ISO
// 2631-1 where asked; the window defaults to where the roads have power.
struct PsdMeasurement {
    std::string name;  // lower-case
    AcProbePtr signal;
    std::optional<comfort::Weighting> weighting;
    std::optional<double> from, to;
    SourceLoc loc;
    std::string where;  // "file:line:col" of the card, for run-time messages
};

// A measurement's number, or NaN and why it could not be had (no crossing,
// an empty window), as ngspice reports "... failed".
struct MeasureOutcome {
    double value = std::numeric_limits<double>::quiet_NaN();
    std::string failure;  // empty on success
};

// Evaluates a measurement over sampled channels: x is time or frequency
// (ascending), columns[c] holds channel c at each x (empty if absent).
// Throws comfort::SignalError for a comfort measure on an unusable signal.
MeasureOutcome evaluate_measurement(const Measurement& m, std::span<const double> x,
                                    const std::vector<std::vector<double>>& columns);

// Records the channels at every transient output row and computes the
// measurements at the end.
class MeasurementRecorder {
public:
    explicit MeasurementRecorder(const std::vector<Measurement>& measurements);
    void row(const SolutionView& s, const SourceContext& ctx);
    // Values in declaration order, NaN where a measurement failed.
    [[nodiscard]] std::vector<double> results() const { return outcomes().values; }
    struct Outcomes {
        std::vector<double> values;
        std::vector<std::string> failures;  // "file:line:col: .meas NAME: why", one per failed measurement
    };
    // Throws comfort::SignalError for a comfort measure on an unusable signal.
    [[nodiscard]] Outcomes outcomes() const;
    [[nodiscard]] bool needs_rates() const;
    // Marks what the measured signals read; false when a signal cannot say.
    [[nodiscard]] bool add_reads(ReadSet& reads) const;

private:
    const std::vector<Measurement>& measurements_;
    std::vector<double> times_;
    std::vector<std::vector<std::vector<double>>> columns_;  // [measurement][channel][row]
};

// The same over the frequencies of an AC sweep.
class AcMeasurementRecorder {
public:
    explicit AcMeasurementRecorder(const std::vector<Measurement>& measurements);
    void row(double frequency, std::span<const std::complex<double>> x);
    [[nodiscard]] MeasurementRecorder::Outcomes outcomes() const;

private:
    const std::vector<Measurement>& measurements_;
    std::vector<double> frequencies_;
    std::vector<std::vector<std::vector<double>>> columns_;
};

// Parses a statistics/comfort FUNC word; nullopt if unknown.
std::optional<Measurement::Kind> parse_measurement_kind(const std::string& lower);
std::vector<std::string> measurement_kind_names();

}  // namespace gravelsim
