#include "gravelsim/comfort/running_measures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace gravelsim::comfort {

RunningMeasures::RunningMeasures(Weighting w, std::optional<double> from, double integration_time)
    : weighting_(w), from_(from), integration_time_(integration_time) {}

void RunningMeasures::replace_last(double t, double a) {
    state_ = before_last_;
    add(t, a);
}

// One weighted sample into the window's sums, in the order measures() sums them.
void RunningMeasures::count(State& s, double weighted) const {
    ++s.counted;
    s.peak = std::max(s.peak, std::abs(weighted));
    if (s.counted == 1) {
        s.last_weighted = weighted;
        return;
    }
    const double p = s.last_weighted * s.last_weighted;
    const double q = weighted * weighted;
    s.last_weighted = weighted;
    const double increment = 0.5 * (p + q);
    s.sum2 += increment;
    s.sum4 += 0.5 * (p * p + q * q);
    // MTVV's windows of `window` increments, summed afresh whenever a
    // window starts at a multiple of its length and slid in between, as
    // measures() does, so that both round alike.
    const auto window = static_cast<std::size_t>(std::round(integration_time_ * s.rate));
    if (window < 1) return;
    s.increments.push_back(increment);
    if (s.increments.size() > window + 1) s.increments.pop_front();
    const std::size_t end = s.increment_count++;
    if (end + 1 < window) return;
    const std::size_t start = end + 1 - window;
    if (start % window == 0) {
        s.window_sum = 0.0;
        for (std::size_t i = s.increments.size() - window; i < s.increments.size(); ++i)
            s.window_sum += s.increments[i];
    } else {
        s.window_sum += increment - s.increments.front();
    }
    s.best_window = std::max(s.best_window, s.window_sum);
}

void RunningMeasures::add(double t, double a) {
    before_last_ = state_;
    State& s = state_;
    if (s.refused) return;
    if (!std::isfinite(t) || !std::isfinite(a) || (s.samples > 0 && !(t > s.last_t))) {
        s.refused = true;
        return;
    }
    ++s.samples;
    if (s.samples == 1) {
        s.first_t = s.last_t = t;
        s.first_a = a;
        return;
    }
    const double step = t - s.last_t;
    s.last_t = t;
    // The samples to filter now: the first one waits for the rate the second gives.
    std::array<double, 2> pending{a, 0.0};
    std::size_t count_now = 1;
    if (s.samples == 2) {
        s.rate = 1.0 / step;
        if (s.rate < minimum_sample_rate(weighting_) * (1.0 - uniform_step_tolerance)) {
            s.refused = true;
            return;
        }
        sections_ = digital_sections(weighting_, s.rate);
        s.s1.assign(sections_.size(), 0.0);
        s.s2.assign(sections_.size(), 0.0);
        pending = {s.first_a, a};
        count_now = 2;
    } else {
        if (std::abs(step - 1.0 / s.rate) > uniform_step_tolerance / s.rate) {
            s.refused = true;
            return;
        }
    }
    for (std::size_t k = 0; k < count_now; ++k) {
        double v = pending[k];
        for (std::size_t j = 0; j < sections_.size(); ++j) {
            const Biquad& q = sections_[j];
            const double out = q.b0 * v + s.s1[j];
            s.s1[j] = q.b1 * v - q.a1 * out + s.s2[j];
            s.s2[j] = q.b2 * v - q.a2 * out;
            v = out;
        }
        const double sample_t = count_now == 2 && k == 0 ? s.first_t : t;
        // A time written with fewer digits than the grid's still selects its sample, as in evaluate().
        if (!from_ || sample_t >= *from_ - uniform_step_tolerance / s.rate) count(s, v);
    }
}

std::optional<Measures> RunningMeasures::value() const {
    const State& s = state_;
    if (s.refused || s.counted < 2) return std::nullopt;
    // evaluate()'s rate: one over the record's mean step.
    const double dt = (s.last_t - s.first_t) / static_cast<double>(s.samples - 1);
    const double n = static_cast<double>(s.counted);
    Measures m;
    m.duration = (n - 1.0) * dt;
    m.peak = s.peak;
    m.aw = std::sqrt(s.sum2 / (n - 1.0));
    m.vdv = std::pow(s.sum4 * dt, 0.25);
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    m.crest = m.aw > 0.0 ? m.peak / m.aw : nan;
    const double window = std::round(integration_time_ * s.rate);  // as count() slides it
    m.mtvv = window >= 1.0 && window <= n - 1.0 ? std::sqrt(std::max(s.best_window, 0.0) / window) : nan;
    return m;
}

}  // namespace gravelsim::comfort
