#include "running_measurements.hpp"

#include <algorithm>
#include <cmath>

#include "gravelsim/comfort/iso2631.hpp"

namespace gravelsim::api::detail {
namespace {

// 0 where the record has no value yet: a window not open, a single row, a
// record too short or too sparse for a weighting filter (which throws
// comfort::SignalError), an MTVV before its first second.
double value_so_far(const Measurement& m, const std::vector<double>& times, const std::vector<std::vector<double>>& samples) {
    try {
        const MeasureOutcome o = evaluate_measurement(m, times, samples);
        return o.failure.empty() && std::isfinite(o.value) ? o.value : 0.0;
    } catch (const comfort::SignalError&) {
        return 0.0;
    }
}

}  // namespace

bool runs_as_output(const Measurement& m) {
    using Kind = Measurement::Kind;
    if (m.analysis != Measurement::Analysis::tran || !m.signal) return false;
    switch (m.kind) {
        case Kind::max: case Kind::min: case Kind::pp: case Kind::avg: case Kind::rms: case Kind::integ:
        // ISO 2631-1's filters are causal: filtering the record so far gives
        // the value a run stopped here would report.
        case Kind::aw: case Kind::vdv: case Kind::mtvv: case Kind::crest:
            return true;
        default:
            return false;
    }
}

std::vector<std::size_t> running_measurement_indices(const std::vector<Measurement>& measurements) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < measurements.size(); ++i)
        if (runs_as_output(measurements[i])) out.push_back(i);
    return out;
}

RunningMeasurements::RunningMeasurements(const std::vector<Measurement>& measurements)
    : indices_(running_measurement_indices(measurements)),
      samples_(indices_.size(), std::vector<std::vector<double>>(1)),
      values_(indices_.size(), 0.0) {}

void RunningMeasurements::row(const std::vector<Measurement>& measurements, const SolutionView& s,
                              const SourceContext& ctx) {
    if (indices_.empty()) return;
    const bool again = !times_.empty() && s.t <= times_.back();
    if (again) times_.back() = s.t;
    else times_.push_back(s.t);
    for (std::size_t k = 0; k < indices_.size(); ++k) {
        const Measurement& m = measurements[indices_[k]];
        std::vector<double>& y = samples_[k][0];
        const double value = m.signal->value(s, ctx);
        if (again) y.back() = value;
        else y.push_back(value);
        // The whole record each time, by the CLI's own evaluation: the value
        // at t is exactly the measurement of a run that stopped at t (the
        // same quadrature rules and window ends), at a cost linear in the rows.
        values_[k] = value_so_far(m, times_, samples_[k]);
    }
}

}  // namespace gravelsim::api::detail
