#include "running_measurements.hpp"

#include <algorithm>
#include <cmath>

#include "gravelsim/comfort/running_measures.hpp"

namespace gravelsim::api::detail {
namespace {

using Kind = Measurement::Kind;

bool weighted(const Measurement& m) {
    switch (m.kind) {
        case Kind::aw: case Kind::vdv: case Kind::mtvv: case Kind::crest: case Kind::vtv: case Kind::seat:
            return true;
        default:
            return false;
    }
}

// 0 where a measure has no value yet (a window not open, a single row, an
// MTVV before its first second, a record the weighting refuses).
double or_zero(std::optional<double> value) { return value && std::isfinite(*value) ? *value : 0.0; }

const Probe& channel_probe(const Measurement& m, std::size_t c) { return c == 0 ? *m.signal : *m.more_signals[c - 1]; }

}  // namespace

// One running evaluation per channel: VTV's each axis by the standard's
// weighting at its point (with its k), SEAT's surface and base alike.
RunningMeasurements::Weighted::Weighted(const Measurement& m) {
    if (m.kind == Kind::vtv) {
        for (comfort::Axis axis : m.axes) {
            // The card is checked at elaboration: every axis is rated there.
            const auto rule = comfort::axis_rule(m.point, axis, m.purpose);
            channels.emplace_back(rule ? rule->weighting : comfort::Weighting::wk, m.from);
            k.push_back(rule ? rule->k : 0.0);
        }
        return;
    }
    channels.emplace_back(m.weighting, m.from);
    if (m.kind == Kind::seat) channels.emplace_back(m.weighting, m.from);
}

std::optional<double> RunningMeasurements::Weighted::value(const Measurement& m) const {
    std::vector<comfort::Measures> measures;
    for (const auto& c : channels) {
        const auto v = c.value();
        if (!v) return std::nullopt;
        measures.push_back(*v);
    }
    switch (m.kind) {
        case Kind::aw: return measures[0].aw;
        case Kind::vdv: return measures[0].vdv;
        case Kind::mtvv: return measures[0].mtvv;
        case Kind::crest: return measures[0].crest;
        case Kind::seat:
            if (!(measures[1].aw > 0)) return std::nullopt;
            return 100.0 * measures[0].aw / measures[1].aw;
        default: {
            double sum = 0.0;
            for (std::size_t i = 0; i < measures.size(); ++i) sum += k[i] * measures[i].aw * k[i] * measures[i].aw;
            return std::sqrt(sum);
        }
    }
}

bool runs_as_output(const Measurement& m) {
    if (m.analysis != Measurement::Analysis::tran || !m.signal) return false;
    switch (m.kind) {
        case Kind::max: case Kind::min: case Kind::pp: case Kind::avg: case Kind::rms: case Kind::integ:
            return true;
        default:
            // ISO 2631-1's filters are causal: filtering the record so far
            // gives the value a run stopped here would report.
            return weighted(m);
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
      values_(indices_.size(), 0.0) {
    for (std::size_t k = 0; k < indices_.size(); ++k) {
        const Measurement& m = measurements[indices_[k]];
        weighted_.push_back(weighted(m) ? std::make_optional<Weighted>(m) : std::nullopt);
    }
}

void RunningMeasurements::row(const std::vector<Measurement>& measurements, const SolutionView& s,
                              const SourceContext& ctx) {
    if (indices_.empty()) return;
    const bool again = !times_.empty() && s.t <= times_.back();
    if (again) times_.back() = s.t;
    else times_.push_back(s.t);
    for (std::size_t k = 0; k < indices_.size(); ++k) {
        const Measurement& m = measurements[indices_[k]];
        if (auto& running = weighted_[k]) {
            // The weighted measures run on: the filters' state and sums
            // (evaluate_measurement would filter the whole record again, at a
            // cost growing with it). Past TO= the record ends, as there.
            if (m.to && s.t > *m.to) continue;
            for (std::size_t c = 0; c < running->channels.size(); ++c) {
                const double value = channel_probe(m, c).value(s, ctx);
                if (again) running->channels[c].replace_last(s.t, value);
                else running->channels[c].add(s.t, value);
            }
            values_[k] = or_zero(running->value(m));
            continue;
        }
        const double value = m.signal->value(s, ctx);
        std::vector<double>& y = samples_[k][0];
        if (again) y.back() = value;
        else y.push_back(value);
        // The whole record each time, by the CLI's own evaluation: the value
        // at t is exactly the measurement of a run that stopped at t (the
        // same quadrature rules and window ends), at a cost linear in the rows.
        const MeasureOutcome o = evaluate_measurement(m, times_, samples_[k]);
        values_[k] = or_zero(o.failure.empty() ? std::optional<double>(o.value) : std::nullopt);
    }
}

}  // namespace gravelsim::api::detail
