// First-order networks against their exact exponentials: an RC charged
// through a fast ramp, an RC discharging its initial charge (UIC), and the
// current rise of an RL, a small RC output integrating a damped sine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::max_abs_difference;
using test_support::peak_abs;
using test_support::simulate;
using test_support::Table;

// Response of y' = (u - y)/tau, y(0) = 0, to the unit ramp u = t (t >= 0):
// t - tau (1 - e^{-t/tau}), written with expm1 so small t keeps its digits.
double ramp_response(double t, double tau) { return t <= 0 ? 0.0 : t + tau * std::expm1(-t / tau); }

// Response to a 0 -> 1 step that rises linearly over tr starting at td
// (a PULSE edge): the difference of two ramp responses, scaled by 1/tr.
double rising_edge_response(double t, double tau, double td, double tr) {
    return (ramp_response(t - td, tau) - ramp_response(t - td - tr, tau)) / tr;
}

// The edge itself: 0 before td, linear over tr, then 1.
double edge(double t, double td, double tr) { return std::clamp((t - td) / tr, 0.0, 1.0); }

// max |simulated - exact| over every row, relative to the exact peak.
double relative_error(const Table& table, const std::string& column, const std::vector<double>& exact) {
    std::vector<double> simulated = table.values(column);
    EXPECT_EQ(simulated.size(), exact.size()) << column;
    return max_abs_difference(simulated, exact) / peak_abs(exact);
}

TEST(AnalyticRc, StepThroughFastRamp_MatchesExponential) {
    // tau = R C = 1 ms; the edge rises over 1 us starting at 0.1 ms.
    const double r = 1e3, c = 1e-6, tau = r * c, td = 1e-4, tr = 1e-6;
    Table table = simulate(R"(RC step
V1 in 0 PULSE(0 1 0.1m 1u 1u 1 2)
R1 in out 1k
C1 out 0 1u
.tran 5u 8m
.print tran v(out) i(r1) i(c1) i(v1)
.end
)");
    ASSERT_EQ(table.rows.size(), 1601u);
    std::vector<double> v, i;
    for (double t : table.values("time")) {
        double vc = rising_edge_response(t, tau, td, tr);
        v.push_back(vc);
        double vin = edge(t, td, tr);
        i.push_back((vin - vc) / r);
    }
    double err_v = relative_error(table, "v(out)", v);
    double err_i = relative_error(table, "i(r1)", i);
    double err_ic = relative_error(table, "i(c1)", i);
    std::vector<double> source = table.values("i(v1)");
    for (double& x : source) x = -x;  // i(V1) runs from + through the source to -, against the loop current
    double err_iv = max_abs_difference(source, i) / peak_abs(i);
    std::printf("[ accuracy ] RC step: v(out) %.3g, i(r1) %.3g, i(c1) %.3g, i(v1) %.3g of peak\n", err_v, err_i,
                err_ic, err_iv);
    EXPECT_LT(err_v, 1e-3);
    EXPECT_LT(err_i, 1e-3);
    EXPECT_LT(err_ic, 1e-3);
    EXPECT_LT(err_iv, 1e-3);
}

// y' = (u - y)/tau, y(0) = 0, driven by u = A e^{-theta t} sin(w t) =
// Im(A e^{s t}) with s = -theta + jw: the forced part Im(A e^{st}/(1 + s tau))
// less its value at t = 0 decaying as e^{-t/tau}.
double damped_sine_response(double t, double tau, double a, double w, double theta) {
    const std::complex<double> s(-theta, w);
    const std::complex<double> gain = a / (1.0 + s * tau);
    return std::imag(gain * std::exp(s * t)) - std::imag(gain) * std::exp(-t / tau);
}

