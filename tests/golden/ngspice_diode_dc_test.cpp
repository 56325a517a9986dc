// The junction diode's DC characteristic, parameter group by parameter
// group, against ngspice 39: ngspice sweeps the source (`dc V1 ...`), and
// gravelsim solves one operating point at each of ngspice's sweep values
// (gravelsim's own .dc is not used). Every point of every printed quantity
// must agree within 1e-3 of ngspice's value there (plus 1e-6 of the
// quantity's peak over the sweep, for points near zero): stricter than 1e-3
// of peak, so that a small current (recombination at low bias, leakage)
// counts as much as the large ones.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "support/ngspice_runner.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

struct Characteristic {
    const char* name;
    // Driven by `V1 in 0 DC {vin}`; the remaining cards.
    const char* circuit;
    const char* sweep;  // ngspice's `dc V1 START STOP STEP` arguments
    std::vector<std::string> quantities;
};

void PrintTo(const Characteristic& c, std::ostream* os) { *os << c.name; }

std::string deck(const Characteristic& c) {
    return fmt::format("{}\n.param vin=0\nV1 in 0 DC {{vin}}\n{}.op\n.end\n", c.name, c.circuit);
}

// gravelsim's operating point at V1 = vin, the quantities by unknown name.
std::vector<double> ours_at(const Characteristic& c, double vin) {
    auto e = test_support::elaborate_text(deck(c), {fmt::format("vin={:.17g}", vin)});
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
    EXPECT_EQ(e->diags.warning_count(), 0u) << e->messages();
    if (e->diags.has_errors()) return {};
    MnaSystem system(*e->circuit);
    const std::vector<double> x = solve_operating_point(system, {}, 0.0);
    std::vector<double> out;
    for (const auto& q : c.quantities) {
        bool found = false;
        for (std::size_t i = 0; i < e->circuit->unknown_count() && !found; ++i) {
            if (e->circuit->unknown_name(static_cast<Unknown>(i)) != q) continue;
            out.push_back(x[i]);
            found = true;
        }
        if (!found) ADD_FAILURE() << "no unknown " << q;
    }
    return out;
}

class DiodeCharacteristic : public ::testing::TestWithParam<Characteristic> {};

TEST_P(DiodeCharacteristic, EveryBiasPoint_AgreesWithNgspiceWithin1e3) {
    const Characteristic& c = GetParam();
    auto theirs = test_support::run_ngspice_analysis(deck(c), fmt::format("dc V1 {}", c.sweep), c.quantities);
    if (!theirs) GTEST_SKIP() << "ngspice not installed";
    ASSERT_GT(theirs->time.size(), 5u);
    std::vector<std::vector<double>> ours;
    for (double vin : theirs->time) ours.push_back(ours_at(c, vin));
    for (std::size_t q = 0; q < c.quantities.size(); ++q) {
        const std::vector<double>& reference = theirs->columns[q];
        const double peak = test_support::peak_abs(reference);
        ASSERT_GT(peak, 0.0);
        double worst = 0, worst_at = 0;
        for (std::size_t k = 0; k < reference.size(); ++k) {
            ASSERT_EQ(ours[k].size(), c.quantities.size());
            const double deviation = std::abs(ours[k][q] - reference[k]);
            const double allowed = 1e-3 * std::abs(reference[k]) + 1e-6 * peak;
            if (deviation / allowed > worst) {
                worst = deviation / allowed;
                worst_at = theirs->time[k];
            }
            EXPECT_LE(deviation, allowed) << c.name << ": " << c.quantities[q] << " at V1 = " << theirs->time[k]
                                          << ": gravelsim " << ours[k][q] << ", ngspice " << reference[k];
        }
        std::printf("[ diode dc ] %-22s %-10s peak %-11.4g worst deviation %.3g of the allowance (at V1 = %g)\n",
                    c.name, c.quantities[q].c_str(), peak, worst, worst_at);
    }
}

INSTANTIATE_TEST_SUITE_P(
    ParameterGroups, DiodeCharacteristic,
    ::testing::Values(
        // IS, N and RS on an instance of area 2 and multiplier 3 (RS / 6, IS x 6).
        Characteristic{"series_area_multiplier",
                       "R1 in a 10\nD1 a 0 dm area=2 m=3\n.model dm D(IS=1e-12 N=1.8 RS=5)\n",
                       "-1 1.5 0.05",
                       {"i(v1)", "v(a)"}},
        // ISR and NR: the recombination current with its generation factor
        // (VJ, M), only in forward bias (vd >= -3 N Vt).
        Characteristic{"recombination",
                       "R1 in a 100\nD1 a 0 dm\n.model dm D(IS=1e-14 ISR=1e-9 NR=2 VJ=0.7 M=0.4)\n",
                       "-0.5 1.2 0.025",
                       {"i(v1)", "v(a)"}},
        // IKF bends diffusion and recombination together; AREA scales IKF.
        Characteristic{"forward_knee",
                       "R1 in a 10\nD1 a 0 dm area=1.5\n.model dm D(IS=1e-14 N=1.1 ISR=1e-12 NR=1.9 IKF=10m)\n",
                       "0 2.5 0.05",
                       {"i(v1)", "v(a)"}},
        // BV, IBV, NBV (the knee matched to IBV at -BV), IKR in breakdown and reverse.
        Characteristic{"breakdown",
                       "R1 in a 100\nD1 a 0 dm\n.model dm D(IS=1e-12 N=1.2 BV=5 IBV=1m NBV=1.5 IKR=5m)\n",
                       "-8 0.8 0.1",
                       {"i(v1)", "v(a)"}},
        // Defaults of BV's companions: NBV = N, IBV = 1 mA, and a multiplier scaling IBV.
        Characteristic{"breakdown_defaults",
                       "R1 in a 100\nD1 a 0 dm m=2\n.model dm D(IS=1e-14 N=1.6 BV=3.3)\n",
                       "-6 0.8 0.1",
                       {"i(v1)", "v(a)"}},
        // Circuit temperature: IS and ISR through EG and XTI from TNOM, VJ
        // (the generation factor) through the band gap, breakdown re-matched.
        Characteristic{"circuit_temperature",
                       "R1 in a 100\nD1 a 0 dm\n.model dm D(IS=1e-14 N=1.3 ISR=1e-10 NR=2.2 EG=0.9 XTI=2.5 "
                       "TNOM=35 BV=10 IBV=1u VJ=0.8 M=0.3)\n.options temp=85\n",
                       "-12 1 0.1",
                       {"i(v1)", "v(a)"}},
        // Instance temperatures: DTEMP above the circuit's (.temp), TEMP instead of it.
        Characteristic{"instance_temperature",
                       "R1 in a 100\nD1 a 0 dm dtemp=40\nR2 in b 100\nD2 b 0 dm temp=-20\n"
                       ".model dm D(IS=1e-14 ISR=1e-11 NR=2 BV=6)\n.temp 50\n",
                       "-8 1 0.1",
                       {"i(v1)", "v(a)", "v(b)"}}),
    [](const ::testing::TestParamInfo<Characteristic>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace gravelsim
