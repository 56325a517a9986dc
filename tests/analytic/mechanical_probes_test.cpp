// The road's wheelbase delay and the mechanical probes against truth:
//  * two roadforce elements, the rear with offset=D, on a sine and on a bump
//    road: the rear input is the front input D/v later, exactly (compared at
//    grid times where t - D/v is also on the grid), and both equal k y(v t - offset);
//  * displacement sources: v() is dy/dt, x() is y(t) - y(0);
//  * x(node) and a(node) of a node driven by a SIN velocity against the
//    analytic integral and derivative, p() and e() of a damper against
//    b v^2 and its closed-form integral;
//  * energy: in a released, damped mass-spring, e(mass) + e(spring) + e(damper)
//    = 0 (no source), each term against the closed-form oscillation.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::max_abs_difference;
using test_support::peak_abs;
using test_support::simulate;
using test_support::Table;

constexpr double pi = std::numbers::pi;

// ---------------------------------------------------------------------------
constexpr double k_spring = 10000, amp = 0.05, lambda = 0.25, speed = 5, wheelbase = 3.625;
constexpr double bump_h = 0.08, bump_len = 0.5, bump_at = 1.2;
constexpr double tstep = 0.5e-3;
constexpr std::size_t shift_rows = 1450;  // D / v = 0.725 s = 1450 output steps

double sine_road(double s) { return amp * std::sin(2 * pi * s / lambda); }
double sine_slope(double s) { return amp * 2 * pi / lambda * std::cos(2 * pi * s / lambda); }
double bump_road(double s) {
    const double u = s - bump_at;
    return u < 0 || u > bump_len ? 0.0 : 0.5 * bump_h * (1 - std::cos(2 * pi * u / bump_len));
}

Table wheelbase_run() {
    return simulate(fmt::format(R"(Front and rear road inputs, Norton and displacement forms
.road gravel sine amplitude={amp} wavelength={lambda}
.road hump bump height={h} length={len} at={at}
body car front rear m=1500 af=2 ar=2 R={{4/sqrt(12)}}
spring sf front 0 k={k}
spring sr rear 0 k={k}
roadforce ff front 0 road=gravel speed={v} k={k}
roadforce fr rear 0 road=gravel speed={v} k={k} offset={d}
roadforce bf front 0 road=hump speed={v} k={k}
roadforce br rear 0 road=hump speed={v} k={k} offset={d}
displacement yf roadf 0 road=gravel speed={v}
displacement yr roadr 0 road=gravel speed={v} offset={d}
damper lf roadf 0 b=1
damper lr roadr 0 b=1
.tran {step} 3
.print tran i(ff) i(fr) i(bf) i(br) v(roadf) v(roadr) x(roadf) x(roadr)
.end
)",
                                fmt::arg("amp", amp), fmt::arg("lambda", lambda), fmt::arg("h", bump_h),
                                fmt::arg("len", bump_len), fmt::arg("at", bump_at), fmt::arg("k", k_spring),
                                fmt::arg("v", speed), fmt::arg("d", wheelbase), fmt::arg("step", tstep)));
}