TEST(AnalyticRc, SmallOutputOfDampedSine_DoesNotDriftOverThousandsOfSteps) {
    // difftest seed 5028: the 3.4 mV output of a 0.96 ms RC fed a 62 kHz
    // damped sine; at a local error of 1e-4 of its peak per step it
    // drifted 1.2e-3 of the peak over ~2000 steps there (a VCCS-driven RL
    // beside it), 5.0e-4 over ~500 steps alone, as here.
    const double r = 58.2, c = 5.533e-6 + 1.099e-5, a = -0.6495, w = 2 * M_PI * 61800.0, theta = 5445.0;
    Table table = simulate(R"(RC fed a damped sine
V1 1 0 DC 0 SIN(0 -0.6495 61800 0 5445)
V2 3 0 DC 0
R1 1 2 58.2
C1 2 3 5.533u
C2 2 0 10.99u
.tran 0.515147u 0.3673m
.print tran v(2)
.end
)");
    std::vector<double> exact;
    for (double t : table.values("time")) exact.push_back(damped_sine_response(t, r * c, a, w, theta));
    const double err = relative_error(table, "v(2)", exact);
    std::printf("[ accuracy ] RC fed a damped sine: v(2) %.3g of peak\n", err);
    EXPECT_LT(err, 3e-4);  // 2.0e-4 measured; 5.0e-4 at the old 1e-4 per step
}

TEST(AnalyticRc, DischargeFromInitialCharge_MatchesExponential) {
    const double r = 2e3, c = 0.5e-6, tau = r * c, v0 = 3.0;
    Table table = simulate(R"(RC discharge
C1 top 0 0.5u IC=3
R1 top 0 2k
.tran 10u 6m UIC
.print tran v(top) i(r1) i(c1)
.end
)");
    ASSERT_EQ(table.rows.size(), 601u);
    std::vector<double> v, i;
    for (double t : table.values("time")) {
        v.push_back(v0 * std::exp(-t / tau));
        i.push_back(v.back() / r);
    }
    std::vector<double> minus_ic = table.values("i(c1)");
    for (double& x : minus_ic) x = -x;  // the capacitor's current runs from ground up into top
    double err_v = relative_error(table, "v(top)", v);
    double err_r = relative_error(table, "i(r1)", i);
    double err_c = max_abs_difference(minus_ic, i) / peak_abs(i);
    std::printf("[ accuracy ] RC discharge: v(top) %.3g, i(r1) %.3g, i(c1) %.3g of peak\n", err_v, err_r, err_c);
    EXPECT_DOUBLE_EQ(table.rows.front()[table.column("v(top)")], v0);
    EXPECT_LT(err_v, 1e-3);
    EXPECT_LT(err_r, 1e-3);
    EXPECT_LT(err_c, 1e-3);
}

TEST(AnalyticRl, CurrentRise_MatchesExponential) {
    // tau = L / R = 1 ms; the inductor current rises towards V / R = 0.2 A.
    const double r = 10.0, l = 10e-3, tau = l / r, vs = 2.0, td = 0.2e-3, tr = 1e-6;
    Table table = simulate(R"(RL current rise
V1 in 0 PULSE(0 2 0.2m 1u 1u 1 2)
R1 in mid 10
L1 mid 0 10m
.tran 5u 7m
.print tran i(l1) v(mid) i(v1)
.end
)");
    ASSERT_EQ(table.rows.size(), 1401u);
    std::vector<double> i, v;
    for (double t : table.values("time")) {
        i.push_back(vs / r * rising_edge_response(t, tau, td, tr));
        double vin = vs * edge(t, td, tr);
        v.push_back(vin - r * i.back());
    }
    std::vector<double> source = table.values("i(v1)");
    for (double& x : source) x = -x;
    double err_i = relative_error(table, "i(l1)", i);
    double err_v = relative_error(table, "v(mid)", v);
    double err_s = max_abs_difference(source, i) / peak_abs(i);
    std::printf("[ accuracy ] RL rise: i(l1) %.3g, v(mid) %.3g, i(v1) %.3g of peak\n", err_i, err_v, err_s);
    EXPECT_LT(err_i, 1e-3);
    EXPECT_LT(err_v, 1e-3);
    EXPECT_LT(err_s, 1e-3);
}

}  // namespace
}  // namespace gravelsim
