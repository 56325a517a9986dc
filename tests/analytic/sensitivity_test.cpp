// Sensitivities against truth: closed forms differentiated (an RC's charge
// with respect to R, C and the source; a mass-spring-damper's step response
// with respect to k, b and m; a divider's operating point; a lowpass's
// magnitude and phase), and the .meas results of a controlled quarter car,
// a diode clipper and a quadratic damper against central differences of
// tight runs.
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/driver/sensitivities.hpp"

namespace gravelsim::api {
namespace {

// Column `name` of a table with unlabelled rows.
std::vector<double> column(const Table& t, const std::string& name) {
    const auto at = std::find(t.columns.begin(), t.columns.end(), name);
    EXPECT_NE(at, t.columns.end()) << name;
    const auto c = static_cast<std::size_t>(at - t.columns.begin());
    std::vector<double> out;
    for (std::size_t r = 0; r < t.rows(); ++r) out.push_back(t.values[r * t.width() + c]);
    return out;
}

// The largest difference from `exact` over the rows, relative to exact's peak.
double worst_relative(const std::vector<double>& time, const std::vector<double>& got,
                      const std::function<double(double)>& exact) {
    double peak = 0.0, worst = 0.0;
    for (std::size_t r = 0; r < time.size(); ++r) {
        peak = std::max(peak, std::abs(exact(time[r])));
        worst = std::max(worst, std::abs(got[r] - exact(time[r])));
    }
    return worst / peak;
}

// Differentiates a closed form by Richardson's central difference (the
// exact solution's derivative, to 1e-10 of it).
double derivative(const std::function<double(double)>& f, double at) {
    const double h = 1e-4 * std::abs(at);
    return (8.0 * (f(at + h) - f(at - h)) - (f(at + 2 * h) - f(at - 2 * h))) / (12.0 * h);
}

const char* rc_charge = R"(RC charging from rest
.param r=2k c=0.5u v0=3
V1 in 0 {v0}
R1 in out {r}
C1 out 0 {c}
.options reltol=1e-6
.tran 10u 4m uic
.print tran v(out)
.meas tran vmid FIND v(out) AT=1m
.end
)";

TEST(Sensitivities, RcCharge_MatchesTheDifferentiatedClosedForm) {
    const auto netlist = LoadedNetlist::from_text(rc_charge, "rc.cir");
    SensitivityOptions options;
    options.wrt = {"r", "c", "v0"};
    options.waveforms = true;
    const SensitivityResult r = sensitivities(netlist, options);
    ASSERT_TRUE(r.waveforms);
    const auto t = column(*r.waveforms, "time");
    const double R = 2e3, C = 0.5e-6, V = 3.0;
    auto v = [](double t, double R, double C, double V) { return V * (1 - std::exp(-t / (R * C))); };
    EXPECT_LT(worst_relative(t, column(*r.waveforms, "d(v(out))/d(r)"),
                             [&](double t) { return -V * t / (R * R * C) * std::exp(-t / (R * C)); }),
              1e-4);
    EXPECT_LT(worst_relative(t, column(*r.waveforms, "d(v(out))/d(c)"),
                             [&](double t) { return -V * t / (R * C * C) * std::exp(-t / (R * C)); }),
              1e-4);
    EXPECT_LT(worst_relative(t, column(*r.waveforms, "d(v(out))/d(v0)"),
                             [&](double t) { return v(t, R, C, V) / V; }),
              1e-5);
    ASSERT_EQ(r.measurements.size(), 1u);
    const double dvdr = -V * 1e-3 / (R * R * C) * std::exp(-1e-3 / (R * C));
    EXPECT_NEAR(r.gradients[0][0], dvdr, 1e-4 * std::abs(dvdr));
}

// m v' + b v + k x = F0 from rest, x' = v: underdamped.
double msd_velocity(double t, double k, double b, double m) {
    const double f0 = 1.0;
    const double wn = std::sqrt(k / m), zeta = b / (2 * std::sqrt(k * m)), wd = wn * std::sqrt(1 - zeta * zeta);
    return f0 / (m * wd) * std::exp(-zeta * wn * t) * std::sin(wd * t);
}
double msd_displacement(double t, double k, double b, double m) {
    const double f0 = 1.0;
    const double wn = std::sqrt(k / m), zeta = b / (2 * std::sqrt(k * m)), wd = wn * std::sqrt(1 - zeta * zeta);
    return f0 / k * (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t)));
}

