// PWL and PULSE corners: an RC driven by a piecewise-linear voltage has an
// exact piecewise solution (a sum of ramp responses, one per change of slope).
// The integrator stops on every corner, so the rows at and just after a
// corner match that solution as closely as any other row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::max_abs_difference;
using test_support::peak_abs;
using test_support::simulate;
using test_support::Table;

using Corners = std::vector<std::pair<double, double>>;  // (time, value), times increasing

// Unit-ramp response of y' = (u - y)/tau from rest.
double ramp_response(double t, double tau) { return t <= 0 ? 0.0 : t + tau * std::expm1(-t / tau); }

// The input: constant before the first corner and after the last, linear between.
double input(const Corners& c, double t) {
    if (t <= c.front().first) return c.front().second;
    for (std::size_t k = 0; k + 1 < c.size(); ++k) {
        if (t <= c[k + 1].first) {
            double s = (c[k + 1].second - c[k].second) / (c[k + 1].first - c[k].first);
            return c[k].second + s * (t - c[k].first);
        }
    }
    return c.back().second;
}

// The RC's output for that input, starting settled at the first value:
// the first value plus one ramp response per change of slope.
double rc_response(const Corners& c, double tau, double t) {
    double y = c.front().second, slope = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        double next = k + 1 < c.size() ? (c[k + 1].second - c[k].second) / (c[k + 1].first - c[k].first) : 0.0;
        y += (next - slope) * ramp_response(t - c[k].first, tau);
        slope = next;
    }
    return y;
}

struct EdgeErrors {
    double all_rows = 0;      // v(out), every row
    double at_corners = 0;    // v(out), rows at and right after each corner
    double input_rows = 0;    // v(in) against the source function
};

EdgeErrors compare(const Table& table, const Corners& corners, double tau, double tstep) {
    std::vector<double> t = table.values("time"), vout = table.values("v(out)"), vin = table.values("v(in)");
    std::vector<double> exact_out, exact_in;
    for (double x : t) {
        exact_out.push_back(rc_response(corners, tau, x));
        exact_in.push_back(input(corners, x));
    }
    const double peak = peak_abs(exact_out);
    EdgeErrors e;
    e.all_rows = max_abs_difference(vout, exact_out) / peak;
    e.input_rows = max_abs_difference(vin, exact_in) / peak_abs(exact_in);
    for (const auto& [tc, v] : corners) {
        // The row at the corner (if on the grid) and the first two after it.
        for (std::size_t k = 0; k < t.size(); ++k) {
            if (t[k] >= tc - 1e-3 * tstep && t[k] <= tc + 2.001 * tstep)
                e.at_corners = std::max(e.at_corners, std::abs(vout[k] - exact_out[k]) / peak);
        }
    }
    return e;
}

// Corners on the 10 us grid (0.5, 1.5, 2.2, 3 ms) and one between rows (3.3705 ms).
const Corners pwl_corners = {{0, 0}, {0.5e-3, 1}, {1.5e-3, 1}, {2.2e-3, -0.5}, {3e-3, -0.5}, {3.3705e-3, 0.8}};

std::string pwl_netlist(const std::string& options) {
    return R"(RC driven by a PWL ramp
V1 in 0 PWL(0 0 0.5m 1 1.5m 1 2.2m -0.5 3m -0.5 3.3705m 0.8)
R1 in out 1k
C1 out 0 0.5u
.tran 10u 5m
)" + options + R"(
.print tran v(in) v(out)
.end
)";
}

TEST(AnalyticEdges, PwlClosedForm_IsContinuousAndSettles) {
    const double tau = 0.5e-3;
    // Continuity at each corner and the settled value long after the last one.
    for (const auto& [tc, v] : pwl_corners) {
        EXPECT_NEAR(rc_response(pwl_corners, tau, tc * (1 - 1e-12)), rc_response(pwl_corners, tau, tc), 1e-10);
    }
    EXPECT_NEAR(rc_response(pwl_corners, tau, 0.1), 0.8, 1e-12);
    // y' = (u - y)/tau between corners.
    const double h = 1e-9, t = 1.234e-3;
    double dy = (rc_response(pwl_corners, tau, t + h) - rc_response(pwl_corners, tau, t - h)) / (2 * h);
    EXPECT_NEAR(dy * tau, input(pwl_corners, t) - rc_response(pwl_corners, tau, t), 1e-6);
}

