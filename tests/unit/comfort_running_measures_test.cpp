// comfort::RunningMeasures, the ISO 2631-1 measures of a growing record: a
// sine's a_w, VDV and crest factor against their closed forms through the
// analog weighting, and at every prefix of a record the same numbers as
// comfort::evaluate() over that prefix (the batch evaluation the CLI's
// .meas uses), replaced last samples and refused records included.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "gravelsim/comfort/iso2631.hpp"
#include "gravelsim/comfort/running_measures.hpp"

namespace gravelsim::comfort {
namespace {

constexpr double two_pi = 2 * std::numbers::pi;

// 1 kHz samples of a sum of three sines and a start-up step (so that MTVV's
// largest window is not the last one).
std::vector<double> record_times(std::size_t n) {
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) / 1000.0;
    return t;
}

double signal_at(double t) {
    return 0.8 * std::sin(two_pi * 1.3 * t) + 0.5 * std::sin(two_pi * 7.0 * t + 0.4) +
           0.2 * std::sin(two_pi * 31.0 * t) + (t < 0.6 ? 1.5 : 0.0);
}

void expect_same(const Measures& running, const Measures& batch, double t) {
    EXPECT_NEAR(running.aw, batch.aw, 1e-12 * batch.aw) << "t = " << t;
    EXPECT_NEAR(running.vdv, batch.vdv, 1e-12 * batch.vdv) << "t = " << t;
    EXPECT_NEAR(running.crest, batch.crest, 1e-12 * batch.crest) << "t = " << t;
    EXPECT_EQ(running.peak, batch.peak) << "t = " << t;
    EXPECT_NEAR(running.duration, batch.duration, 1e-12) << "t = " << t;
    if (std::isnan(batch.mtvv)) EXPECT_TRUE(std::isnan(running.mtvv)) << "t = " << t;
    else EXPECT_NEAR(running.mtvv, batch.mtvv, 1e-12 * batch.mtvv) << "t = " << t;
}

TEST(RunningMeasures, EveryPrefix_GivesWhatEvaluateGivesForIt) {
    for (std::optional<double> from : {std::optional<double>(), std::optional<double>(0.75)}) {
        RunningMeasures running(Weighting::wk, from);
        const std::vector<double> t = record_times(4001);
        std::vector<double> a;
        for (std::size_t i = 0; i < t.size(); ++i) {
            a.push_back(signal_at(t[i]));
            running.add(t[i], a.back());
            const std::size_t n = i + 1;
            if (n % 250 != 1 && n != 2) continue;
            const auto value = running.value();
            const bool has_two = n >= 2 && (!from || t[i] >= *from + 1e-3);
            ASSERT_EQ(value.has_value(), has_two) << "t = " << t[i];
            if (!value) continue;
            const Evaluation batch = evaluate(std::span(t).first(n), std::span(a).first(n), Weighting::wk, "a", from);
            expect_same(*value, batch.measures, t[i]);
        }
    }
}

TEST(RunningMeasures, SineAfterItsStartUp_IsTheClosedFormThroughTheAnalogWeighting) {
    // a = sin(2π 5 t) at 1 kHz for 8 s, evaluated from 4 s (whole periods):
    // a_w = |Wk(5)|/√2, VDV = |Wk(5)| (3/8 · 4 s)^(1/4), crest √2.
    RunningMeasures running(Weighting::wk, 4.0);
    for (std::size_t i = 0; i <= 8000; ++i) {
        const double t = static_cast<double>(i) / 1000.0;
        running.add(t, std::sin(two_pi * 5.0 * t));
    }
    const auto m = running.value();
    ASSERT_TRUE(m.has_value());
    const double w = magnitude(Weighting::wk, 5.0);
    EXPECT_NEAR(m->aw, w / std::sqrt(2.0), 1e-4 * w);
    EXPECT_NEAR(m->vdv, w * std::pow(3.0 / 8.0 * 4.0, 0.25), 1e-4 * w);
    EXPECT_NEAR(m->crest, std::sqrt(2.0), 1e-4);
    EXPECT_NEAR(m->mtvv, w / std::sqrt(2.0), 2e-2 * w);
}

TEST(RunningMeasures, ReplacedLastSample_IsAsIfItHadBeenAddedSo) {
    RunningMeasures replaced(Weighting::wd), direct(Weighting::wd);
    for (std::size_t i = 0; i < 1500; ++i) {
        const double t = static_cast<double>(i) / 1000.0;
        replaced.add(t, signal_at(t));
        if (i + 1 < 1500) direct.add(t, signal_at(t));
    }
    replaced.replace_last(1.499, 3.0);
    direct.add(1.499, 3.0);
    ASSERT_TRUE(replaced.value() && direct.value());
    EXPECT_EQ(replaced.value()->aw, direct.value()->aw);
    EXPECT_EQ(replaced.value()->mtvv, direct.value()->mtvv);
    EXPECT_EQ(replaced.value()->peak, direct.value()->peak);
}

TEST(RunningMeasures, RecordsEvaluateRefuses_HaveNoValue) {
    RunningMeasures uneven(Weighting::wk), slow(Weighting::wk), non_finite(Weighting::wk);
    for (double t : {0.0, 0.001, 0.002, 0.0035, 0.0045}) uneven.add(t, std::sin(t));
    EXPECT_FALSE(uneven.value().has_value());
    for (std::size_t i = 0; i < 10; ++i) slow.add(static_cast<double>(i) / 200.0, 1.0);  // 200 Hz < 400 Hz
    EXPECT_FALSE(slow.value().has_value());
    non_finite.add(0.0, 0.0);
    non_finite.add(0.001, std::nan(""));
    non_finite.add(0.002, 1.0);
    EXPECT_FALSE(non_finite.value().has_value());
}

}  // namespace
}  // namespace gravelsim::comfort