const char* mass_spring_damper = R"(mass-spring-damper under a step force
.param m=2 k=200 b=3
force f1 body 0 1
mass m1 body m={m}
spring k1 body 0 k={k}
damper b1 body 0 b={b}
.options reltol=1e-6
.tran 1m 3 uic
.print tran v(body) xb={x(body)}
.end
)";

TEST(Sensitivities, MassSpringDamper_MatchesTheDifferentiatedClosedForm) {
    const auto netlist = LoadedNetlist::from_text(mass_spring_damper, "msd.net");
    SensitivityOptions options;
    options.wrt = {"k", "b", "m"};
    options.waveforms = true;
    const SensitivityResult r = sensitivities(netlist, options);
    ASSERT_TRUE(r.waveforms);
    const auto t = column(*r.waveforms, "time");
    const double k = 200, b = 3, m = 2;
    struct Case {
        const char* column;
        std::function<double(double)> exact;
    };
    const std::vector<Case> cases{
        {"d(v(body))/d(k)", [&](double t) { return derivative([&](double p) { return msd_velocity(t, p, b, m); }, k); }},
        {"d(v(body))/d(b)", [&](double t) { return derivative([&](double p) { return msd_velocity(t, k, p, m); }, b); }},
        {"d(v(body))/d(m)", [&](double t) { return derivative([&](double p) { return msd_velocity(t, k, b, p); }, m); }},
        {"d(xb)/d(k)", [&](double t) { return derivative([&](double p) { return msd_displacement(t, p, b, m); }, k); }},
        {"d(xb)/d(b)", [&](double t) { return derivative([&](double p) { return msd_displacement(t, k, p, m); }, b); }},
    };
    for (const auto& c : cases) {
        const double worst = worst_relative(t, column(*r.waveforms, c.column), c.exact);
        EXPECT_LT(worst, 2e-4) << c.column;
        RecordProperty(c.column, std::to_string(worst));
    }
}

TEST(Sensitivities, DividerOperatingPoint_IsExact) {
    const auto netlist = LoadedNetlist::from_text(R"(divider
.param r1=1k r2=3k vs=2
V1 in 0 {vs}
R1 in out {r1}
R2 out 0 {r2}
.op
.end
)",
                                                  "div.cir");
    SensitivityOptions options;
    options.wrt = {"r1", "r2", "vs"};
    const SensitivityResult r = sensitivities(netlist, options);
    ASSERT_TRUE(r.op);
    const auto row = std::find(r.op->labels.begin(), r.op->labels.end(), "v(out)");
    ASSERT_NE(row, r.op->labels.end());
    const double* v = r.op->values.data() + (row - r.op->labels.begin()) * r.op->width();
    const double r1 = 1e3, r2 = 3e3, vs = 2;
    EXPECT_NEAR(v[0], vs * r2 / (r1 + r2), 1e-12);
    EXPECT_NEAR(v[1], -vs * r2 / ((r1 + r2) * (r1 + r2)), 1e-9 * 4e-4);
    EXPECT_NEAR(v[2], vs * r1 / ((r1 + r2) * (r1 + r2)), 1e-9 * 4e-4);
    EXPECT_NEAR(v[3], r2 / (r1 + r2), 1e-9);
}

