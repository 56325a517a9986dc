// TRNOISE and TRRANDOM beside ngspice: the draws come from different
// generators, so the waveforms cannot agree point by point; what both
// define the same way must. The deterministic parts (DC added, PARAM2
// before TD, white noise linear between samples at k NT, values held over
// each TS) agree exactly, and the statistics of both tools' samples agree
// with the distribution and so with each other within sampling error.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/ngspice_runner.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::NgspiceTable;
using test_support::Table;

constexpr const char* netlist = R"(noise sources beside ngspice
.options seed=4
V1 w 0 DC 0.5 TRNOISE(2 1m)
R1 w 0 1k
V2 g 0 DC 0.25 TRRANDOM(2 1m 3m 0.7 2)
R2 g 0 1k
.tran 0.5m 4
.print tran v(w) v(g)
.end
)";

// Values at the given times from a table sampled at (at least) those times.
std::vector<double> at_times(const std::vector<double>& time, const std::vector<double>& values,
                             const std::vector<double>& wanted, double tolerance) {
    std::vector<double> out;
    std::size_t j = 0;
    for (double t : wanted) {
        while (j < time.size() && time[j] < t - tolerance) ++j;
        if (j < time.size() && std::abs(time[j] - t) <= tolerance) out.push_back(values[j]);
    }
    return out;
}

// The value each TRRANDOM interval (3 + k, 4 + k] ms holds, read from the rows
// strictly inside it (all of which must agree).
std::vector<double> held_values(const std::vector<double>& time, const std::vector<double>& values, int intervals) {
    std::vector<double> out;
    std::size_t j = 0;
    for (int k = 0; k < intervals; ++k) {
        const double start = 3e-3 + k * 1e-3, end = start + 1e-3, margin = 1e-9;
        while (j < time.size() && time[j] <= start + margin) ++j;
        bool first = true;
        for (; j < time.size() && time[j] < end - margin; ++j) {
            if (first) out.push_back(values[j]);
            else EXPECT_DOUBLE_EQ(values[j], out.back()) << "not held at t = " << time[j];
            first = false;
        }
    }
    return out;
}

double mean_of(const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v;
    return s / static_cast<double>(x.size());
}

double variance_of(const std::vector<double>& x) {
    const double m = mean_of(x);
    double s = 0;
    for (double v : x) s += (v - m) * (v - m);
    return s / static_cast<double>(x.size() - 1);
}

TEST(NgspiceNoise, SharedDefinitionsAndStatistics_AgreeWithNgspice) {
    auto ng = test_support::run_ngspice(netlist, "0.5m 4 0 0.5m", {"v(w)", "v(g)"});
    if (!ng) GTEST_SKIP() << "ngspice is not installed";
    Table gs = test_support::simulate(netlist);
    const std::vector<double> gt = gs.values("time"), gw = gs.values("v(w)"), gg = gs.values("v(g)");
    const NgspiceTable& n = *ng;

    // t = 0: the DC value for TRNOISE, DC + PARAM2 for TRRANDOM, in both.
    EXPECT_DOUBLE_EQ(n.columns[0][0], 0.5);
    EXPECT_DOUBLE_EQ(gw[0], 0.5);
    EXPECT_DOUBLE_EQ(n.columns[1][0], 2.25);
    EXPECT_DOUBLE_EQ(gg[0], 2.25);
    // Up to TD = 3 ms both hold DC + PARAM2.
    for (std::size_t i = 0; i < n.time.size() && n.time[i] <= 3e-3 * (1 - 1e-9); ++i)
        EXPECT_DOUBLE_EQ(n.columns[1][i], 2.25) << "ngspice at t = " << n.time[i];
    for (std::size_t i = 0; i < gt.size() && gt[i] <= 3e-3 * (1 - 1e-9); ++i)
        EXPECT_DOUBLE_EQ(gg[i], 2.25) << "gravelsim at t = " << gt[i];

    // White-noise samples at k NT, k = 1..4000, and the held draws (read mid-interval).
    std::vector<double> sample_times, mid_times;
    for (int k = 1; k <= 4000; ++k) sample_times.push_back(k * 1e-3);
    for (int k = 4; k < 4000; ++k) mid_times.push_back(k * 1e-3 + 0.5e-3);
    const std::vector<double> nw = at_times(n.time, n.columns[0], sample_times, 1e-12);
    const std::vector<double> gws = at_times(gt, gw, sample_times, 1e-12);
    const std::vector<double> ngm = held_values(n.time, n.columns[1], 3996);
    const std::vector<double> ggm = held_values(gt, gg, 3996);
    ASSERT_GT(nw.size(), 3900u) << "ngspice's time points miss the sample times";
    ASSERT_EQ(gws.size(), 4000u);
    ASSERT_GT(ngm.size(), 3900u);
    ASSERT_EQ(ggm.size(), 3996u);

    // Between samples, both are the straight line through the neighbouring samples.
    const std::vector<double> g_mid_w = at_times(gt, gw, mid_times, 1e-12);
    for (std::size_t i = 0; i + 1 < mid_times.size(); ++i) {
        const double left = gws[static_cast<std::size_t>(3 + i)], right = gws[static_cast<std::size_t>(4 + i)];
        ASSERT_NEAR(g_mid_w[i], 0.5 * (left + right), 1e-9);
    }
    // ngspice's own rows between its samples (where both neighbours are rows).
    int checked = 0;
    for (std::size_t i = 0; i < n.time.size(); ++i) {
        const double t = n.time[i], k = std::floor(t / 1e-3 + 1e-9);
        if (k < 1 || k >= 4000 || std::abs(t - k * 1e-3) < 1e-9) continue;
        const std::vector<double> ends = at_times(n.time, n.columns[0], {k * 1e-3, (k + 1) * 1e-3}, 1e-12);
        if (ends.size() != 2) continue;
        const double w = t / 1e-3 - k;
        ASSERT_NEAR(n.columns[0][i], ends[0] + w * (ends[1] - ends[0]), 1e-9) << "ngspice at t = " << t;
        ++checked;
    }
    EXPECT_GT(checked, 1000);

    // Moments within 4 standard errors of the distribution, for each tool.
    for (const auto* side : {&nw, &gws}) {
        const double n_samples = static_cast<double>(side->size());
        EXPECT_NEAR(mean_of(*side), 0.5, 4 * 2.0 / std::sqrt(n_samples));
        EXPECT_NEAR(variance_of(*side), 4.0, 4 * 4.0 * std::sqrt(2.0 / n_samples));
    }
    for (const auto* side : {&ngm, &ggm}) {
        const double n_samples = static_cast<double>(side->size());
        EXPECT_NEAR(mean_of(*side), 2.25, 4 * 0.7 / std::sqrt(n_samples));
        EXPECT_NEAR(variance_of(*side), 0.49, 4 * 0.49 * std::sqrt(2.0 / n_samples));
    }
    std::printf("[ statistics ] TRNOISE sd: ngspice %.4f, gravelsim %.4f (2); TRRANDOM sd: ngspice %.4f, gravelsim "
                "%.4f (0.7)\n",
                std::sqrt(variance_of(nw)), std::sqrt(variance_of(gws)), std::sqrt(variance_of(ngm)),
                std::sqrt(variance_of(ggm)));
}

}  // namespace
}  // namespace gravelsim
