// The voltage-controlled switch (S with .model SW) against closed forms: a
// sine-controlled switch with hysteresis charging an RC, whose switching
// instants are where the sine crosses VT + VH rising and VT - VH falling
// (located as state events, so the waveform is exact between them), and
// the operating point's states inside and outside the hysteresis band.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::simulate;
using test_support::Table;

constexpr double pi = std::numbers::pi;

// v(out) of the RC: charged through RON from 1 V while on, drained by R
// while off (ROFF in both), from 0 V at t = 0.
double rc_through_switch(double t, const std::vector<std::pair<double, bool>>& events, double r, double c, double ron,
                         double roff) {
    double v = 0.0, since = 0.0;
    bool on = false;
    auto evolve = [&](double until) {
        const double rs = on ? ron : roff;
        const double target = r / (r + rs), tau = c * r * rs / (r + rs);
        v = target + (v - target) * std::exp(-(until - since) / tau);
        since = until;
    };
    for (const auto& [at, turns_on] : events) {
        if (at >= t) break;
        evolve(at);
        on = turns_on;
    }
    evolve(t);
    return v;
}

TEST(SwitchTransient, SineControlWithHysteresis_SwitchesAtTheExactCrossings) {
    Table table = simulate(R"(hysteresis
Vc ctrl 0 SIN(0 1 1k)
V1 in 0 DC 1
S1 in out ctrl 0 swmod
C1 out 0 1u
R1 out 0 1k
.model swmod SW(VT=0.5 VH=0.1 RON=1 ROFF=1e12)
.tran 10u 3m
.print tran v(out)
.end
)");
    const double w = 2 * pi * 1e3;
    std::vector<std::pair<double, bool>> events;
    for (int k = 0; k < 3; ++k) {
        events.emplace_back((std::asin(0.6) + 2 * pi * k) / w, true);        // rising through VT + VH
        events.emplace_back((pi - std::asin(0.4) + 2 * pi * k) / w, false);  // falling through VT - VH
    }
    const std::vector<double> t = table.values("time"), v = table.values("v(out)");
    double worst = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        worst = std::max(worst, std::abs(v[k] - rc_through_switch(t[k], events, 1e3, 1e-6, 1.0, 1e12)));
    // Measured 2.3e-6 (ngspice, which does not locate the instants, is 3.8e-5 off).
    EXPECT_LT(worst, 1e-5);
}

double operating_point_of(const std::string& netlist, const std::string& node) {
    auto e = test_support::elaborate_text(netlist);
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
    MnaSystem system(*e->circuit);
    const std::vector<double> x = solve_operating_point(system, {}, 0.0);
    return x[static_cast<std::size_t>(*e->circuit->find_node(node))];
}

std::string divider(const std::string& control, const std::string& state) {
    return "divider\nVc ctrl 0 DC " + control + "\nV1 in 0 DC 1\nS1 in out ctrl 0 swmod " + state +
           "\nR1 out 0 1k\n.model swmod SW(VT=0.5 VH=0.1 RON=10 ROFF=1meg)\n.op\n.end\n";
}

TEST(SwitchDc, StateFollowsTheControlAndKeepsItInsideTheBand) {
    const double on = 1e3 / (1e3 + 10), off = 1e3 / (1e3 + 1e6);
    EXPECT_NEAR(operating_point_of(divider("0.9", ""), "out"), on, 1e-12);
    EXPECT_NEAR(operating_point_of(divider("0.1", "ON"), "out"), off, 1e-12);
    // Inside the band (0.4 .. 0.6) the card's ON/OFF decides, OFF by default.
    EXPECT_NEAR(operating_point_of(divider("0.5", "ON"), "out"), on, 1e-12);
    EXPECT_NEAR(operating_point_of(divider("0.5", "OFF"), "out"), off, 1e-12);
    EXPECT_NEAR(operating_point_of(divider("0.5", ""), "out"), off, 1e-12);
}

TEST(SwitchDc, SwitchControlledByItsOwnOutput_SettlesOnTheConsistentState) {
    // The switch closes when v(out) > 0.6 and opens below 0.4: started OFF,
    // v(out) = 1 mV keeps it off; started ON, v(out) = 0.99 keeps it on.
    auto netlist = [](const std::string& state) {
        return "latch\nV1 in 0 DC 1\nS1 in out out 0 swmod " + state +
               "\nR1 out 0 1k\n.model swmod SW(VT=0.5 VH=0.1 RON=10 ROFF=1meg)\n.op\n.end\n";
    };
    EXPECT_NEAR(operating_point_of(netlist("OFF"), "out"), 1e3 / (1e3 + 1e6), 1e-12);
    EXPECT_NEAR(operating_point_of(netlist("ON"), "out"), 1e3 / (1e3 + 10), 1e-12);
}

}  // namespace
}  // namespace gravelsim