// |H| = 1 / sqrt(1 + (w R C)^2) and arg H = -atan(w R C) of a lowpass.
TEST(Sensitivities, LowpassMagnitudeAndPhase_AreTheClosedFormsDerivatives) {
    const auto netlist = LoadedNetlist::from_text(R"(RC lowpass
.param r=1k c=100n
V1 in 0 AC 1
R1 in out {r}
C1 out 0 {c}
.ac dec 5 10 100k
.print ac vm(out) vp(out)
.meas ac vm1k FIND vm(out) AT=1k
.end
)",
                                                  "lp.cir");
    SensitivityOptions options;
    options.wrt = {"r", "c"};
    const SensitivityResult r = sensitivities(netlist, options);
    ASSERT_TRUE(r.ac);
    const auto f = column(*r.ac, "frequency");
    const double R = 1e3, C = 1e-7;
    auto dm_dr = [&](double f) {
        const double w = 2 * std::numbers::pi * f, x = w * R * C;
        return -w * w * R * C * C / std::pow(1 + x * x, 1.5);
    };
    auto dp_dc = [&](double f) {
        const double w = 2 * std::numbers::pi * f, x = w * R * C;
        return -w * R / (1 + x * x);
    };
    EXPECT_LT(worst_relative(f, column(*r.ac, "d(vm(out))/d(r)"), dm_dr), 1e-9);
    EXPECT_LT(worst_relative(f, column(*r.ac, "d(vp(out))/d(c)"), dp_dc), 1e-9);
    ASSERT_EQ(r.measurements.size(), 1u);
    EXPECT_NEAR(r.gradients[0][0], dm_dr(1e3), 1e-9 * std::abs(dm_dr(1e3)));
}

// Every .meas derivative of a netlist (computed with `own` solver options,
// the netlist's by default) against Richardson differences of tight runs of
// the same netlist (steps of `step` relative).
void expect_match_tight_differences(const std::string& path, const std::vector<std::string>& wrt,
                                    const std::vector<std::pair<std::string, double>>& tight, double step,
                                    double tolerance, const std::vector<std::pair<std::string, double>>& own = {}) {
    const auto netlist = LoadedNetlist::from_file(path);
    SensitivityOptions options;
    options.wrt = wrt;
    options.run.solver_options = own;
    const SensitivityResult r = sensitivities(netlist, options);
    ASSERT_FALSE(r.measurements.empty());
    for (std::size_t k = 0; k < r.parameters.size(); ++k) {
        const double p = r.values[k], h = step * p;
        std::vector<std::vector<double>> at;  // [offset][measurement]
        for (double offset : {-2.0, -1.0, 1.0, 2.0}) {
            RunOptions run;
            run.solver_options = tight;
            char value[32];
            std::snprintf(value, sizeof value, "%.17g", p + offset * h);
            run.parameters = {{r.parameters[k], value}};
            const RunResult result = netlist.run(run);
            std::vector<double> values;
            for (const auto& m : result.measurements) values.push_back(m.value);
            at.push_back(values);
        }
        for (std::size_t m = 0; m < r.measurements.size(); ++m) {
            const double fd = (8.0 * (at[2][m] - at[1][m]) - (at[3][m] - at[0][m])) / (12.0 * h);
            EXPECT_NEAR(r.gradients[m][k], fd, tolerance * std::abs(fd))
                << r.measurements[m].name << " by " << r.parameters[k];
        }
    }
}

// RMS, ISO 2631 AW, MAX of |x|, RMS of an expression of a quarter car
// with a skyhook gain, by the spring and the controller gain.
TEST(Sensitivities, QuarterCarMeasurements_MatchDifferencesOfTightRuns) {
    expect_match_tight_differences(GRAVELSIM_TEST_DATA_DIR "/sens/quarter_car_skyhook.net", {"ks", "g"},
                                   {{"reltol", 1e-9}, {"vntol", 1e-12}, {"abstol", 1e-15}}, 1e-3, 1e-4);
}