TEST(MechanicalRoad, WheelbaseDelay_RearInputIsFrontInputShiftedByDOverV) {
    ASSERT_DOUBLE_EQ(wheelbase / speed, shift_rows * tstep);
    Table table = wheelbase_run();
    ASSERT_EQ(table.rows.size(), 6001u);
    const auto ff = table.values("i(ff)"), fr = table.values("i(fr)"), bf = table.values("i(bf)"),
               br = table.values("i(br)"), vf = table.values("v(roadf)"), vr = table.values("v(roadr)");
    const double kA = k_spring * amp, kH = k_spring * bump_h, slope = amp * 2 * pi * speed / lambda;
    double shift_sine = 0, shift_bump = 0, shift_velocity = 0;
    // From shift_rows + 1: row 0 is the operating point, where the front road is still.
    for (std::size_t n = shift_rows + 1; n < table.rows.size(); ++n) {
        shift_sine = std::max(shift_sine, std::abs(fr[n] - ff[n - shift_rows]) / kA);
        shift_bump = std::max(shift_bump, std::abs(br[n] - bf[n - shift_rows]) / kH);
        shift_velocity = std::max(shift_velocity, std::abs(vr[n] - vf[n - shift_rows]) / slope);
    }
    // Every row against the profile itself, y(v t - offset), before D/v too:
    // the sine road extends behind the start, the bump is flat there. The
    // row at t = 0 is the operating point, where a displacement source is
    // held still (velocity 0); the road moves from the next row on.
    EXPECT_EQ(vf[0], 0.0);
    EXPECT_EQ(vr[0], 0.0);
    double exact_sine = 0, exact_bump = 0, exact_velocity = 0;
    for (std::size_t n = 0; n < table.rows.size(); ++n) {
        const double t = table.rows[n][0];
        exact_sine = std::max({exact_sine, std::abs(ff[n] - k_spring * sine_road(speed * t)) / kA,
                               std::abs(fr[n] - k_spring * sine_road(speed * t - wheelbase)) / kA});
        exact_bump = std::max({exact_bump, std::abs(bf[n] - k_spring * bump_road(speed * t)) / kH,
                               std::abs(br[n] - k_spring * bump_road(speed * t - wheelbase)) / kH});
        if (n == 0) continue;
        exact_velocity = std::max({exact_velocity, std::abs(vf[n] - speed * sine_slope(speed * t)) / slope,
                                   std::abs(vr[n] - speed * sine_slope(speed * t - wheelbase)) / slope});
    }
    std::printf("[ accuracy ] wheelbase delay: rear - shifted front: sine %.3g, bump %.3g, displacement-source "
                "velocity %.3g; against y(v t - offset): %.3g, %.3g, %.3g of peak\n",
                shift_sine, shift_bump, shift_velocity, exact_sine, exact_bump, exact_velocity);
    EXPECT_LT(shift_sine, 1e-12);
    EXPECT_LT(shift_bump, 1e-12);
    EXPECT_LT(shift_velocity, 1e-12);
    EXPECT_LT(exact_sine, 1e-12);
    EXPECT_LT(exact_bump, 1e-12);
    EXPECT_LT(exact_velocity, 1e-12);
    // The bump really reaches both axles, the rear 0.725 s later.
    EXPECT_NEAR(peak_abs(bf), kH, 1e-6 * kH);
    EXPECT_NEAR(peak_abs(br), kH, 1e-6 * kH);
    EXPECT_EQ(br[static_cast<std::size_t>((bump_at + wheelbase) / speed / tstep) - 1], 0.0);
}

// A displacement source's node moves by y(t) - y(0): x() of it is the road height.
TEST(MechanicalRoad, DisplacementSource_XIsRoadHeightSinceStart) {
    Table table = wheelbase_run();
    ASSERT_EQ(table.rows.size(), 6001u);
    std::vector<double> yf, yr;
    for (double t : table.values("time")) {
        yf.push_back(sine_road(speed * t) - sine_road(0.0));
        yr.push_back(sine_road(speed * t - wheelbase) - sine_road(-wheelbase));
    }
    const double ef = max_abs_difference(table.values("x(roadf)"), yf) / amp,
                 er = max_abs_difference(table.values("x(roadr)"), yr) / amp;
    std::printf("[ accuracy ] displacement source x(): front %.3g, rear %.3g of the amplitude\n", ef, er);
    EXPECT_LT(ef, 1e-3);
    EXPECT_LT(er, 1e-3);
}

// ---------------------------------------------------------------------------
// velocity u n 0 SIN(0 V f): v = V sin(W t), W = 2 pi f, so
//   x = V/W (1 - cos W t),  a = V W cos W t,
// and a damper b from n to ground absorbs p = b v^2, e = b V^2 (t/2 - sin(2 W t)/(4 W)).
// The network is purely algebraic (no mass), so IDA's error test runs on
// v(n) itself, against vntol; x() and e() follow its steps.
struct SinVelocity {
    double vel = 0.3, f = 2, b = 40;
    double w() const { return 2 * pi * f; }
    Table run(const char* options) const {
        return simulate(fmt::format(R"(A node driven by a SIN velocity through a damper
velocity u n 0 SIN(0 {} {})
damper d n 0 b={}
.tran 1m 3
{}
.print tran v(n) x(n) a(n) p(d) e(d) i(d)
.end
)",
                                    vel, f, b, options));
    }
};

