#pragma once
#include <deque>
#include <span>
#include <unordered_map>
#include <vector>

#include "gravelsim/circuit/delayed_signals.hpp"
#include "gravelsim/circuit/element.hpp"

namespace gravelsim {

// The accepted solution history of every signal a delay line senses, kept
// just long enough to answer s(t - delay). Between accepted steps the value
// is the cubic Hermite interpolant of (s, ds/dt) at the step ends, which is
// as accurate as the integrator's own low-order dense output; before the
// first record it is the initial value (a delay line holds its input's
// initial value until t = delay).
class SignalHistory final : public DelayedSignals {
public:
    void add_channel(const Element& owner, const LinearSignal& sense, double delay);
    [[nodiscard]] bool empty() const { return channels_.empty(); }
    [[nodiscard]] double shortest_delay() const;
    [[nodiscard]] double longest_delay() const;

    // Appends the accepted state at t (t not decreasing; the same t replaces
    // the last sample) and forgets what no delay can reach.
    void record(double t, std::span<const double> x, std::span<const double> xdot);
    // The state part of the owner's sensed signal at time t (the caller adds
    // any source part, which is known exactly at every time).
    [[nodiscard]] double value(const Element& owner, double t) const override;
    // Its rate: the derivative of the same interpolant (zero before the first record).
    [[nodiscard]] double rate(const Element& owner, double t) const override;

private:
    // At a restart (a source's corner) the same instant is recorded twice:
    // the rate arriving there (rate_before, for the step that ends at t) and
    // the rate leaving it (rate, for the step that starts there) differ.
    struct Sample {
        double t, value, rate, rate_before;
    };
    struct Channel {
        LinearSignal sense;
        double delay;
        std::deque<Sample> samples;
    };
    // The step [a, b] of the channel's samples holding t, or nullptr outside them.
    [[nodiscard]] std::pair<const Sample*, const Sample*> bracket(const Element& owner, double t) const;
    std::vector<Channel> channels_;
    std::unordered_map<const Element*, std::size_t> index_;
};

}  // namespace gravelsim
