// The co-simulation front end (what the FMU runtime steps) against closed
// forms: a mass on a damper, m v' + b v = F(t), from rest, with a force the
// caller sets at communication points (held, jumping, interpolated), and a
// netlist without inputs against the rows of a plain run.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/driver/cosimulation.hpp"

namespace gravelsim::api {
namespace {

constexpr double m = 2.0, b = 4.0;

const char* mass_damper = R"(mass on a damper
.param m=2 b=4
force fin body 0 0
mass mb body m={m}
damper bd body 0 b={b}
.tran 10m 3 uic
.print tran v={v(body)} x={x(body)}
.end
)";

// v and x after t of a force f held from (v0, x0).
std::pair<double, double> held(double t, double f, double v0, double x0) {
    const double e = std::exp(-b * t / m);
    return {f / b + (v0 - f / b) * e, x0 + f / b * t + (v0 - f / b) * m / b * (1 - e)};
}

CoSimulationSetup with_input() {
    CoSimulationSetup setup;
    setup.inputs = {"fin"};
    return setup;
}

TEST(CoSimulation, HeldInputThatJumpsAtACommunicationPoint_FollowsTheClosedForm) {
    const auto netlist = LoadedNetlist::from_text(mass_damper, "md.net");
    CoSimulation run(netlist, with_input());
    ASSERT_EQ(run.output_names(), (std::vector<std::string>{"v", "x"}));
    run.set_input(0, 10.0);
    const double h = 0.05;
    double worst = 0.0;
    for (int k = 1; k <= 60; ++k) {
        if (k == 21) run.set_input(0, -5.0);  // from t = 1 s
        run.step(h);
        const double t = k * h;
        const auto [v1, x1] = held(1.0, 10.0, 0.0, 0.0);
        const auto [v, x] = t <= 1.0 + 1e-12 ? held(t, 10.0, 0.0, 0.0) : held(t - 1.0, -5.0, v1, x1);
        worst = std::max({worst, std::abs(run.outputs()[0] - v) / 2.5, std::abs(run.outputs()[1] - x) / 2.0});
    }
    EXPECT_NEAR(run.time(), 3.0, 1e-12);
    EXPECT_LT(worst, 1e-6);
}

TEST(CoSimulation, InterpolatedInput_FollowsTheRampsClosedForm) {
    const auto netlist = LoadedNetlist::from_text(mass_damper, "md.net");
    CoSimulation run(netlist, with_input());
    const double c = 6.0, h = 0.1;
    double worst = 0.0;
    for (int k = 0; k < 30; ++k) {
        run.set_input(0, c * k * h);
        run.set_input_slope(0, c);
        run.step(h);
        const double t = (k + 1) * h;
        const double exact = c / b * (t - m / b * (1 - std::exp(-b * t / m)));
        worst = std::max(worst, std::abs(run.outputs()[0] - exact) / (c / b * 3.0));
    }
    EXPECT_LT(worst, 1e-6);
}

TEST(CoSimulation, WithoutInputs_GivesThePlainRunsRows) {
    // The plain run through IDAS as the co-simulation's (the modal
    // integrator would take it exactly, not to IDAS's tolerances).
    const auto netlist = LoadedNetlist::from_text(R"(rlc
V1 in 0 SIN(0 1 50)
R1 in a 10
L1 a b 10m
C1 b 0 100u
.options integrator=bdf
.tran 1m 0.2
.print tran v(b) i(l1)
.end
)",
                                                  "rlc.cir");
    const RunResult plain = netlist.run();
    CoSimulation run(netlist, {});
    const Table& table = *plain.tran;
    for (std::size_t r = 1; r < table.rows(); ++r) {
        run.step(table.values[r * 3] - run.time());
        for (std::size_t c = 0; c < 2; ++c) EXPECT_NEAR(run.outputs()[c], table.values[r * 3 + 1 + c], 1e-12) << r;
    }
}

