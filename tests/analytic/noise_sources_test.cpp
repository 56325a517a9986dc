// TRNOISE and TRRANDOM against the distributions they define (moments of
// many samples, within a few standard errors) and against their exact
// shapes: linear between white-noise samples, held values between random
// draws, PARAM2 before TD, the DC value added. A random input through an RC
// follows the exact piecewise solution, and runs are reproducible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::simulate;
using test_support::Table;

struct Moments {
    double mean = 0, variance = 0, min = INFINITY, max = -INFINITY;
};

Moments moments(const std::vector<double>& x) {
    Moments m;
    for (double v : x) {
        m.mean += v;
        m.min = std::min(m.min, v);
        m.max = std::max(m.max, v);
    }
    m.mean /= static_cast<double>(x.size());
    for (double v : x) m.variance += (v - m.mean) * (v - m.mean);
    m.variance /= static_cast<double>(x.size() - 1);
    return m;
}

// Rows k = 1..n of a column sampled once per interval (row k inside interval k).
std::vector<double> per_interval(const Table& t, const std::string& column, std::size_t first) {
    std::vector<double> v = t.values(column);
    return {v.begin() + static_cast<std::ptrdiff_t>(first), v.end()};
}

constexpr int samples = 20000;

std::string sources_netlist(const std::string& seed_line, const std::string& extra = "") {
    // Rows on the sample times of TRNOISE (1 ms) and inside each TRRANDOM
    // interval (the rows at k ms see the value of the interval ending there).
    return "noise sources\n" + seed_line + "\n" + extra +
           "V1 w 0 DC 0.5 TRNOISE(2 1m)\n"
           "R1 w 0 1k\n"
           "V2 u 0 TRRANDOM(1 1m 0 3 1)\n"
           "R2 u 0 1k\n"
           "V3 g 0 TRRANDOM(2 1m 0 0.7 -2)\n"
           "R3 g 0 1k\n"
           "V4 e 0 TRRANDOM(3 1m 0 0.25 0)\n"
           "R4 e 0 1k\n"
           "I5 0 p TRRANDOM(4 1m 0 4.5 0)\n"
           "R5 p 0 1\n"
           ".tran 1m 20\n"
           ".print tran v(w) v(u) v(g) v(e) v(p)\n"
           ".end\n";
}

TEST(NoiseSources, Moments_MatchTheirDistributions) {
    Table t = simulate(sources_netlist(".options seed=3"));
    ASSERT_EQ(t.rows.size(), static_cast<std::size_t>(samples + 1));
    // Standard errors: mean sigma/sqrt(n), variance about sigma^2 sqrt(2/n) (4 of them allowed).
    const double n = samples, k = 4.0;
    Moments w = moments(per_interval(t, "v(w)", 1));
    EXPECT_NEAR(w.mean, 0.5, k * 2.0 / std::sqrt(n));
    EXPECT_NEAR(w.variance, 4.0, k * 4.0 * std::sqrt(2.0 / n));
    Moments u = moments(per_interval(t, "v(u)", 1));  // uniform on [-3, 3] + 1
    EXPECT_NEAR(u.mean, 1.0, k * std::sqrt(3.0) / std::sqrt(n));
    EXPECT_NEAR(u.variance, 3.0, k * 3.0 * std::sqrt(0.8 / n));
    EXPECT_GE(u.min, -2.0);
    EXPECT_LE(u.max, 4.0);
    EXPECT_LT(u.min, -1.99);
    EXPECT_GT(u.max, 3.99);
    Moments g = moments(per_interval(t, "v(g)", 1));
    EXPECT_NEAR(g.mean, -2.0, k * 0.7 / std::sqrt(n));
    EXPECT_NEAR(g.variance, 0.49, k * 0.49 * std::sqrt(2.0 / n));
    Moments e = moments(per_interval(t, "v(e)", 1));  // exponential: mean = deviation = 0.25
    EXPECT_NEAR(e.mean, 0.25, k * 0.25 / std::sqrt(n));
    EXPECT_NEAR(e.variance, 0.0625, k * 0.0625 * std::sqrt(8.0 / n));
    EXPECT_GE(e.min, 0.0);
    std::vector<double> p = per_interval(t, "v(p)", 1);  // Poisson(4.5) counts
    Moments pm = moments(p);
    EXPECT_NEAR(pm.mean, 4.5, k * std::sqrt(4.5 / n));
    EXPECT_NEAR(pm.variance, 4.5, k * 4.5 * std::sqrt((2.0 + 1.0 / 4.5) / n));
    for (double v : p) ASSERT_NEAR(v, std::round(v), 1e-9);
    // P(0) = exp(-4.5): about 222 of 20000.
    const auto zeros = static_cast<double>(std::count_if(p.begin(), p.end(), [](double v) { return std::abs(v) < 0.5; }));
    EXPECT_NEAR(zeros / n, std::exp(-4.5), k * std::sqrt(std::exp(-4.5) / n));
    // Successive white-noise samples are independent.
    std::vector<double> ws = per_interval(t, "v(w)", 1);
    double lag = 0;
    for (std::size_t i = 1; i < ws.size(); ++i) lag += (ws[i] - 0.5) * (ws[i - 1] - 0.5);
    EXPECT_NEAR(lag / (n - 1) / 4.0, 0.0, k / std::sqrt(n));
    std::printf("[ statistics ] TRNOISE rms %.4f (2), uniform var %.4f (3), Gaussian sd %.4f (0.7), exponential mean "
                "%.4f (0.25), Poisson mean %.4f var %.4f (4.5)\n",
                std::sqrt(w.variance), u.variance, std::sqrt(g.variance), e.mean, pm.mean, pm.variance);
}

