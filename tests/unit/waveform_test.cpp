#include "gravelsim/circuit/waveform.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/ngspice_runner.hpp"

namespace gravelsim {
namespace {

constexpr double pi = std::numbers::pi;
const TranTiming timing{.tstep = 1e-5, .tstop = 10e-3};

TEST(DcWaveform, IsConstant) {
    auto w = make_dc(2.5);
    EXPECT_EQ(w->value(0), 2.5);
    EXPECT_EQ(w->value(1e3), 2.5);
    EXPECT_TRUE(w->breakpoints(0, 1).empty());
    EXPECT_EQ(w->describe(), "DC 2.5");
}

TEST(AmWaveform, ClosedFormAndDerivativesAfterDelay) {
    // AM(VA VO MF FC TD PHASEC PHASES): ngspice 39 gives both sines PHASES.
    auto w = make_am({2, 0.5, 1e3, 1e4, 1e-4, 30, 60});
    const double p = 60 * pi / 180, wm = 2 * pi * 1e3, wc = 2 * pi * 1e4;
    auto exact = [&](double t) {
        const double tau = t - 1e-4;
        return 2 * (0.5 + std::sin(wm * tau + p)) * std::sin(wc * tau + p);
    };
    EXPECT_EQ(w->value(0.5e-4), 0.0);
    EXPECT_EQ(w->value(1e-4), 0.0);
    for (double t : {1.3e-4, 4.56e-4, 9e-4}) {
        EXPECT_NEAR(w->value(t), exact(t), 1e-13) << t;
        // The first derivative in closed form, the next two as its central
        // differences (their truncation error stays below 1e-5 of them).
        auto slope = [&](double x) {
            const double tau = x - 1e-4;
            return 2 * (wm * std::cos(wm * tau + p) * std::sin(wc * tau + p) +
                        (0.5 + std::sin(wm * tau + p)) * wc * std::cos(wc * tau + p));
        };
        const double h = 1e-8;
        const double d2 = (slope(t + h) - slope(t - h)) / (2 * h);
        const double d3 = (slope(t + h) - 2 * slope(t) + slope(t - h)) / (h * h);
        EXPECT_NEAR(w->derivative(t), slope(t), 1e-12 * std::abs(wc) * 4) << t;
        EXPECT_NEAR(w->higher_derivative(t, 2), d2, 1e-5 * 2 * wc * wc) << t;
        EXPECT_NEAR(w->higher_derivative(t, 3), d3, 1e-3 * 2 * wc * wc * wc) << t;
    }
    EXPECT_EQ(w->breakpoints(0, 1e-3), std::vector<double>{1e-4});
    EXPECT_EQ(w->describe(), "AM(2 0.5 1000 10000 0.0001 30 60)");
    EXPECT_THROW(make_am({2, 0.5, 1e3}), std::invalid_argument);
}

TEST(SinWaveform, ClosedFormAfterDelay) {
    auto w = make_sin({0.5, 2, 1e3, 1e-3, 100, 30}, timing);
    for (double t : {1.1e-3, 2.345e-3, 7e-3}) {
        double tt = t - 1e-3;
        double expected = 0.5 + 2 * std::exp(-tt * 100) * std::sin(2 * pi * 1e3 * tt + 30 * pi / 180);
        EXPECT_NEAR(w->value(t), expected, 1e-14) << t;
    }
}

TEST(SinWaveform, HoldsPhaseValueUntilDelayEnds) {
    auto w = make_sin({1, 2, 1e3, 2e-3, 0, 30}, timing);
    EXPECT_NEAR(w->value(0), 2.0, 1e-15);
    EXPECT_NEAR(w->value(2e-3), 2.0, 1e-15);
    EXPECT_NEAR(w->value(-1), 2.0, 1e-15);
}

TEST(SinWaveform, FrequencyDefaultsToOneOverTstop) {
    // Absent and explicit 0 both mean 1/tstop in ngspice.
    for (const auto& args : {std::vector<double>{0, 1}, std::vector<double>{0, 1, 0}}) {
        auto w = make_sin(args, timing);
        EXPECT_NEAR(w->value(2.5e-3), 1.0, 1e-15);
        EXPECT_NEAR(w->value(7.5e-3), -1.0, 1e-15);
    }
}

TEST(SinWaveform, NegativeDelayShiftsEarlier) {
    auto w = make_sin({0, 1, 100, -1e-3}, timing);
    EXPECT_NEAR(w->value(0), std::sin(2 * pi * 100 * 1e-3), 1e-15);
}

TEST(SinWaveform, BreakpointOnlyAtPositiveDelay) {
    EXPECT_EQ(make_sin({0, 1, 50, 2e-3}, timing)->breakpoints(0, 10e-3), std::vector<double>{2e-3});
    EXPECT_TRUE(make_sin({0, 1, 50, 2e-3}, timing)->breakpoints(3e-3, 10e-3).empty());
    EXPECT_TRUE(make_sin({0, 1, 50}, timing)->breakpoints(0, 10e-3).empty());
}

TEST(SinWaveform, DescribeShowsArgumentsAsWritten) {
    EXPECT_EQ(make_sin({0, 1, 50}, timing)->describe(), "SIN(0 1 50)");
    EXPECT_EQ(make_sin({0.5, -2, 1e3, 0.001}, timing)->describe(), "SIN(0.5 -2 1000 0.001)");
}

TEST(PulseWaveform, CornersOfOnePulse) {
    // V1 V2 TD TR TF PW PER
    auto w = make_pulse({1, 5, 1e-3, 1e-3, 2e-3, 3e-3, 10e-3}, timing);
    EXPECT_EQ(w->value(0), 1);
    EXPECT_EQ(w->value(1e-3), 1);
    EXPECT_NEAR(w->value(1.5e-3), 3, 1e-12);
    EXPECT_EQ(w->value(2e-3), 5);
    EXPECT_EQ(w->value(5e-3), 5);
    EXPECT_NEAR(w->value(6e-3), 3, 1e-12);
    EXPECT_EQ(w->value(7e-3), 1);
    EXPECT_EQ(w->value(9e-3), 1);
}

TEST(PulseWaveform, ZeroOrMissingTimesTakeTranDefaults) {
    // TR = TF = tstep, PW = PER = tstop.
    for (const auto& args : {std::vector<double>{0, 1, 1e-3}, std::vector<double>{0, 1, 1e-3, 0, 0, 0, 0}}) {
        auto w = make_pulse(args, timing);
        EXPECT_NEAR(w->value(1e-3 + 0.5e-5), 0.5, 1e-9);
        EXPECT_EQ(w->value(1e-3 + 1e-5), 1);
        EXPECT_EQ(w->value(9.99e-3), 1);
        EXPECT_EQ(make_pulse(args, timing)->breakpoints(0, 10e-3),
                  (std::vector<double>{1e-3, 1e-3 + 1e-5}));
    }
}

TEST(PulseWaveform, RepeatsEveryPeriod) {
    auto w = make_pulse({0, 1, 0, 1e-4, 1e-4, 3e-4, 1e-3}, timing);
    for (int k = 0; k < 9; ++k) {
        double base = k * 1e-3;
        EXPECT_NEAR(w->value(base + 0.5e-4), 0.5, 1e-9) << k;
        EXPECT_EQ(w->value(base + 2e-4), 1) << k;
        EXPECT_EQ(w->value(base + 8e-4), 0) << k;
    }
}

TEST(PulseWaveform, OverlongPulseIsCutAtPeriodButNotAtExactlyOnePeriod) {
    // TR+PW+TF = 1.8 ms > PER = 1 ms; ngspice wraps only once time exceeds PER.
    auto w = make_pulse({0, 5, 0, 0.5e-3, 0.5e-3, 0.8e-3, 1e-3}, timing);
    EXPECT_EQ(w->value(1e-3), 5);
    EXPECT_NEAR(w->value(1.2e-3), 2, 1e-9);
    EXPECT_EQ(w->value(2e-3), 0);
}

TEST(PulseWaveform, PulseCountStopsTrainStrictlyAfterNPeriods) {
    auto w = make_pulse({1, 5, 0, 1e-3, 1e-3, 2e-3, 4e-3, 0.5}, timing);
    EXPECT_EQ(w->value(2e-3), 5);
    EXPECT_EQ(w->value(std::nextafter(2e-3, 1.0)), 1);
    auto two = make_pulse({0, 1, 0, 1e-4, 1e-4, 1e-4, 1e-3, 2}, timing);
    EXPECT_EQ(two->value(1.15e-3), 1);
    EXPECT_EQ(two->value(2.15e-3), 0);
    EXPECT_EQ(two->value(5.15e-3), 0);
}

TEST(PulseWaveform, BreakpointsAtEveryCornerInWindow) {
    auto w = make_pulse({0, 1, 1e-3, 1e-4, 2e-4, 3e-4, 2e-3}, timing);
    auto corners_of = [](int k) {
        double base = 1e-3 + k * 2e-3;
        return std::vector<double>{base, base + 1e-4, base + (1e-4 + 3e-4), base + (1e-4 + 3e-4 + 2e-4)};
    };
    std::vector<double> expected;
    for (int k = 0; k < 5; ++k)
        for (double t : corners_of(k))
            if (t <= 10e-3) expected.push_back(t);
    EXPECT_EQ(w->breakpoints(0, 10e-3), expected);
    EXPECT_EQ(w->breakpoints(4e-3, 6e-3), corners_of(2));
}

TEST(PulseWaveform, BreakpointsStopWithPulseCount) {
    auto w = make_pulse({0, 1, 0, 1e-4, 1e-4, 1e-4, 1e-3, 2}, timing);
    auto points = w->breakpoints(0, 10e-3);
    ASSERT_FALSE(points.empty());
    EXPECT_EQ(points.back(), 2e-3);
    EXPECT_EQ(points.size(), 9u);  // 4 corners in each of 2 periods, then the cut-off
}

TEST(PulseWaveform, DescribeShowsArgumentsAsWritten) {
    EXPECT_EQ(make_pulse({0, 5, 1e-6}, timing)->describe(), "PULSE(0 5 1e-06)");
}

TEST(PwlWaveform, InterpolatesAndHoldsEnds) {
    auto w = make_pwl({1e-3, 1, 2e-3, 3, 4e-3, -1});
    EXPECT_EQ(w->value(0), 1);
    EXPECT_EQ(w->value(1e-3), 1);
    EXPECT_NEAR(w->value(1.5e-3), 2, 1e-12);
    EXPECT_EQ(w->value(2e-3), 3);
    EXPECT_NEAR(w->value(3e-3), 1, 1e-12);
    EXPECT_EQ(w->value(4e-3), -1);
    EXPECT_EQ(w->value(1), -1);
}

TEST(PwlWaveform, VerticalStepTakesEarlierValueAtTheStep) {
    auto w = make_pwl({0, 0, 1e-3, 1, 1e-3, 3, 2e-3, 0});
    EXPECT_EQ(w->value(1e-3), 1);
    // Within 3 ulps of the step time counts as the step itself, as in ngspice.
    EXPECT_EQ(w->value(std::nextafter(1e-3, 1.0)), 1);
    EXPECT_NEAR(w->value(1e-3 * (1 + 1e-12)), 3, 1e-6);
    EXPECT_NEAR(w->value(1.5e-3), 1.5, 1e-12);
}

TEST(PwlWaveform, SinglePointIsConstant) {
    auto w = make_pwl({1e-3, 4});
    EXPECT_EQ(w->value(0), 4);
    EXPECT_EQ(w->value(1), 4);
}

TEST(PwlWaveform, BreakpointsAtDistinctPointsInWindow) {
    auto w = make_pwl({0, 0, 1e-3, 1, 1e-3, 3, 2e-3, 0, 20e-3, 1});
    EXPECT_EQ(w->breakpoints(0, 10e-3), (std::vector<double>{0, 1e-3, 2e-3}));
    EXPECT_EQ(w->breakpoints(0.5e-3, 1.5e-3), std::vector<double>{1e-3});
}

TEST(CheckWaveformArgs, AcceptsGoodLists) {
    EXPECT_EQ(check_waveform_args("sin", {0, 1}), "");
    EXPECT_EQ(check_waveform_args("SIN", {0, 1, 50, -1e-3, -5, 90}), "");
    EXPECT_EQ(check_waveform_args("pulse", {0, 1, -1e-3, 0, 0, 0, 0, 3}), "");
    EXPECT_EQ(check_waveform_args("pwl", {0, 0, 1, 1, 1, 2}), "");
}

TEST(CheckWaveformArgs, ReportsWrongCounts) {
    EXPECT_EQ(check_waveform_args("sin", {0}), "SIN needs at least 2 values (VO VA FREQ TD THETA PHASE), got 1");
    EXPECT_EQ(check_waveform_args("sin", {0, 1, 2, 3, 4, 5, 6}),
              "SIN takes at most 6 values (VO VA FREQ TD THETA PHASE), got 7");
    EXPECT_EQ(check_waveform_args("pulse", {}), "PULSE needs at least 2 values (V1 V2 TD TR TF PW PER NP), got 0");
    EXPECT_EQ(check_waveform_args("pulse", std::vector<double>(9, 1.0)),
              "PULSE takes at most 8 values (V1 V2 TD TR TF PW PER NP), got 9");
    EXPECT_EQ(check_waveform_args("pwl", {0, 1, 2}), "PWL needs pairs of values, got 3");
    EXPECT_EQ(check_waveform_args("pwl", {}), "PWL needs at least one time-value pair");
}

TEST(CheckWaveformArgs, ReportsBadValues) {
    EXPECT_EQ(check_waveform_args("pulse", {0, 1, 0, -1e-3}), "PULSE TR must not be negative, got -0.001");
    EXPECT_EQ(check_waveform_args("pulse", {0, 1, 0, 0, 0, 0, -2}), "PULSE PER must not be negative, got -2");
    EXPECT_EQ(check_waveform_args("pulse", {0, 1, 0, 0, 0, 0, 1, -1}), "PULSE NP must not be negative, got -1");
    EXPECT_EQ(check_waveform_args("pwl", {0, 0, 2e-3, 1, 1e-3, 2}),
              "PWL times must not decrease: t3=0.001 < t2=0.002");
    EXPECT_EQ(check_waveform_args("sin", {0, NAN}), "SIN value 2 is not a finite number (nan)");
    EXPECT_EQ(check_waveform_args("puls", {0, 1}), "unknown waveform 'puls' (did you mean 'pulse'?)");
}

TEST(MakeWaveform, RejectsMalformedArguments) {
    EXPECT_THROW(make_sin({1}, timing), std::invalid_argument);
    EXPECT_THROW(make_pulse({0, 1, 0, -1}, timing), std::invalid_argument);
    EXPECT_THROW(make_pwl({0, 1, 2}), std::invalid_argument);
}

// ngspice is the reference: each source drives a resistor, so the node
// voltage is the source value at every time point ngspice chose.
TEST(WaveformVsNgspice, ValuesMatchAtNgspiceTimePoints) {
    const TranTiming tran{.tstep = 1e-6, .tstop = 5e-3};
    struct Case {
        std::string card;
        WaveformPtr ours;
        // ngspice adds no step at a pulse-count cut-off and loses track of
        // later corners after a pulse outlasting its period or a PWL vertical
        // step; elsewhere it steps exactly onto every corner we list.
        bool ngspice_steps_on_our_breakpoints = true;
    };
    const std::vector<Case> cases = {
        {"SIN(0.5 2 1k 0.3m 200 45)", make_sin({0.5, 2, 1e3, 0.3e-3, 200, 45}, tran)},
        {"SIN(0 1)", make_sin({0, 1}, tran)},
        {"SIN(1 -1 3k -0.1m 0 -30)", make_sin({1, -1, 3e3, -0.1e-3, 0, -30}, tran)},
        {"PULSE(0 5 0.1m 0 0 0.2m 1m)", make_pulse({0, 5, 0.1e-3, 0, 0, 0.2e-3, 1e-3}, tran)},
        {"PULSE(-1 3 0.2m 0.1m 0.2m 0.3m 0.8m 3)", make_pulse({-1, 3, 0.2e-3, 0.1e-3, 0.2e-3, 0.3e-3, 0.8e-3, 3}, tran),
         false},
        {"PULSE(0 5 0 0.5m 0.5m 0.8m 1m)", make_pulse({0, 5, 0, 0.5e-3, 0.5e-3, 0.8e-3, 1e-3}, tran), false},
        {"PULSE(1 2 0.1m 1m 1m 1m 4m 0.3)", make_pulse({1, 2, 0.1e-3, 1e-3, 1e-3, 1e-3, 4e-3, 0.3}, tran), false},
        {"PULSE(0 1)", make_pulse({0, 1}, tran)},
        {"PULSE(2 -2 -0.3m 0.1m 0.1m 0.2m 0.7m)", make_pulse({2, -2, -0.3e-3, 0.1e-3, 0.1e-3, 0.2e-3, 0.7e-3}, tran)},
        {"PWL(0.1m 1 1m 3 1m -2 2m 0.5 4m 0.5 4.5m 7)",
         make_pwl({0.1e-3, 1, 1e-3, 3, 1e-3, -2, 2e-3, 0.5, 4e-3, 0.5, 4.5e-3, 7}), false},
        {"PWL(0 -1 0.7m 2 1.9m 2 3.3m -4)", make_pwl({0, -1, 0.7e-3, 2, 1.9e-3, 2, 3.3e-3, -4})},
    };
    std::string netlist = "waveform cross-check\n";
    std::vector<std::string> vectors;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        std::string n = std::to_string(i + 1);
        netlist += "V" + n + " " + n + " 0 " + cases[i].card + "\n";
        netlist += "R" + n + " " + n + " 0 1k\n";
        vectors.push_back("v(" + n + ")");
    }
    auto table = test_support::run_ngspice(netlist, "1u 5m", vectors);
    if (!table) GTEST_SKIP() << "ngspice not installed";
    ASSERT_GT(table->time.size(), 1000u);
    for (std::size_t j = 0; j < cases.size(); ++j) {
        double worst = 0;
        double worst_t = 0;
        for (std::size_t i = 0; i < table->time.size(); ++i) {
            double t = table->time[i];
            double err = std::abs(cases[j].ours->value(t) - table->columns[j][i]);
            if (err > worst) {
                worst = err;
                worst_t = t;
            }
        }
        EXPECT_LE(worst, 1e-9) << cases[j].card << " worst at t=" << worst_t;

        if (!cases[j].ngspice_steps_on_our_breakpoints) continue;
        for (double b : cases[j].ours->breakpoints(0, tran.tstop)) {
            auto it = std::lower_bound(table->time.begin(), table->time.end(), b);
            double gap = std::numeric_limits<double>::infinity();
            if (it != table->time.end()) gap = *it - b;
            if (it != table->time.begin()) gap = std::min(gap, b - *std::prev(it));
            EXPECT_LE(gap, 1e-15) << cases[j].card << ": ngspice has no time point at breakpoint " << b;
        }
    }
}

TEST(NgspiceRunner, ReportsFailures) {
    if (!test_support::find_ngspice()) GTEST_SKIP() << "ngspice not installed";
    EXPECT_THROW(test_support::run_ngspice("bad\nV1 1 0 SIN(1)\nR1 1 0 1k\n.end\n", "1u 1m", {"v(1)"}),
                 std::runtime_error);
}

}  // namespace
}  // namespace gravelsim
