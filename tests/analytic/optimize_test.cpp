// gravelsim's optimiser on problems whose optimum is known: the damping of
// a base-excited mass that minimises its acceleration (closed form), and
// a quadratic in two source currents built from resistors, free and with
// an active limit (solved by hand).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "gravelsim/optimize/optimizer.hpp"

namespace gravelsim::api {
namespace {

// RMS absolute acceleration in steady state of the mass under two base
// sines of unit acceleration amplitude at r = 0.5 and 3 (the netlist's comment).
double closed_form_rms(double zeta) {
    auto t2 = [zeta](double r) {
        return (1 + std::pow(2 * zeta * r, 2)) / (std::pow(1 - r * r, 2) + std::pow(2 * zeta * r, 2));
    };
    return std::sqrt((t2(0.5) + t2(3.0)) / 2);
}

double closed_form_optimum_zeta() {
    double lo = 0.01, hi = 3.0;
    for (int i = 0; i < 200; ++i) {
        const double a = lo + (hi - lo) * 0.381966, b = lo + (hi - lo) * 0.618034;
        if (closed_form_rms(a) < closed_form_rms(b)) hi = b;
        else lo = a;
    }
    return (lo + hi) / 2;
}

TEST(Optimize, BaseExcitedMass_FindsTheOptimumDampingOfTheClosedForm) {
    const auto netlist = LoadedNetlist::from_file(GRAVELSIM_TEST_DATA_DIR "/optimize/base_excited_mass.net");
    OptimizeOptions options;
    options.vary = {{"c", 0.5, 40.0}};
    options.minimize = "acc_rms";
    const OptimizeResult r = optimize(netlist, options);
    ASSERT_TRUE(r.converged) << r.reason;
    const double zeta = closed_form_optimum_zeta();
    const double c = 2 * zeta * 2 * std::numbers::pi;  // 2 zeta sqrt(k m), k = (2 pi)^2, m = 1
    EXPECT_NEAR(r.best.parameters[0], c, 2e-3 * c);
    EXPECT_NEAR(r.best.objective, closed_form_rms(zeta), 1e-4 * closed_form_rms(zeta));
    EXPECT_LE(r.evaluations.size(), 15u);
}

// v(a) = ia * 1 ohm, v(b) = ib * 1 ohm: q = (a - 1)^2 + 2 (b + 1/2)^2 + a b / 2.
const char* quadratic = R"(a quadratic of two currents
.param ia=0 ib=0
I1 0 a {ia}
R1 a 0 1
I2 0 b {ib}
R2 b 0 1
.tran 1m 2m
.meas tran va FIND v(a) AT=1m
.meas tran vb FIND v(b) AT=1m
.meas tran q PARAM='(va-1)**2 + 2*(vb+0.5)**2 + 0.5*va*vb'
.end
)";

TEST(Optimize, Quadratic_ReachesTheStationaryPoint) {
    const auto netlist = LoadedNetlist::from_text(quadratic, "q.cir");
    OptimizeOptions options;
    options.vary = {{"ia", -3.0, 3.0}, {"ib", -3.0, 3.0}};
    options.minimize = "q";
    const OptimizeResult r = optimize(netlist, options);
    ASSERT_TRUE(r.converged) << r.reason;
    // 2 (a - 1) + b / 2 = 0 and 4 (b + 1/2) + a / 2 = 0.
    const double b = -2.5 / 3.875, a = 1 - 0.25 * b;
    EXPECT_NEAR(r.best.parameters[0], a, 1e-4);
    EXPECT_NEAR(r.best.parameters[1], b, 1e-4);
    EXPECT_TRUE(r.active.empty());
}

TEST(Optimize, Quadratic_WithALimit_StopsOnIt) {
    const auto netlist = LoadedNetlist::from_text(quadratic, "q.cir");
    OptimizeOptions options;
    options.vary = {{"ia", -3.0, 3.0}, {"ib", -3.0, 3.0}};
    options.minimize = "q";
    options.limits = {{"va", true, 1.0}};
    const OptimizeResult r = optimize(netlist, options);
    ASSERT_TRUE(r.converged) << r.reason;
    // On a = 1: 4 (b + 1/2) + 1/2 = 0.
    EXPECT_NEAR(r.best.parameters[0], 1.0, 1e-5);
    EXPECT_NEAR(r.best.parameters[1], -0.625, 1e-4);
    EXPECT_NEAR(r.best.objective, 2 * 0.125 * 0.125 - 0.3125, 1e-7);
    ASSERT_EQ(r.active.size(), 1u);
    EXPECT_EQ(r.active[0], "va<=1");
}

TEST(Optimize, UnknownMeasurement_ListsTheNetlistsMeasurements) {
    const auto netlist = LoadedNetlist::from_text(quadratic, "q.cir");
    OptimizeOptions options;
    options.vary = {{"ia", -3.0, 3.0}};
    options.minimize = "qq";
    try {
        (void)optimize(netlist, options);
        FAIL() << "an unknown measurement was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("its measurements: va, vb, q"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace gravelsim::api