TEST(CoSimulation, RefusesStepsPastTheStopAndBadInputs) {
    const auto netlist = LoadedNetlist::from_text(mass_damper, "md.net");
    CoSimulationSetup setup = with_input();
    setup.tstop = 1.0;
    CoSimulation run(netlist, setup);
    EXPECT_THROW(run.step(1.5), std::invalid_argument);
    EXPECT_THROW(run.step(0.0), std::invalid_argument);
    EXPECT_THROW(run.set_input(0, std::nan("")), std::invalid_argument);
    EXPECT_THROW(run.set_input(1, 1.0), std::out_of_range);
    run.step(1.0);  // to the stop time exactly
    EXPECT_DOUBLE_EQ(run.time(), 1.0);

    CoSimulationSetup unknown;
    unknown.inputs = {"fni"};
    try {
        CoSimulation bad(netlist, unknown);
        FAIL() << "an input naming no source was accepted";
    } catch (const NetlistError& e) {
        EXPECT_NE(std::string(e.what()).find("input 'fni' is no independent source"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("fin"), std::string::npos) << e.what();
    }
}

TEST(CoSimulation, Describe_ListsParametersInputsAndOutputs) {
    const auto netlist = LoadedNetlist::from_text(mass_damper, "md.net", {{"m", "3"}});
    const CoSimulationInterface i = CoSimulation::describe(netlist, {"FIN"});
    ASSERT_EQ(i.parameters.size(), 2u);
    EXPECT_EQ(i.parameters[0].name, "m");
    EXPECT_EQ(i.parameters[0].value, 3.0);
    EXPECT_FALSE(i.parameters[0].derived);
    ASSERT_EQ(i.inputs.size(), 1u);
    EXPECT_EQ(i.inputs[0].element, "fin");
    ASSERT_EQ(i.outputs.size(), 2u);
    EXPECT_EQ(i.outputs[0].name, "v");
    EXPECT_EQ(i.outputs[1].name, "x");
    // Units from what each measures: a velocity, a displacement, a force, the card options' kg and N*s/m.
    EXPECT_EQ(i.outputs[0].label.unit, "m/s");
    EXPECT_EQ(i.outputs[1].label.unit, "m");
    EXPECT_EQ(i.inputs[0].label.unit, "N");
    EXPECT_EQ(i.parameters[0].label.unit, "kg");
    EXPECT_EQ(i.parameters[1].label.unit, "N*s/m");
    // A mass and a damping rate only move values.
    EXPECT_TRUE(i.parameters[0].tunable);
    EXPECT_TRUE(i.parameters[1].tunable);
    EXPECT_EQ(i.tstop, 3.0);
}

TEST(CoSimulation, DampingRateSetBetweenSteps_ResumesAlongTheNewClosedForm) {
    // F = 10 N held; b = 4 until t = 1 s, then 8: v and x go on from where they were.
    const auto netlist = LoadedNetlist::from_text(mass_damper, "md.net");
    CoSimulation run(netlist, with_input());
    run.set_input(0, 10.0);
    const double h = 0.05, b2 = 8.0;
    double worst = 0.0;
    const auto [v1, x1] = held(1.0, 10.0, 0.0, 0.0);
    for (int k = 1; k <= 60; ++k) {
        if (k == 21) run.set_parameter(1, b2);
        run.step(h);
        const double t = k * h;
        double v = 0, x = 0;
        if (t <= 1.0 + 1e-12) {
            std::tie(v, x) = held(t, 10.0, 0.0, 0.0);
        } else {
            const double e = std::exp(-b2 * (t - 1.0) / m);
            v = 10.0 / b2 + (v1 - 10.0 / b2) * e;
            x = x1 + 10.0 / b2 * (t - 1.0) + (v1 - 10.0 / b2) * m / b2 * (1 - e);
        }
        worst = std::max({worst, std::abs(run.outputs()[0] - v) / 2.5, std::abs(run.outputs()[1] - x) / 2.0});
    }
    EXPECT_EQ(run.parameters()[1], b2);
    EXPECT_NEAR(run.time(), 3.0, 1e-12);
    EXPECT_LT(worst, 1e-6);
}

TEST(CoSimulation, ParameterOfTheTranCard_IsNotTunableAndIsRefusedWhileRunning) {
    const char* text = R"(run length from a parameter
.param m=2 b=4 tend=3
force fin body 0 1
mass mb body m={m}
damper bd body 0 b={b}
.tran 10m {tend} uic
.print tran v={v(body)}
.end
)";
    const auto netlist = LoadedNetlist::from_text(text, "tend.net");
    EXPECT_FALSE(CoSimulation::describe(netlist, {}).parameters[2].tunable);
    CoSimulation run(netlist, {});
    run.step(0.5);
    EXPECT_THROW(run.set_parameter(2, 2.0), std::invalid_argument);
    run.step(0.5);  // still usable
    EXPECT_NEAR(run.time(), 1.0, 1e-12);
}

TEST(CoSimulation, DisplacementInputThatMoved_IsRampedOverTheStep) {
    // A mass on a spring to a displacement input: the height set at each
    // point is reached at the next (the secant's velocity), never refused.
    const char* text = R"(mass on a spring to a moving base
.param m=1 k=100
displacement yb base 0 0
spring ks top base k={k}
mass mt top m={m}
.tran 1m 1 uic
.print tran y={x(base)}
.end
)";
    const auto netlist = LoadedNetlist::from_text(text, "base.net");
    CoSimulationSetup setup;
    setup.inputs = {"yb"};
    CoSimulation run(netlist, setup);
    const double h = 1e-3;
    for (int k = 0; k < 100; ++k) {
        run.set_input(0, 0.01 * std::sin(0.1 * k));  // held values that move every step
        run.step(h);
        EXPECT_NEAR(run.outputs()[0], 0.01 * std::sin(0.1 * k), 1e-9) << k;  // reached one step after it was set
    }
}

}  // namespace
}  // namespace gravelsim::api
