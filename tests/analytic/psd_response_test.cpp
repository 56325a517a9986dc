// .meas psd against independent integrals: the closed-form transfer
// functions of a quarter car, a half car with its wheelbase delay and a
// mass on two wheel paths, each solved here with its own complex algebra,
// times the ISO 8608 PSD at the speed, integrated by composite Simpson on a
// fine log-frequency grid (no adaptive step, no use of gravelsim's
// integrator or of its weighting filters). The ISO 2631-1 Wk filter is
// rebuilt from the standard's formulas (Annex A), the coherence from
// gamma = x K1(x) (Kamash & Robson 1978).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <array>
#include <map>
#include <numbers>
#include <string>

#include "gravelsim/driver/loaded_netlist.hpp"
#include "support/psd_closed_form.hpp"

namespace gravelsim {
namespace {

using Complex = std::complex<double>;
constexpr double pi = std::numbers::pi;

std::map<std::string, double> measure(const std::string& netlist) {
    auto loaded = api::LoadedNetlist::from_text(netlist, "psd.net");
    std::map<std::string, double> out;
    for (const auto& m : loaded.run().measurements) out[m.name] = m.value;
    return out;
}

using test_support::gz;
using test_support::log_simpson;
using test_support::n_max;
using test_support::n_min;
using test_support::wk;

// Solves the n x n complex system a x = b by Gaussian elimination with partial pivoting.
template <int n>
std::array<Complex, n> solve(std::array<std::array<Complex, n>, n> a, std::array<Complex, n> b) {
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
        std::swap(a[c], a[p]);
        std::swap(b[c], b[p]);
        for (int r = c + 1; r < n; ++r) {
            const Complex m = a[r][c] / a[c][c];
            for (int k = c; k < n; ++k) a[r][k] -= m * a[c][k];
            b[r] -= m * b[c];
        }
    }
    std::array<Complex, n> x;
    for (int r = n - 1; r >= 0; --r) {
        Complex s = b[r];
        for (int k = r + 1; k < n; ++k) s -= a[r][k] * x[k];
        x[r] = s / a[r][r];
    }
    return x;
}

// --- quarter car -----------------------------------------------------------
constexpr double mb = 400, ks = 20000, cs = 1500, mw = 40, kt = 200000;

const char* const quarter_car = R"(quarter car on class C
.param speed=20
.road rough iso8608 class=C
mass mb body m=400
spring ks body wheel k=20000
damper cs body wheel b=1500
mass mw wheel m=40
spring kt wheel road k=200000
displacement y road 0 road=rough speed={speed}
.psd dec 20 0.1 100
.meas psd arms RMS a(body)
.meas psd awk RMS a(body) WEIGHTING=wk
.meas psd travel RMS x(body,wheel)
.meas psd tyre RMS i(kt)
.meas psd window RMS a(body) FROM=1 TO=8
.end
)";

struct QuarterCar {
    Complex body, wheel;  // displacements per unit road height
};
QuarterCar quarter(double f) {
    const Complex s(0.0, 2 * pi * f);
    const Complex a = cs * s + ks;
    const Complex d = (mb * s * s + a) * (mw * s * s + a + kt) - a * a;
    return {a * kt / d, (mb * s * s + a) * kt / d};
}

TEST(PsdQuarterCar, RmsOfBodyTravelAndTyre_MatchClosedFormIntegralsWithin1e3) {
    const auto m = measure(quarter_car);
    const double v = 20, a = n_min * v, b = n_max * v;
    auto rms = [&](const std::function<double(double)>& h2, double lo, double hi) {
        return std::sqrt(log_simpson([&](double f) { return h2(f) * gz(f, v); }, lo, hi));
    };
    auto acc2 = [](double f) { return std::norm(std::pow(2 * pi * f, 2) * quarter(f).body); };
    const double arms = rms(acc2, a, b);
    const double awk = rms([&](double f) { return acc2(f) * wk(f) * wk(f); }, a, b);
    const double travel = rms([](double f) { return std::norm(quarter(f).body - quarter(f).wheel); }, a, b);
    const double tyre = rms([](double f) { return std::norm(kt * (quarter(f).wheel - 1.0)); }, a, b);
    const double window = rms(acc2, 1.0, 8.0);
    EXPECT_NEAR(m.at("arms") / arms, 1.0, 1e-3) << m.at("arms") << " vs " << arms;
    EXPECT_NEAR(m.at("awk") / awk, 1.0, 1e-3) << m.at("awk") << " vs " << awk;
    EXPECT_NEAR(m.at("travel") / travel, 1.0, 1e-3) << m.at("travel") << " vs " << travel;
    EXPECT_NEAR(m.at("tyre") / tyre, 1.0, 1e-3) << m.at("tyre") << " vs " << tyre;
    EXPECT_NEAR(m.at("window") / window, 1.0, 1e-3) << m.at("window") << " vs " << window;
    // The weighting matters here, so the test would see it ignored.
    EXPECT_LT(awk, 0.9 * arms);
}

