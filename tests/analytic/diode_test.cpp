// The junction diode (D with .model D) against the Shockley equation and
// its own closed forms: DC points forward, reverse and in breakdown, the
// series resistance's internal node, and the small-signal conductance and
// depletion capacitance AC analysis linearises at the operating point.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "gravelsim/analysis/ac.hpp"
#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

// ngspice's kT/q at 27 C.
constexpr double vt = 8.617330337217213e-05 * 300.15;

struct Solved {
    std::unique_ptr<test_support::Elaborated> e;
    std::vector<double> x;
    double at(const std::string& name) const {
        for (std::size_t i = 0; i < e->circuit->unknown_count(); ++i)
            if (e->circuit->unknown_name(static_cast<Unknown>(i)) == name) return x[i];
        ADD_FAILURE() << "no unknown " << name;
        return NAN;
    }
};

Solved solve(const std::string& netlist) {
    Solved s;
    s.e = test_support::elaborate_text(netlist);
    EXPECT_FALSE(s.e->diags.has_errors()) << s.e->messages();
    if (s.e->diags.has_errors()) return s;
    MnaSystem system(*s.e->circuit);
    s.x = solve_operating_point(system, {}, 0.0);
    return s;
}

// Bisection on a monotone f: an independent reference.
template <typename F>
double root_of(F f, double lo, double hi) {
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

TEST(DiodeDc, ForwardClamp_MatchesShockley) {
    Solved s = solve(R"(clamp
V1 in 0 DC 5
R1 in 1 1k
D1 1 0 dmod
.model dmod D(IS=1e-14 N=1)
.op
.end
)");
    const double exact = root_of([](double v) { return 1e-14 * std::expm1(v / vt) + 1e-12 * v - (5 - v) / 1e3; }, 0, 1);
    EXPECT_NEAR(s.at("v(1)"), exact, 1e-12);
}

TEST(DiodeDc, EmissionCoefficientAreaAndSeriesResistance_MatchTheirClosedForm) {
    // 10 mA forced through area 2, N = 1.8, RS = 5: v(1) = 10m * RS/area + N Vt ln(1 + I/(IS area)) (+ GMIN, 1e-12 of it).
    Solved s = solve(R"(forced
I1 0 1 DC 10m
D1 1 0 dmod 2
.model dmod D(IS=1e-12 N=1.8 RS=5)
.op
.end
)");
    const double junction =
        root_of([](double v) { return 2e-12 * std::expm1(v / (1.8 * vt)) + 1e-12 * v - 10e-3; }, 0, 2);
    EXPECT_NEAR(s.at("v(d1#internal)"), junction, 1e-12);
    EXPECT_NEAR(s.at("v(1)"), junction + 10e-3 * 5 / 2, 1e-12);
}

TEST(DiodeDc, OneAmpereIntoABareJunction_ConvergesFromZeroToTheLog) {
    // Newton from 0 V asks for hundreds of volts; pnjlim and step halving
    // bring it to v = Vt ln(1 + (I - GMIN v)/IS).
    Solved s = solve("bare\nI1 0 1 DC 1\nD1 1 0 dm\n.model dm D\n.op\n.end\n");
    const double exact = root_of([](double v) { return 1e-14 * std::expm1(v / vt) + 1e-12 * v - 1.0; }, 0, 2);
    EXPECT_NEAR(s.at("v(1)"), exact, 1e-12);
}

TEST(DiodeDc, ReverseBias_CarriesMinusIsAndGmin) {
    // -10 V through 1 Mohm: far below -3 N Vt, Id = -IS (1 + (3 Vt / (e vd))^3) + GMIN vd.
    Solved s = solve(R"(reverse
V1 in 0 DC -10
R1 in 1 1meg
D1 1 0 dmod
.model dmod D(IS=1e-9)
.op
.end
)");
    auto id = [](double vd) {
        const double a = 3 * vt / (vd * std::numbers::e);
        return -1e-9 * (1 + a * a * a) + 1e-12 * vd;
    };
    const double exact = root_of([&](double v) { return id(v) - (-10 - v) / 1e6; }, -10, 0);
    EXPECT_NEAR(s.at("v(1)"), exact, 1e-9);
    EXPECT_LT(s.at("v(1)"), -9.9);
}

// ngspice matches the breakdown knee to IBV: pulled backwards by exactly
// IBV, the diode sits at -BV (to the iteration's reltol of IBV, i.e.
// N Vt 1e-3 = 3e-5 V), whatever IS, N and IBV are.
double breakdown_voltage_at_ibv(const std::string& n, const std::string& ibv) {
    Solved s = solve("zener\nI1 1 0 DC " + ibv + "\nD1 1 0 dz\n.model dz D(IS=1e-14 BV=5 N=" + n + " IBV=" + ibv +
                     ")\n.op\n.end\n");
    return s.at("v(1)");
}

TEST(DiodeDc, BreakdownAtIbv_IsMinusBv) {
    EXPECT_NEAR(breakdown_voltage_at_ibv("1", "1m"), -5.0, 3e-5);
    EXPECT_NEAR(breakdown_voltage_at_ibv("1", "1u"), -5.0, 3e-5);
    EXPECT_NEAR(breakdown_voltage_at_ibv("1.6", "1u"), -5.0, 5e-5);
}

TEST(DiodeDc, DeepBreakdown_GrowsByVteLogOfTheCurrent) {
    // Beyond the knee the current is exponential with slope 1/(N Vt): ten
    // times the current is N Vt ln 10 more reverse voltage.
    Solved low = solve("z\nI1 1 0 DC 1m\nD1 1 0 dz\n.model dz D(IS=1e-14 BV=5 IBV=1u)\n.op\n.end\n");
    Solved high = solve("z\nI1 1 0 DC 10m\nD1 1 0 dz\n.model dz D(IS=1e-14 BV=5 IBV=1u)\n.op\n.end\n");
    EXPECT_NEAR(low.at("v(1)") - high.at("v(1)"), vt * std::log(10.0), 1e-9);
}

TEST(DiodeDc, VendorDataSheetEntries_AreAcceptedSilentlyAndChangeNothing) {
    // A PSpice library's D1N914: IAVE, VPK, MFG (a word) and TYPE are not
    // modelled by any simulator; 1 mA forced gives the Shockley voltage.
    Solved s = solve("d1n914\nI1 0 1 DC 1m\nD1 1 0 D1N914\n"
                     ".model D1N914 D(Is=2.52n N=1.752 Iave=200m Vpk=75 mfg=OnSemi type=silicon)\n.op\n.end\n");
    const double exact =
        root_of([](double v) { return 2.52e-9 * std::expm1(v / (1.752 * vt)) + 1e-12 * v - 1e-3; }, 0, 1);
    EXPECT_EQ(s.e->diags.warning_count(), 0u) << s.e->messages();
    EXPECT_NEAR(s.at("v(1)"), exact, 1e-12);
}

TEST(DiodeDc, MultiplierOfFour_CarriesFourTimesTheCurrentAtTheSameVoltage) {
    // M junctions in parallel: 4 mA through M=4 sits where 1 mA sits in one
    // (GMIN, which M does not scale, shifts it by 1e-12 A of 4 mA).
    Solved s = solve("m\nI1 0 1 DC 4m\nD1 1 0 dm m=4\n.model dm D(IS=1e-14 N=1.3)\n.op\n.end\n");
    const double exact =
        root_of([](double v) { return 4e-14 * std::expm1(v / (1.3 * vt)) + 1e-12 * v - 4e-3; }, 0, 1);
    EXPECT_NEAR(s.at("v(1)"), exact, 1e-12);
}

TEST(DiodeDc, AtOneHundredCelsius_SaturationCurrentFollowsEgAndXti) {
    // IS(T) = IS e^((T/Tnom - 1) EG/(N Vt(T))) (T/Tnom)^(XTI/N), Vt at 373.15 K.
    Solved s = solve("hot\nI1 0 1 DC 1m\nD1 1 0 dm\n.model dm D(IS=1e-14 N=1.5 EG=1.2 XTI=2)\n"
                     ".options temp=100\n.op\n.end\n");
    const double t = 373.15, tnom = 300.15;
    const double vt_hot = 8.617330337217213e-05 * t;
    const double is = 1e-14 * std::exp((t / tnom - 1) * 1.2 / (1.5 * vt_hot)) * std::pow(t / tnom, 2 / 1.5);
    const double exact =
        root_of([&](double v) { return is * std::expm1(v / (1.5 * vt_hot)) + 1e-12 * v - 1e-3; }, 0, 1);
    EXPECT_NEAR(s.at("v(1)"), exact, 1e-12);
}

class KeepResponse final : public AcSink {
public:
    void row(double f, std::span<const std::complex<double>> x) override {
        frequencies.push_back(f);
        solutions.emplace_back(x.begin(), x.end());
    }
    std::vector<double> frequencies;
    std::vector<std::vector<std::complex<double>>> solutions;
};

TEST(DiodeAc, BiasedJunction_IsItsConductanceAndCapacitanceInParallel) {
    // Forward-biased by 1 mA: gd = Is e^(vd/Vt)/Vt + GMIN, C = CJO (1 - vd/VJ)^-M + TT gd
    // for vd < FC VJ; v(1)/i = 1 / (gd + j w C).
    const std::string netlist = R"(small signal
I1 0 1 DC 1m AC 1
D1 1 0 dmod
.model dmod D(IS=1e-14 CJO=10p VJ=0.8 M=0.4 FC=0.95 TT=1n)
.ac dec 5 1k 1g
.end
)";
    auto e = test_support::elaborate_text(netlist);
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    MnaSystem system(*e->circuit);
    const std::vector<double> op = solve_operating_point(system, {}, 0.0);
    const auto node = static_cast<std::size_t>(*e->circuit->find_node("1"));
    const double vd = op[node];
    const double gd = 1e-14 * std::exp(vd / vt) / vt + 1e-12;
    const double c = 10e-12 * std::pow(1 - vd / 0.8, -0.4) + 1e-9 * gd;
    KeepResponse response;
    run_ac(system, *e->circuit->analysis.ac, response);
    ASSERT_FALSE(response.frequencies.empty());
    for (std::size_t k = 0; k < response.frequencies.size(); ++k) {
        const std::complex<double> exact = 1.0 / std::complex<double>(gd, 2 * std::numbers::pi * response.frequencies[k] * c);
        EXPECT_LT(std::abs(response.solutions[k][node] - exact), 1e-9 * std::abs(exact)) << response.frequencies[k];
    }
}

}  // namespace
}  // namespace gravelsim
