#include "gravelsim/analysis/signal_history.hpp"

#include <algorithm>
#include <limits>

namespace gravelsim {

void SignalHistory::add_channel(const Element& owner, const LinearSignal& sense, double delay) {
    index_[&owner] = channels_.size();
    channels_.push_back(Channel{sense, delay, {}});
}

double SignalHistory::shortest_delay() const {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& c : channels_) d = std::min(d, c.delay);
    return d;
}

double SignalHistory::longest_delay() const {
    double d = 0.0;
    for (const auto& c : channels_) d = std::max(d, c.delay);
    return d;
}

void SignalHistory::record(double t, std::span<const double> x, std::span<const double> xdot) {
    for (auto& c : channels_) {
        const double rate = c.sense.state_value(xdot);
        Sample sample{t, c.sense.state_value(x), rate, rate};
        if (!c.samples.empty() && t < c.samples.back().t) continue;
        // The same instant again (a state made consistent after a restart)
        // replaces the sample, but the step that ended there keeps the rate it
        // arrived with: a Hermite piece with the rate after a corner would
        // overshoot before it.
        if (!c.samples.empty() && t == c.samples.back().t) {
            sample.rate_before = c.samples.back().rate_before;
            c.samples.back() = sample;
        } else {
            c.samples.push_back(sample);
        }
        // Keep one sample older than t_prev - delay, t_prev being the sample
        // before this one: the output rows interpolated inside the step just
        // accepted, (t_prev, t], still read the delayed signal down to there.
        const double newest_before = c.samples.size() >= 2 ? c.samples[c.samples.size() - 2].t : t;
        const double oldest_needed = newest_before - c.delay;
        while (c.samples.size() > 2 && c.samples[1].t < oldest_needed) c.samples.pop_front();
    }
}

std::pair<const SignalHistory::Sample*, const SignalHistory::Sample*> SignalHistory::bracket(const Element& owner,
                                                                                          double t) const {
    const auto& s = channels_[index_.at(&owner)].samples;
    if (s.size() < 2 || t <= s.front().t || t >= s.back().t) return {nullptr, nullptr};
    auto after = std::upper_bound(s.begin(), s.end(), t, [](double v, const Sample& x) { return v < x.t; });
    return {&*(after - 1), &*after};
}

double SignalHistory::value(const Element& owner, double t) const {
    const auto& s = channels_[index_.at(&owner)].samples;
    if (s.empty()) return 0.0;
    if (t <= s.front().t) return s.front().value;
    if (t >= s.back().t) return s.back().value;
    auto [a, b] = bracket(owner, t);
    const double h = b->t - a->t;
    const double u = (t - a->t) / h;
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * a->value + (u3 - 2 * u2 + u) * h * a->rate + (-2 * u3 + 3 * u2) * b->value +
           (u3 - u2) * h * b->rate_before;
}

double SignalHistory::rate(const Element& owner, double t) const {
    const auto& s = channels_[index_.at(&owner)].samples;
    if (s.empty() || t < s.front().t) return 0.0;
    if (t == s.front().t) return s.front().rate;
    if (t >= s.back().t) return s.back().rate;
    auto [a, b] = bracket(owner, t);
    const double h = b->t - a->t;
    const double u = (t - a->t) / h;
    const double u2 = u * u;
    return ((6 * u2 - 6 * u) * a->value + (6 * u - 6 * u2) * b->value) / h + (3 * u2 - 4 * u + 1) * a->rate +
           (3 * u2 - 2 * u) * b->rate_before;
}

}  // namespace gravelsim
