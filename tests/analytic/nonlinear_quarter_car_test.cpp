// A nonlinear quarter car against an independent integration: weights, a
// tyre that leaves the road over a 10 cm bump, a bump stop, a progressive
// tabulated spring, an asymmetric tabulated damper and an on-off skyhook
// force, all at default options, against classical Runge-Kutta on the same
// mechanics written out here (step 2 us; its own static equilibrium). Every
// printed signal within 1e-3 of its peak, and the wheel in the air for a
// while (or the test would test nothing).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::simulate;
using test_support::Table;

constexpr double g = 9.81, mb = 300.0, mw = 40.0;
constexpr double kt = 2e5, bt = 300.0;                 // tyre
constexpr double gap = 0.04, kst = 4e5, nst = 1.5;     // bump stop
constexpr double csky = 1500.0;                        // on-off skyhook gain
constexpr double height = 0.1, length = 0.5, at = 2.0, speed = 10.0;

const std::string netlist =
    "* nonlinear quarter car over a bump\n"
    ".road bump bump height=0.1 length=0.5 at=2\n"
    "displacement y road 0 road=bump speed=10\n"
    "tyre t wheel road k=2e5 b=300\n"
    "mass mw wheel m=40 g=9.81\n"
    "spring ks body wheel curve=(-0.2,-9000 -0.1,-3000 0,0 0.05,1000 0.1,2500)\n"
    "damper bs body wheel curve=(-1,-400 -0.1,-100 0,0 0.1,300 1,1500)\n"
    "force sky body wheel F={v(body)*v(body,wheel) > 0 ? -1500*v(body,wheel) : 0}\n"
    "stop st body wheel gap=0.04 k=4e5 n=1.5\n"
    "mass mb body m=300 g=9.81\n"
    ".tran 1e-3 1\n"
    ".print tran v(body) v(wheel) i(t) i(st) i(ks)\n"
    ".end\n";

double table(const std::vector<std::array<double, 2>>& p, double x) {
    std::size_t k = 0;
    while (k + 2 < p.size() && x >= p[k + 1][0]) ++k;
    const double s = (p[k + 1][1] - p[k][1]) / (p[k + 1][0] - p[k][0]);
    return p[k][1] + s * (x - p[k][0]);
}

const std::vector<std::array<double, 2>> spring_curve = {{-0.2, -9000}, {-0.1, -3000}, {0, 0}, {0.05, 1000}, {0.1, 2500}};
const std::vector<std::array<double, 2>> damper_curve = {{-1, -400}, {-0.1, -100}, {0, 0}, {0.1, 300}, {1, 1500}};

double elastogap(double k, double n, double b, double delta, double rate) {
    if (!(delta > 0)) return 0.0;
    const double fc = k * std::pow(delta, n);
    return fc + std::clamp(b * rate, -fc, fc);
}

struct Car {
    double delta0 = (mb + mw) * g / kt;  // the tyre's static compression (n = 1)
    double d0 = 0.0;                     // the spring's static deflection: its tension is -mb g

    Car() {
        double lo = -0.2, hi = 0.0;
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            (table(spring_curve, mid) < -mb * g ? lo : hi) = mid;
        }
        d0 = 0.5 * (lo + hi);
    }

    static double road(double t) {
        const double s = speed * t;
        if (s < at || s > at + length) return 0.0;
        return 0.5 * height * (1.0 - std::cos(2 * std::numbers::pi * (s - at) / length));
    }
    static double road_rate(double t) {
        const double s = speed * t;
        if (s < at || s > at + length) return 0.0;
        return 0.5 * height * 2 * std::numbers::pi / length * speed * std::sin(2 * std::numbers::pi * (s - at) / length);
    }

    // State: x_b, v_b, x_w, v_w (displacements from t = 0).
    struct Forces {
        double spring, damper, sky, stop, tyre;
    };
    Forces forces(double t, const std::array<double, 4>& y) const {
        const double rel = y[1] - y[3];
        Forces f{};
        f.spring = table(spring_curve, d0 + y[0] - y[2]);
        f.damper = table(damper_curve, rel);
        f.sky = y[1] * rel > 0 ? -csky * rel : 0.0;
        f.stop = elastogap(kst, nst, 0.0, (y[2] - y[0]) - gap, y[3] - y[1]);
        f.tyre = elastogap(kt, 1.0, bt, delta0 + road(t) - y[2], road_rate(t) - y[3]);
        return f;
    }
    std::array<double, 4> rates(double t, const std::array<double, 4>& y) const {
        const Forces f = forces(t, y);
        const double on_body = -mb * g - f.spring - f.damper + f.sky + f.stop;
        const double on_wheel = -mw * g + f.spring + f.damper - f.sky - f.stop + f.tyre;
        return {y[1], on_body / mb, y[3], on_wheel / mw};
    }
};

TEST(NonlinearQuarterCar, LiftOffStopCurvesAndSkyhook_MatchAnIndependentIntegration) {
    const Car car;
    const Table out = simulate(netlist);
    const auto time = out.values("time");
    std::vector<std::vector<double>> reference(5);
    std::array<double, 4> y{0, 0, 0, 0};
    double t = 0.0;
    constexpr double h = 2e-6;
    for (std::size_t r = 0; r < time.size(); ++r) {
        while (t < time[r] - h / 2) {
            auto add = [](const std::array<double, 4>& a, const std::array<double, 4>& b, double c) {
                return std::array<double, 4>{a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2], a[3] + c * b[3]};
            };
            const auto k1 = car.rates(t, y);
            const auto k2 = car.rates(t + h / 2, add(y, k1, h / 2));
            const auto k3 = car.rates(t + h / 2, add(y, k2, h / 2));
            const auto k4 = car.rates(t + h, add(y, k3, h));
            for (int i = 0; i < 4; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
            t += h;
        }
        const auto f = car.forces(t, y);
        reference[0].push_back(y[1]);
        reference[1].push_back(y[3]);
        reference[2].push_back(f.tyre);
        reference[3].push_back(f.stop);
        reference[4].push_back(f.spring);
    }
    const char* columns[] = {"v(body)", "v(wheel)", "i(t)", "i(st)", "i(ks)"};
    for (std::size_t c = 0; c < 5; ++c) {
        const auto ours = out.values(columns[c]);
        double worst = 0.0, peak = 0.0, when = 0.0;
        for (std::size_t r = 0; r < ours.size(); ++r) {
            peak = std::max(peak, std::abs(reference[c][r]));
            if (std::abs(ours[r] - reference[c][r]) > worst) {
                worst = std::abs(ours[r] - reference[c][r]);
                when = time[r];
            }
        }
        std::printf("[ quarter car ] %-8s peak %-10.4g %.3g of the peak off (t = %g)\n", columns[c], peak, worst / peak,
                    when);
        ASSERT_GT(peak, 0.0) << columns[c];
        EXPECT_LT(worst, 1e-3 * peak) << columns[c] << " at t = " << when;
    }
    const auto tyre = out.values("i(t)");
    const auto in_air = std::count_if(tyre.begin(), tyre.end(), [](double f) { return f == 0.0; });
    EXPECT_GT(in_air, 10) << "the wheel should leave the road over the bump";
    const auto stop = out.values("i(st)");
    EXPECT_GT(*std::max_element(stop.begin(), stop.end()), 0.0) << "the bump stop should be hit";
}

}  // namespace
}  // namespace gravelsim