TEST(AnalyticEdges, PwlRampIntoRc_CornersMatchClosedForm) {
    Table table = simulate(pwl_netlist(""));
    ASSERT_EQ(table.rows.size(), 501u);
    EdgeErrors e = compare(table, pwl_corners, 0.5e-3, 10e-6);
    std::printf("[ accuracy ] PWL into RC (default): v(out) %.3g of peak over all rows, %.3g at/after corners; "
                "v(in) %.3g\n",
                e.all_rows, e.at_corners, e.input_rows);
    EXPECT_LT(e.all_rows, 1e-4);
    EXPECT_LT(e.at_corners, 1e-4);
    // The source node is algebraic: exact up to the Newton tolerance vntol sets.
    EXPECT_LT(e.input_rows, 1e-6);
}

TEST(AnalyticEdges, PwlRampIntoRc_TightTolerances_CornersMatchClosedForm) {
    Table table = simulate(pwl_netlist(".options reltol=1e-6 abstol=1e-12"));
    ASSERT_EQ(table.rows.size(), 501u);
    EdgeErrors e = compare(table, pwl_corners, 0.5e-3, 10e-6);
    std::printf("[ accuracy ] PWL into RC (tight): v(out) %.3g of peak over all rows, %.3g at/after corners; "
                "v(in) %.3g\n",
                e.all_rows, e.at_corners, e.input_rows);
    // reltol no longer limits here: vntol (1 uV, unchanged) does.
    EXPECT_LT(e.all_rows, 1e-5);
    EXPECT_LT(e.at_corners, 1e-5);
    EXPECT_LT(e.input_rows, 1e-9);
}

TEST(AnalyticEdges, PulseTrainIntoRc_CornersMatchClosedForm) {
    // PULSE(0 1 0.2m 0.1m 0.3m 0.5m 2m 2): two trapezoids, then flat at 0.
    const Corners corners = {{0, 0},        {0.2e-3, 0}, {0.3e-3, 1}, {0.8e-3, 1}, {1.1e-3, 0},
                             {2.2e-3, 0},   {2.3e-3, 1}, {2.8e-3, 1}, {3.1e-3, 0}};
    Table table = simulate(R"(RC driven by a pulse train
V1 in 0 PULSE(0 1 0.2m 0.1m 0.3m 0.5m 2m 2)
R1 in out 1k
C1 out 0 0.2u
.tran 10u 5m
.print tran v(in) v(out)
.end
)");
    ASSERT_EQ(table.rows.size(), 501u);
    EdgeErrors e = compare(table, corners, 0.2e-3, 10e-6);
    std::printf("[ accuracy ] PULSE into RC (default): v(out) %.3g of peak over all rows, %.3g at/after corners; "
                "v(in) %.3g\n",
                e.all_rows, e.at_corners, e.input_rows);
    EXPECT_LT(e.all_rows, 1e-4);
    EXPECT_LT(e.at_corners, 1e-4);
    EXPECT_LT(e.input_rows, 1e-6);
}

