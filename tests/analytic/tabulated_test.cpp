// Springs and dampers with curve=: a straight-line table is the linear
// element (the same waveforms as k= and b=, within the integrators'
// accuracy, the linear card running on the linear engine), a damper's force
// equals its table at the table's points, and a PCHIP curve goes through its
// points with a continuous slope and no overshoot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::simulate;
using test_support::Table;

// A quarter car with weights over a 2 cm step, its suspension written as
// `spring_card` and `damper_card`.
std::string quarter_car(const std::string& spring_card, const std::string& damper_card) {
    return "* quarter car over a step\n"
           ".road step step height=0.02 at=1 ramp=0.2\n"
           "displacement y road 0 road=step speed=10\n"
           "spring kt wheel road k=190000\n"
           "mass mw wheel m=60 g=9.81\n" +
           spring_card + "\n" + damper_card +
           "\n"
           "mass mb body m=300 g=9.81\n"
           ".tran 1e-3 1.5\n"
           ".print tran v(body) v(wheel) i(ks) i(bs)\n"
           ".end\n";
}

double worst_over_peak(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0.0, peak = 0.0;
    for (std::size_t r = 0; r < a.size(); ++r) {
        worst = std::max(worst, std::abs(a[r] - b[r]));
        peak = std::max(peak, std::abs(b[r]));
    }
    return peak > 0 ? worst / peak : worst;
}

TEST(Tabulated, StraightLineTables_AreTheLinearElements) {
    const Table linear = simulate(quarter_car("spring ks body wheel k=16000", "damper bs body wheel b=1000"));
    const Table tabulated = simulate(quarter_car("spring ks body wheel curve=(-0.5,-8000 0,0 0.5,8000)",
                                                 "damper bs body wheel curve=(-2,-2000 0,0 3,3000)"));
    for (const char* column : {"v(body)", "v(wheel)", "i(ks)", "i(bs)"}) {
        const double off = worst_over_peak(tabulated.values(column), linear.values(column));
        EXPECT_LT(off, 1e-3) << column;
    }
    // The static force of the spring is the body's weight, as with k=.
    EXPECT_NEAR(tabulated.values("i(ks)").front(), -300 * 9.81, 1e-6 * 300 * 9.81);
}

TEST(Tabulated, DamperForce_IsItsTableAtTheTablesPoints) {
    // Harder in rebound (extension, v(a) - v(b) > 0) than in bump.
    const Table out = simulate(
        "* damper on a velocity ramp\n"
        "velocity v top 0 PWL(0 0 1 1.5 2.5 -1.5)\n"
        "damper d top 0 curve=(-1,-600 -0.2,-300 0,0 0.3,900 1,1800)\n"
        ".tran 1e-3 2.5\n"
        ".print tran v(top) i(d)\n"
        ".end\n");
    const auto v = out.values("v(top)"), f = out.values("i(d)");
    const std::vector<std::pair<double, double>> table = {{-1, -600}, {-0.2, -300}, {0, 0}, {0.3, 900}, {1, 1800}};
    int checked = 0;
    for (std::size_t r = 0; r < v.size(); ++r) {
        for (const auto& [x, y] : table) {
            if (std::abs(v[r] - x) > 1e-9) continue;
            EXPECT_NEAR(f[r], y, 1e-6 * 1800) << "at v = " << x;
            ++checked;
        }
        // Straight on beyond the end: slope 1800-900 over 0.7.
        if (v[r] > 1.2) EXPECT_NEAR(f[r], 1800 + (v[r] - 1) * 900 / 0.7, 1e-6 * 3000);
    }
    EXPECT_GE(checked, 5);
}

TEST(Tabulated, PchipCurve_PassesThroughItsPointsWithoutOvershoot) {
    const Table out = simulate(
        "* progressive spring pulled along a ramp\n"
        "velocity v top 0 0.1\n"
        "spring s top 0 curve=(0,0 0.02,100 0.05,400 0.08,1500) interp=pchip x0=0\n"
        ".tran 1e-3 0.8\n"
        ".print tran i(s)\n"
        ".end\n");
    // d = 0.1 t: the table's points at t = 0.2, 0.5, 0.8.
    const auto t = out.values("time"), f = out.values("i(s)");
    for (std::size_t r = 0; r < t.size(); ++r) {
        if (std::abs(t[r] - 0.2) < 1e-9) EXPECT_NEAR(f[r], 100, 1e-6 * 1500);
        if (std::abs(t[r] - 0.5) < 1e-9) EXPECT_NEAR(f[r], 400, 1e-6 * 1500);
        if (std::abs(t[r] - 0.8) < 1e-9) EXPECT_NEAR(f[r], 1500, 1e-6 * 1500);
        if (r > 0) EXPECT_GE(f[r], f[r - 1]) << "monotone data, monotone curve (t = " << t[r] << ")";
    }
}

}  // namespace
}  // namespace gravelsim