// Nonlinear: an exponential diode (RMS, MIN, the charge it passes) by R, C
// and the amplitude; a quadratic damper (a B source with abs) by c and k.
TEST(Sensitivities, DiodeClipper_MatchesDifferencesOfTightRuns) {
    expect_match_tight_differences(GRAVELSIM_TEST_DATA_DIR "/sens/diode_clipper.cir", {"r", "c", "amp"},
                                   {{"reltol", 1e-9}, {"vntol", 1e-12}, {"abstol", 1e-15}}, 1e-3, 1e-4);
}

TEST(Sensitivities, QuadraticDamper_MatchesDifferencesOfTightRuns) {
    expect_match_tight_differences(GRAVELSIM_TEST_DATA_DIR "/sens/quadratic_damper.net", {"c", "k", "f0"},
                                   {{"reltol", 1e-8}}, 1e-3, 1e-4);
}

// The study's active half car: the road force sensed, delayed by tau and
// fed back through gain -active; by a spring, the delay and the gain. The
// MAX of |zc| picks one of several near-equal peaks: steps of 1e-5 keep
// the differences on one of them. Its micrometre peak is 0.5 % off at the
// default reltol and its derivative by the delay 1 % at 1e-7 (the history
// is interpolated between accepted steps), so both sides run at 1e-9.
TEST(Sensitivities, ActiveHalfCarWithItsDelayLine_MatchesDifferencesOfTightRuns) {
    expect_match_tight_differences(GRAVELSIM_SOURCE_DIR "/netlists/halfcar_active.net", {"kf", "tau", "active"},
                                   {{"reltol", 1e-9}, {"vntol", 1e-12}}, 1e-5, 1e-4, {{"reltol", 1e-9}, {"vntol", 1e-12}});
}

TEST(Sensitivities, SwitchThatJumps_IsRefusedByName) {
    const auto netlist = LoadedNetlist::from_text(R"(switch
.param r=1k
V1 in 0 SIN(0 1 1k)
S1 in out in 0 sw
.model sw SW VT=0.5 VH=0.1 RON=1 ROFF=1MEG
R1 out 0 {r}
.tran 10u 2m
.meas tran vmax MAX v(out)
.end
)",
                                                  "s.cir");
    SensitivityOptions options;
    options.wrt = {"r"};
    try {
        (void)sensitivities(netlist, options);
        FAIL() << "a switch's network was differentiated";
    } catch (const SimulationError& e) {
        EXPECT_NE(std::string(e.what()).find("'s1' may jump"), std::string::npos) << e.what();
    }
}

TEST(Sensitivities, AirtimeMeasurement_IsRefused) {
    const auto netlist = LoadedNetlist::from_file(GRAVELSIM_SOURCE_DIR "/netlists/quarter_car_liftoff.net");
    SensitivityOptions options;
    options.wrt = {"ks"};
    EXPECT_THROW((void)sensitivities(netlist, options), SimulationError);
}

TEST(Sensitivities, DiodeWithCharges_IsRefusedByName) {
    const auto netlist = LoadedNetlist::from_text(R"(diode
.param r=1k
V1 in 0 SIN(0 1 1k)
R1 in out {r}
D1 out 0 dmod
.model dmod D CJO=1p TT=1n
.tran 10u 2m
.meas tran vmax MAX v(out)
.end
)",
                                                  "d.cir");
    SensitivityOptions options;
    options.wrt = {"r"};
    try {
        (void)sensitivities(netlist, options);
        FAIL() << "a diode's charges were differentiated";
    } catch (const SimulationError& e) {
        EXPECT_NE(std::string(e.what()).find("'d1' has nonlinear charges"), std::string::npos) << e.what();
    }
}

TEST(Sensitivities, UnknownParameter_ListsTheNetlistsParameters) {
    const auto netlist = LoadedNetlist::from_text(rc_charge, "rc.cir");
    SensitivityOptions options;
    options.wrt = {"rr"};
    try {
        (void)sensitivities(netlist, options);
        FAIL() << "an unknown parameter was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("its parameters: r, c, v0"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace gravelsim::api
