#pragma once
// The .meas tran statistics an FMU reports as outputs while it runs: each
// MAX, MIN, PP, AVG, RMS, INTEG and ISO 2631-1's AW, VDV, MTVV, CREST, VTV, SEAT over
// the rows handed over so far (within its FROM=/TO= window), so at the stop
// time each equals what `gravelsim run` writes to BASE.meas.csv for the
// same rows.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/circuit/measurement.hpp"
#include "gravelsim/comfort/running_measures.hpp"
#include "gravelsim/comfort/total_value.hpp"

namespace gravelsim::api::detail {

// Whether a measurement has a running value: a statistic of one signal
// over [0, t]. FIND, WHEN, TRIG/TARG (events that may lie ahead), MIN_AT
// and MAX_AT, and PARAM= do not (docs/fmi.md).
bool runs_as_output(const Measurement& m);

// The measurements that run as outputs, by their index in Circuit::measurements.
std::vector<std::size_t> running_measurement_indices(const std::vector<Measurement>& measurements);

// The samples of the running measurements' signals, kept across a re-elaborated
// network (a tunable parameter set between steps): the definitions are
// passed with every row, since each elaboration binds probes of its own.
class RunningMeasurements {
public:
    explicit RunningMeasurements(const std::vector<Measurement>& measurements);
    // Samples every running measurement's signal at the row's time. A row
    // at the time of the last one (the resumed start after a parameter's
    // change) replaces it.
    void row(const std::vector<Measurement>& measurements, const SolutionView& s, const SourceContext& ctx);
    // The running values, in the order of running_measurement_indices; 0
    // where no value exists yet (before the window opens, or a single sample).
    [[nodiscard]] std::span<const double> values() const { return values_; }
    [[nodiscard]] std::size_t size() const { return indices_.size(); }

private:
    std::vector<std::size_t> indices_;
    std::vector<double> times_;
    std::vector<std::vector<std::vector<double>>> samples_;  // [running][channel 0][row]; empty for weighted ones
    // ISO 2631-1's measures: one running evaluation per channel (VTV's axes
    // with their k, SEAT's surface and base).
    struct Weighted {
        explicit Weighted(const Measurement& m);
        [[nodiscard]] std::optional<double> value(const Measurement& m) const;
        std::vector<comfort::RunningMeasures> channels;
        std::vector<double> k;  // VTV's multiplying factors
    };
    std::vector<std::optional<Weighted>> weighted_;  // [running]
    std::vector<double> values_;
};

}  // namespace gravelsim::api::detail
