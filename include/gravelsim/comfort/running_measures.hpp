#pragma once
// ISO 2631-1's measures of a record that grows one sample at a time (an
// FMU's output rows), each as evaluate() gives them for the record so far,
// at a cost per sample that does not grow with the record: the weighting
// cascade keeps its state, the trapezoidal integrals their sums, MTVV the
// last window of increments.
#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include "gravelsim/comfort/iso2631.hpp"

namespace gravelsim::comfort {

class RunningMeasures {
public:
    explicit RunningMeasures(Weighting w, std::optional<double> from = std::nullopt,
                             double integration_time = mtvv_integration_time);
    // Appends the sample (t, a). The first step fixes the rate the cascade
    // is designed for; a record evaluate() would refuse (a step off the
    // first by more than uniform_step_tolerance, a rate below
    // minimum_sample_rate, a non-finite value, a time not after the last)
    // stays refused.
    void add(double t, double a);
    // The last sample replaced by (t, a): a resumed run's first row at the
    // time of the last one.
    void replace_last(double t, double a);
    // The measures of the samples at t >= from so far, as evaluate() gives
    // them; nullopt before two such samples, or for a refused record.
    [[nodiscard]] std::optional<Measures> value() const;

private:
    struct State {
        std::vector<double> s1, s2;  // each section's transposed direct form II state
        std::size_t samples = 0;     // in the record
        double first_t = 0, last_t = 0;
        double rate = 0;             // 0 until the second sample
        double first_a = 0;          // the first sample, filtered once the rate is known
        bool refused = false;
        // Over the samples at t >= from:
        std::size_t counted = 0;
        double last_weighted = 0;
        double sum2 = 0, sum4 = 0, peak = 0;
        std::deque<double> increments;  // the last window + 1 trapezoid increments of a_w²
        std::size_t increment_count = 0;
        double window_sum = 0, best_window = 0;
    };
    void count(State& s, double weighted) const;

    Weighting weighting_;
    std::optional<double> from_;
    double integration_time_;
    std::vector<Biquad> sections_;
    State state_, before_last_;
};

}  // namespace gravelsim::comfort