// {expression} of probes: the travel as a difference and the tyre force as
// k times the tyre's deflection, written as expressions, against the same
// closed-form integrals (a weighted sum is read as its phasor's sum, so a
// difference of two correlated responses is not the sum of their PSDs).
TEST(PsdQuarterCar, LinearExpressions_MatchClosedFormIntegralsWithin1e3) {
    std::string netlist = quarter_car;
    netlist.replace(netlist.find(".end\n"), 5,
                    ".meas psd travel_expr RMS {x(body)-x(wheel)}\n"
                    ".meas psd tyre_expr RMS {200000*(x(wheel)-x(road))}\n"
                    ".meas psd mix RMS {0.5*a(body) - 2*a(wheel)}\n.end\n");
    const auto m = measure(netlist);
    const double v = 20, a = n_min * v, b = n_max * v;
    auto rms = [&](const std::function<double(double)>& h2) {
        return std::sqrt(log_simpson([&](double f) { return h2(f) * gz(f, v); }, a, b));
    };
    const double travel = rms([](double f) { return std::norm(quarter(f).body - quarter(f).wheel); });
    const double tyre = rms([](double f) { return std::norm(kt * (quarter(f).wheel - 1.0)); });
    const double mix = rms([](double f) {
        const double w2 = std::pow(2 * pi * f, 2);
        return std::norm(w2 * (0.5 * quarter(f).body - 2.0 * quarter(f).wheel));
    });
    EXPECT_NEAR(m.at("travel_expr") / travel, 1.0, 1e-3) << m.at("travel_expr") << " vs " << travel;
    EXPECT_NEAR(m.at("tyre_expr") / tyre, 1.0, 1e-3) << m.at("tyre_expr") << " vs " << tyre;
    EXPECT_NEAR(m.at("mix") / mix, 1.0, 1e-3) << m.at("mix") << " vs " << mix;
}

// The Norton form (roadforce k y beside a spring to the frame) is the same car.
TEST(PsdQuarterCar, NortonForm_GivesTheDisplacementFormsRms) {
    std::string norton = quarter_car;
    const std::string from = "spring kt wheel road k=200000\ndisplacement y road 0 road=rough speed={speed}\n";
    norton.replace(norton.find(from), from.size(),
                   "spring kt wheel 0 k=200000\nroadforce y wheel 0 road=rough speed={speed} k=200000\n");
    norton.replace(norton.find(".meas psd tyre"), std::string(".meas psd tyre RMS i(kt)\n").size(), "");
    const auto d = measure(quarter_car), n = measure(norton);
    EXPECT_NEAR(n.at("arms") / d.at("arms"), 1.0, 1e-6);
    EXPECT_NEAR(n.at("travel") / d.at("travel"), 1.0, 1e-6);
}

