// The diode's Jacobian is exact: at points in every region of its law
// (forward with recombination and the IKF knee, reverse and breakdown with
// the IKR knee, at a temperature away from TNOM, behind RS), the entries
// load() writes match central differences of the transient residual it
// defines, F(x) + C(x) x' (C from its charge entries), within 1e-6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gravelsim/circuit/nonlinear_load.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

struct Probe {
    const NonlinearLoad* load = nullptr;
    std::vector<std::pair<Unknown, Unknown>> pattern, charges;
    std::size_t size = 0;

    // r(x) = F(x) + C(x) x', row by row.
    std::vector<double> residual(const std::vector<double>& x, const std::vector<double>& xdot) const {
        std::vector<double> f(size, 0.0), jacobian(pattern.size()), c(charges.size(), 0.0);
        LoadOutput out(f, jacobian);
        out.ask_charges(c);
        load->load(LoadPoint{.t = 0, .x = x, .xdot = xdot}, out);
        for (std::size_t k = 0; k < charges.size(); ++k) {
            const auto [row, col] = charges[k];
            if (row != ground && col != ground)
                f[static_cast<std::size_t>(row)] += c[k] * xdot[static_cast<std::size_t>(col)];
        }
        return f;
    }
    std::vector<double> jacobian(const std::vector<double>& x, const std::vector<double>& xdot) const {
        std::vector<double> f(size, 0.0), entries(pattern.size()), c(charges.size(), 0.0);
        LoadOutput out(f, entries);
        out.ask_charges(c);
        load->load(LoadPoint{.t = 0, .x = x, .xdot = xdot}, out);
        return entries;
    }
};

// A diode between node 1 (behind its RS, at d1#internal) and node 2, both
// driven so that both of its terminals are unknowns.
void expect_exact_jacobian(const std::string& model, const std::string& instance, double vd, double rate) {
    auto e = test_support::elaborate_text("jacobian\nV1 1 0 DC 0\nV2 2 0 DC 0\nD1 1 2 dm " + instance +
                                          "\n.model dm D(" + model + ")\n.op\n.end\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    Probe p;
    for (const auto& element : e->circuit->elements())
        if (element->name() == "d1") p.load = element->nonlinear();
    ASSERT_NE(p.load, nullptr);
    p.load->jacobian_pattern(p.pattern);
    p.load->charge_pattern(p.charges);
    p.size = e->circuit->unknown_count();
    std::vector<double> x(p.size, 0.0), xdot(p.size, 0.0);
    auto index = [&](const std::string& name) -> std::optional<std::size_t> {
        for (std::size_t i = 0; i < p.size; ++i)
            if (e->circuit->unknown_name(static_cast<Unknown>(i)) == name) return i;
        return std::nullopt;
    };
    ASSERT_TRUE(index("v(1)") && index("v(2)"));
    const std::size_t cathode = *index("v(2)");
    const std::size_t junction = index("v(d1#internal)").value_or(*index("v(1)"));
    x[cathode] = 0.4;  // off ground, so both columns are exercised
    x[junction] = 0.4 + vd;
    xdot[junction] = rate;
    xdot[cathode] = -0.3 * rate;

    const std::vector<double> exact = p.jacobian(x, xdot);
    for (std::size_t k = 0; k < p.pattern.size(); ++k) {
        const auto [row, col] = p.pattern[k];
        const auto c = static_cast<std::size_t>(col);
        const double h = 1e-7;
        std::vector<double> up = x, down = x;
        up[c] += h;
        down[c] -= h;
        const double numeric =
            (p.residual(up, xdot)[static_cast<std::size_t>(row)] - p.residual(down, xdot)[static_cast<std::size_t>(row)]) /
            (2 * h);
        EXPECT_NEAR(exact[k], numeric, 1e-6 * std::max(std::abs(numeric), 1e-9))
            << model << " " << instance << " at vd = " << vd << ", entry " << k;
    }
}

const std::string full = "IS=1e-14 N=1.2 RS=2 CJO=3p VJ=0.7 M=0.4 FC=0.5 TT=10n ISR=1e-10 NR=2 IKF=5m "
                         "BV=6 IBV=1m NBV=1.4 IKR=2m EG=1.0 XTI=2 TNOM=40";

TEST(DiodeJacobian, ForwardWithRecombinationAndKnee_MatchesFiniteDifferences) {
    for (double vd : {0.05, 0.3, 0.6, 0.75, 0.9})
        expect_exact_jacobian(full, "area=1.5 m=2 temp=70", vd, 1e5);
}

TEST(DiodeJacobian, AboveFcVjWhereDepletionIsLinearised_MatchesFiniteDifferences) {
    expect_exact_jacobian(full, "", 0.45, 1e6);
}

TEST(DiodeJacobian, ReverseAndBreakdownWithReverseKnee_MatchFiniteDifferences) {
    for (double vd : {-0.5, -3.0, -5.9, -6.1, -6.3})
        expect_exact_jacobian(full, "dtemp=-30", vd, -1e6);
}

TEST(DiodeJacobian, PlainJunctionWithoutKneesOrRecombination_MatchesFiniteDifferences) {
    for (double vd : {-1.0, 0.2, 0.7})
        expect_exact_jacobian("IS=1e-14 CJO=1p TT=5n", "", vd, 1e6);
}

}  // namespace
}  // namespace gravelsim