// A PULSE current source injected between two series inductors (L1 to
// ground, L2 + L3 up to node 2, R1 || R2 from the 5.605 V source): one
// state, the loop current i, with V1 - R i = (L1 + L2 + L3) i' + L1 I1'.
// Between corners I1' is constant, so i relaxes exponentially towards
// (V1 - L1 I1') / R. v(2) = V1 - R i is a few millivolts beside 5.6 V.
// difftest seed 11107: at each restart on a corner and on each step ending
// on one the sources' slope was read on the wrong side of the corner
// (rounding puts TD + TR inside the rise), the first steps failed their
// error test and the run went on at first order: v(2) 4.5e-3 of its peak off.
TEST(AnalyticEdges, PulseCurrentIntoInductorCutset_SmallNodeMatchesClosedForm) {
    const double v1 = 5.605, r = 1.0 / (1.0 / 163.3 + 1.0 / 1561.0), l1 = 0.09778, lt = l1 + 0.04235 + 0.8181;
    const double td = 8.647e-5, tr = 5.565e-7, tf = 2.435e-6, pw = 8.93e-5, per = 2.16e-4, a = -5.111e-4;
    Table table = simulate(R"(pulse current into an inductor cutset
V1 1 0 DC 5.605
R1 1 2 163.3
R2 2 1 1561
I1 0 3 DC 0 PULSE(0 -0.5111m 86.47u 0.5565u 2.435u 89.3u 216u)
L1 3 0 0.09778
L2 2 4 0.04235
L3 4 3 0.8181
.tran 7.14989u 3.339m
.print tran v(2)
.end
)");
    // The slope of I1 on each piece, and the pieces' starts.
    std::vector<std::pair<double, double>> pieces = {{0.0, 0.0}};
    for (double base = td; base < 3.339e-3; base += per) {
        pieces.emplace_back(base, a / tr);
        pieces.emplace_back(base + tr, 0.0);
        pieces.emplace_back(base + tr + pw, -a / tf);
        pieces.emplace_back(base + tr + pw + tf, 0.0);
    }
    const double tau = lt / r;
    auto current = [&](double t) {
        double i = v1 / r;  // the operating point: I1 = 0, the inductors shorts
        for (std::size_t k = 0; k < pieces.size() && pieces[k].first < t; ++k) {
            const double end = k + 1 < pieces.size() ? std::min(pieces[k + 1].first, t) : t;
            const double target = (v1 - l1 * pieces[k].second) / r;
            i = target + (i - target) * std::exp(-(end - pieces[k].first) / tau);
        }
        return i;
    };
    std::vector<double> exact;
    for (double t : table.values("time")) exact.push_back(v1 - r * current(t));
    const double err = max_abs_difference(table.values("v(2)"), exact) / peak_abs(exact);
    std::printf("[ accuracy ] PULSE current into an inductor cutset: v(2) %.3g of peak\n", err);
    EXPECT_LT(err, 1e-4);  // 7.1e-7 measured
}

// A PWL with two points at one time is a step (ngspice reads it so, with a
// warning). Into an RC, a voltage step and a current step each give
// y = Y (1 - exp(-(t - 1 ms)/tau)) after it. The restart at the corner must
// start from the value after the step: read at the corner itself, the source
// row disagreed with the source just after it and the first step failed its
// error test down to hmin.
TEST(AnalyticEdges, PwlStepIntoRc_MatchesClosedForm) {
    Table table = simulate(R"(steps from PWL sources into RC
V1 a 0 PWL(0 0 1m 0 1m 1 5m 1)
R1 a b 1k
C1 b 0 1u
I1 0 c PWL(0 0 1m 0 1m 2m 5m 2m)
R2 c 0 1k
C2 c 0 0.5u
.tran 10u 4m
.print tran v(a) v(b) v(c)
.end
)");
    ASSERT_EQ(table.rows.size(), 401u);
    std::vector<double> exact_a, exact_b, exact_c;
    for (double t : table.values("time")) {
        const bool after = t > 1e-3 * (1 + 1e-12);
        exact_a.push_back(after ? 1.0 : 0.0);
        exact_b.push_back(after ? -std::expm1(-(t - 1e-3) / 1e-3) : 0.0);
        exact_c.push_back(after ? -2.0 * std::expm1(-(t - 1e-3) / 0.5e-3) : 0.0);
    }
    const double err_a = max_abs_difference(table.values("v(a)"), exact_a);
    const double err_b = max_abs_difference(table.values("v(b)"), exact_b);
    const double err_c = max_abs_difference(table.values("v(c)"), exact_c) / 2.0;
    std::printf("[ accuracy ] PWL steps into RC: v(a) %.3g, v(b) %.3g, v(c) %.3g of peak\n", err_a, err_b, err_c);
    EXPECT_LT(err_a, 1e-6);
    EXPECT_LT(err_b, 1e-4);
    EXPECT_LT(err_c, 1e-4);
}

}  // namespace
}  // namespace gravelsim