// A contact patch p averages the road over p: the height's spectrum times
// sinc^2(pi p n), which at 20 m/s and p = 0.3 m takes a visible share of
// the tyre force (wheel hop, 9-10 Hz, is n ~ 0.5 cycles/m).
TEST(PsdQuarterCar, ContactPatch_FiltersTheRoadBySincSquared) {
    std::string patched = quarter_car;
    const std::string from = "road=rough speed={speed}";
    patched.replace(patched.find(from), from.size(), from + " patch=0.3");
    const auto m = measure(patched);
    const double v = 20, a = n_min * v, b = n_max * v;
    auto sinc2 = [&](double f) {
        const double x = pi * 0.3 * f / v;
        return std::pow(std::sin(x) / x, 2);
    };
    const double tyre = std::sqrt(log_simpson(
        [&](double f) { return std::norm(kt * (quarter(f).wheel - 1.0)) * sinc2(f) * gz(f, v); }, a, b));
    const double arms = std::sqrt(log_simpson(
        [&](double f) { return std::norm(std::pow(2 * pi * f, 2) * quarter(f).body) * sinc2(f) * gz(f, v); }, a, b));
    EXPECT_NEAR(m.at("tyre") / tyre, 1.0, 1e-3) << m.at("tyre") << " vs " << tyre;
    EXPECT_NEAR(m.at("arms") / arms, 1.0, 1e-3) << m.at("arms") << " vs " << arms;
    EXPECT_LT(m.at("tyre"), 0.97 * measure(quarter_car).at("tyre"));
}

// --- half car with its wheelbase delay ----------------------------------------
constexpr double hm = 1200, haf = 1.2, har = 1.5, hR = 1.25, hmw = 40, hkt = 200000;
constexpr double hkf = 22000, hkr = 26000, hcf = 1600, hcr = 1800, hl = haf + har;

const char* const half_car = R"(half car with the wheelbase delay
.param speed=20
.road rough iso8608 class=C
body car front rear m=1200 af=1.2 ar=1.5 R=1.25
spring ksf front wf k=22000
damper cf front wf b=1600
spring ksr rear wr k=26000
damper cr rear wr b=1800
mass mwf wf m=40
mass mwr wr m=40
spring ktf wf rf k=200000
spring ktr wr rr k=200000
displacement yf rf 0 road=rough speed={speed}
displacement yr rr 0 road=rough speed={speed} offset=2.7
.psd dec 20 0.1 100
.meas psd front_acc RMS a(front)
.meas psd rear_acc RMS a(rear)
.meas psd rear_wk RMS a(rear) WEIGHTING=wk
.meas psd rear_travel RMS x(rear,wr)
.meas psd front_tyre RMS i(ktf)
.meas psd pitch_acc RMS a(rear,front)
.end
)";

// Unknowns: front and rear axle displacements of the body, front and rear
// wheels; inputs Yf = `front` and Yr = `rear` (the delayed road). The body's
// mass matrix in axle coordinates from its kinetic energy (docs/netlist.md).
std::array<Complex, 4> half(double f, Complex front, Complex rear) {
    const Complex s(0.0, 2 * pi * f), s2 = s * s;
    const double mf = hm * (har * har + hR * hR) / (hl * hl), mr = hm * (haf * haf + hR * hR) / (hl * hl);
    const double mm = hm * (haf * har - hR * hR) / (hl * hl);
    const Complex af = hcf * s + hkf, ar = hcr * s + hkr;
    std::array<std::array<Complex, 4>, 4> a{{{mf * s2 + af, mm * s2, -af, 0.0},
                                             {mm * s2, mr * s2 + ar, 0.0, -ar},
                                             {-af, 0.0, hmw * s2 + af + hkt, 0.0},
                                             {0.0, -ar, 0.0, hmw * s2 + ar + hkt}}};
    return solve<4>(a, {0.0, 0.0, hkt * front, hkt * rear});
}