TEST(NoiseSources, Shapes_LinearBetweenSamplesHeldBetweenDraws) {
    // Rows every 0.25 ms: white noise linear between its 1 ms samples,
    // starting from the DC value; TRRANDOM PARAM2 until TD, then held.
    Table t = simulate(R"(noise shapes
V1 w 0 DC 0.5 TRNOISE(2 1m)
R1 w 0 1k
V2 r 0 DC 0.25 TRRANDOM(2 1m 3m 0.5 2)
R2 r 0 1k
.tran 0.25m 40m
.print tran v(w) v(r)
.end
)");
    std::vector<double> time = t.values("time"), w = t.values("v(w)"), r = t.values("v(r)");
    ASSERT_EQ(time.size(), 161u);
    EXPECT_DOUBLE_EQ(w[0], 0.5);
    for (std::size_t k = 0; k + 4 < time.size(); k += 4) {
        for (int j = 1; j < 4; ++j)
            EXPECT_NEAR(w[k + j], w[k] + (w[k + 4] - w[k]) * j / 4.0, 1e-12) << "t = " << time[k + j];
    }
    for (std::size_t k = 0; k < time.size(); ++k) {
        if (time[k] <= 3e-3 + 1e-12) {
            EXPECT_DOUBLE_EQ(r[k], 2.25) << "before TD, t = " << time[k];
            continue;
        }
        // Rows in (3 + m, 3 + m + 1] ms share one value.
        const std::size_t first = 12 + 4 * static_cast<std::size_t>((k - 13) / 4) + 1;
        EXPECT_DOUBLE_EQ(r[k], r[first]) << "t = " << time[k];
    }
    EXPECT_NE(r[13], r[17]);
}

TEST(NoiseSources, Runs_AreReproducibleAndSeedsIndependent) {
    Table a = simulate(sources_netlist(".options seed=11"));
    Table b = simulate(sources_netlist(".options seed=11"));
    Table c = simulate(sources_netlist(".options seed=12"));
    // Another source added (before the others on the card list) leaves their draws as they were.
    Table d = simulate(sources_netlist(".options seed=11", "V9 z 0 TRNOISE(1 0.1m)\nR9 z 0 1\n"));
    for (const char* column : {"v(w)", "v(u)", "v(g)", "v(e)", "v(p)"}) {
        EXPECT_EQ(a.values(column), b.values(column)) << column;
        EXPECT_EQ(a.values(column), d.values(column)) << column;
        EXPECT_NE(a.values(column), c.values(column)) << column;
    }
    Table unseeded = simulate(sources_netlist(""));
    Table seed1 = simulate(sources_netlist(".options seed=1"));
    EXPECT_EQ(unseeded.values("v(w)"), seed1.values("v(w)"));  // the default seed is 1
}

// A random voltage held for each 1 ms interval into an RC (tau = 0.4 ms):
// over interval k, v(out) relaxes towards v(in)_k exactly exponentially
// (the draws switch at each TS, so each switch is a restart of the integrator).
TEST(NoiseSources, RandomInputIntoRc_FollowsTheExactPiecewiseSolution) {
    Table t = simulate(R"(random steps into an RC
.options seed=5
V1 in 0 TRRANDOM(2 1m 0 1 0)
R1 in out 1k
C1 out 0 0.4u
.tran 0.1m 50m
.print tran v(in) v(out)
.end
)");
    std::vector<double> time = t.values("time"), vin = t.values("v(in)"), vout = t.values("v(out)");
    ASSERT_EQ(time.size(), 501u);
    const double tau = 0.4e-3;
    // The operating point: the capacitor charged to the first draw.
    double exact = vin[0], worst = std::abs(vout[0] - vin[0]), peak = std::abs(vin[0]);
    for (std::size_t k = 1; k < time.size(); ++k) {
        // Row k ends the 0.1 ms piece after row k-1, which lies within one interval.
        const double target = vin[k];
        exact = target + (exact - target) * std::exp(-(time[k] - time[k - 1]) / tau);
        worst = std::max(worst, std::abs(vout[k] - exact));
        peak = std::max(peak, std::abs(exact));
    }
    std::printf("[ accuracy ] TRRANDOM into RC: %.3g of peak\n", worst / peak);
    EXPECT_LT(worst / peak, 1e-4);
}

}  // namespace
}  // namespace gravelsim