TEST(MechanicalProbes, SinVelocity_XAPE_MatchIntegralDerivativeAndDampedEnergy) {
    const SinVelocity s;
    const double vel = s.vel, b = s.b, w = s.w();
    // Tight: vntol as well, since the velocity's absolute tolerance (1e-6 m/s)
    // dominates reltol here (measured: reltol=1e-6 alone leaves x at 2.6e-5).
    for (const char* options : {"", ".options reltol=1e-6 vntol=1e-9"}) {
        Table table = s.run(options);
        ASSERT_EQ(table.rows.size(), 3001u);
        std::vector<double> v, x, a, p, e, i;
        for (double t : table.values("time")) {
            v.push_back(vel * std::sin(w * t));
            x.push_back(vel / w * (1 - std::cos(w * t)));
            a.push_back(vel * w * std::cos(w * t));
            p.push_back(b * vel * vel * std::sin(w * t) * std::sin(w * t));
            e.push_back(b * vel * vel * (t / 2 - std::sin(2 * w * t) / (4 * w)));
            i.push_back(b * vel * std::sin(w * t));
        }
        auto rel = [&](const char* column, const std::vector<double>& exact, std::size_t from = 0) {
            std::vector<double> sim = table.values(column);
            std::vector<double> tail_sim(sim.begin() + static_cast<long>(from), sim.end());
            std::vector<double> tail_exact(exact.begin() + static_cast<long>(from), exact.end());
            return max_abs_difference(tail_sim, tail_exact) / peak_abs(exact);
        };
        // a(n) at t = 0 is checked on its own below.
        const double ev = rel("v(n)", v), ex = rel("x(n)", x), ea = rel("a(n)", a, 1), ep = rel("p(d)", p),
                     ee = rel("e(d)", e), ei = rel("i(d)", i);
        std::printf("[ accuracy ] SIN velocity into a damper (%s): v %.3g, x %.3g, a (t > 0) %.3g, p %.3g, e %.3g, "
                    "i %.3g of peak\n",
                    *options ? options : "default options", ev, ex, ea, ep, ee, ei);
        const double limit = *options ? 1e-5 : 1e-4;
        for (double err : {ev, ex, ea, ep, ee, ei}) EXPECT_LT(err, limit) << options;
    }
}

// At t = 0 the source starts to move (a corner of the SIN): under UIC the
// row there is the start itself, and the node's acceleration is the
// source's rate V W; from an operating point the row is that operating
// point, at rest, as ngspice reports it (the limit from before the start).
// The next row is V W cos(W tstep) either way.
TEST(MechanicalProbes, SinVelocity_AccelerationAtTimeZero_IsSourceRateUnderUicAndRestFromOperatingPoint) {
    const SinVelocity s;
    for (bool uic : {false, true}) {
        Table table = simulate(fmt::format("A node driven by a SIN velocity\nvelocity u n 0 SIN(0 {} {})\n"
                                           "damper d n 0 b={}\n.tran 1m 3{}\n.print tran a(n)\n.end\n",
                                           s.vel, s.f, s.b, uic ? " uic" : ""));
        ASSERT_GT(table.rows.size(), 1u);
        const double a0 = table.rows[0][1];
        std::printf("[ accuracy ] a(n) at t = 0 (%s): %.9g, exact V W = %.9g\n", uic ? "UIC" : "operating point", a0,
                    s.vel * s.w());
        if (uic) EXPECT_NEAR(a0, s.vel * s.w(), 1e-3 * s.vel * s.w());
        else EXPECT_EQ(a0, 0.0);
        const double a1 = s.vel * s.w() * std::cos(s.w() * 1e-3);
        EXPECT_NEAR(table.rows[1][1], a1, 1e-3 * s.vel * s.w()) << (uic ? "UIC" : "operating point");
    }
}