TEST(PsdHalfCar, WheelbaseDelay_MatchesClosedFormCrossSpectrumWithin1e3) {
    const auto m = measure(half_car);
    const double v = 20, a = n_min * v, b = n_max * v;
    // y(x, f): the probe from the solution x at f.
    using Probe = std::function<Complex(const std::array<Complex, 4>&, double)>;
    auto rms = [&](const Probe& y, bool correlated) {
        return std::sqrt(log_simpson(
            [&](double f) {
                const Complex delay = std::polar(1.0, -2 * pi * f * 2.7 / v);
                if (correlated) return std::norm(y(half(f, 1.0, delay), f)) * gz(f, v);
                // Each axle on a road of its own: what ignoring the cross-spectrum gives.
                return (std::norm(y(half(f, 1.0, 0.0), f)) + std::norm(y(half(f, 0.0, 1.0), f))) * gz(f, v);
            },
            a, b));
    };
    auto acc = [](int k) -> Probe {
        return [k](const std::array<Complex, 4>& x, double f) { return std::pow(2 * pi * f, 2) * x[k]; };
    };
    Probe rear_wk = [](const std::array<Complex, 4>& x, double f) { return std::pow(2 * pi * f, 2) * x[1] * wk(f); };
    Probe rear_travel = [](const std::array<Complex, 4>& x, double) { return x[1] - x[3]; };
    // The front tyre's force k (w_f - y_f) with y_f = 1 (correlated case only).
    Probe front_tyre = [](const std::array<Complex, 4>& x, double) { return hkt * (x[2] - 1.0); };
    const double front_acc = rms(acc(0), true), rear_acc = rms(acc(1), true);
    EXPECT_NEAR(m.at("front_acc") / front_acc, 1.0, 1e-3) << m.at("front_acc") << " vs " << front_acc;
    EXPECT_NEAR(m.at("rear_acc") / rear_acc, 1.0, 1e-3) << m.at("rear_acc") << " vs " << rear_acc;
    EXPECT_NEAR(m.at("rear_wk") / rms(rear_wk, true), 1.0, 1e-3);
    EXPECT_NEAR(m.at("rear_travel") / rms(rear_travel, true), 1.0, 1e-3);
    EXPECT_NEAR(m.at("front_tyre") / rms(front_tyre, true), 1.0, 1e-3);
    // l times the pitch acceleration, which the delay sets: in phase at low
    // frequencies the two inputs hardly pitch the body at all.
    Probe pitch = [](const std::array<Complex, 4>& x, double f) { return std::pow(2 * pi * f, 2) * (x[1] - x[0]); };
    const double pitch_acc = rms(pitch, true);
    EXPECT_NEAR(m.at("pitch_acc") / pitch_acc, 1.0, 1e-3) << m.at("pitch_acc") << " vs " << pitch_acc;
    // The cross-spectrum changes the answer: treating the axles' inputs as
    // independent would be more than 5 % off (9.7 %).
    EXPECT_GT(std::abs(rms(pitch, false) / pitch_acc - 1.0), 0.05) << rms(pitch, false) << " vs " << pitch_acc;
}

// --- one mass on two wheel paths of a coherent road ----------------------------
const char* const two_paths = R"(a mass on the two paths of one road
.road rough iso8608 class=C track=1.6
mass m body m=500
spring kl body 0 k=30000
spring kr body 0 k=60000
damper c body 0 b=2500
roadforce yl body 0 road=rough side=left speed=15 k=30000
roadforce yr body 0 road=rough side=right speed=15 k=60000
.psd dec 20 0.1 100
.meas psd acc RMS a(body)
.meas psd disp RMS x(body)
.end
)";

double coherence(double n, double track) {
    const double x = 2 * pi * n * track;
    return x * std::cyl_bessel_k(1.0, x);
}

TEST(PsdTwoPaths, IsotropicCoherence_MatchesClosedFormWithin1e3) {
    const auto m = measure(two_paths);
    const double v = 15, a = n_min * v, b = n_max * v;
    auto h = [](double f) {
        const Complex s(0.0, 2 * pi * f);
        const Complex d = 500.0 * s * s + 2500.0 * s + 90000.0;
        return std::pair<Complex, Complex>{30000.0 / d, 60000.0 / d};
    };
    auto rms = [&](double power, double gamma_scale) {
        return std::sqrt(log_simpson(
            [&](double f) {
                const auto [l, r] = h(f);
                const double g = gamma_scale * coherence(f / v, 1.6);
                const double scale = std::pow(2 * pi * f, 2 * power);
                return scale * (std::norm(l) + std::norm(r) + 2 * g * (l * std::conj(r)).real()) * gz(f, v);
            },
            a, b));
    };
    EXPECT_NEAR(m.at("acc") / rms(2, 1), 1.0, 1e-3) << m.at("acc") << " vs " << rms(2, 1);
    EXPECT_NEAR(m.at("disp") / rms(0, 1), 1.0, 1e-3) << m.at("disp") << " vs " << rms(0, 1);
    // The coherence matters: independent paths (gamma = 0) differ by more than 3 %.
    EXPECT_GT(std::abs(rms(2, 0) / m.at("acc") - 1.0), 0.03);
}

}  // namespace
}  // namespace gravelsim
