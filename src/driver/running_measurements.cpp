#include "running_measurements.hpp"

#include <algorithm>

namespace gravelsim::api::detail {

bool runs_as_output(const Measurement& m) {
    using Kind = Measurement::Kind;
    if (m.analysis != Measurement::Analysis::tran || !m.signal) return false;
    switch (m.kind) {
        case Kind::max: case Kind::min: case Kind::pp: case Kind::avg: case Kind::rms: case Kind::integ:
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
        const MeasureOutcome o = evaluate_measurement(m, times_, samples_[k]);
        values_[k] = o.failure.empty() ? o.value : 0.0;
    }
}

}  // namespace gravelsim::api::detail