// A mass m released from a stretched spring with an initial velocity,
// through a damper to ground, no source: the deflection d = x0 + x(n) obeys
// m d'' + b d' + k d = 0, d(0) = x0, d'(0) = v0 (underdamped), and
//   e(mass) = m (v^2 - v0^2)/2,  e(spring) = k (d^2 - x0^2)/2,  e(damper) = -(sum of both).
TEST(MechanicalProbes, ReleasedDampedOscillator_EnergiesBalanceAndMatchClosedForm) {
    const double m = 2, k = 50, b = 3, x0 = 0.02, v0 = 0.4;
    const double sigma = b / (2 * m), wd = std::sqrt(k / m - sigma * sigma);
    const double c1 = x0, c2 = (v0 + sigma * x0) / wd;
    auto d = [&](double t) { return std::exp(-sigma * t) * (c1 * std::cos(wd * t) + c2 * std::sin(wd * t)); };
    auto dv = [&](double t) {
        return std::exp(-sigma * t) *
               ((c2 * wd - sigma * c1) * std::cos(wd * t) - (c1 * wd + sigma * c2) * std::sin(wd * t));
    };
    const double e0 = 0.5 * m * v0 * v0 + 0.5 * k * x0 * x0;
    // Tight: vntol and abstol as well; the velocity and the force are held
    // to their absolute tolerances (1e-6 m/s, 1e-6 N) more than to reltol.
    for (const char* options : {"", ".options reltol=1e-6 vntol=1e-9 abstol=1e-9"}) {
        Table table = simulate(fmt::format(R"(Released damped oscillator
mass m1 n m={}
spring s1 n 0 k={} x0={}
damper d1 n 0 b={}
.ic v(n)={}
.tran 5m 6 uic
{}
.print tran v(n) x(n) i(s1) p(d1) e(m1) e(s1) e(d1) total={{e(m1)+e(s1)+e(d1)}}
.end
)",
                                           m, k, x0, b, v0, options));
        ASSERT_EQ(table.rows.size(), 1201u);
        std::vector<double> v, x, fs, pd, em, es, ed;
        for (double t : table.values("time")) {
            v.push_back(dv(t));
            x.push_back(d(t) - x0);
            fs.push_back(k * d(t));
            pd.push_back(b * dv(t) * dv(t));
            em.push_back(0.5 * m * (dv(t) * dv(t) - v0 * v0));
            es.push_back(0.5 * k * (d(t) * d(t) - x0 * x0));
            ed.push_back(e0 - 0.5 * m * dv(t) * dv(t) - 0.5 * k * d(t) * d(t));
        }
        auto rel = [&](const char* column, const std::vector<double>& exact) {
            return max_abs_difference(table.values(column), exact) / peak_abs(exact);
        };
        const double e_v = rel("v(n)", v), e_x = rel("x(n)", x), e_fs = rel("i(s1)", fs), e_pd = rel("p(d1)", pd),
                     e_em = rel("e(m1)", em), e_es = rel("e(s1)", es), e_ed = rel("e(d1)", ed);
        const double balance = peak_abs(table.values("total")) / e0;
        std::printf("[ accuracy ] released damped oscillator (%s): v %.3g, x %.3g, i(s1) %.3g, p(d1) %.3g, e(m1) "
                    "%.3g, e(s1) %.3g, e(d1) %.3g of peak; energy balance %.3g of E0\n",
                    *options ? options : "default options", e_v, e_x, e_fs, e_pd, e_em, e_es, e_ed, balance);
        const double limit = *options ? 1e-6 : 1e-3;
        for (double err : {e_v, e_x, e_fs, e_pd, e_em, e_es, e_ed}) EXPECT_LT(err, limit) << options;
        EXPECT_LT(balance, limit) << options;
        // The damper has taken nearly all of the energy by the end (6 s: e^{-2 sigma t} = 1.2e-4 of it is left).
        EXPECT_NEAR(table.values("e(d1)").back(), e0, 1e-3 * e0);
    }
}

}  // namespace
}  // namespace gravelsim
