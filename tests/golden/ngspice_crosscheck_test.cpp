// Netlists under tests/netlists/golden/ run unchanged through ngspice and
// through gravelsim (its own default tolerances); every .print column must
// agree with ngspice within 1e-3 of that signal's peak at every output row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "support/ngspice_runner.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;
using test_support::NgspiceTable;
using test_support::Table;

constexpr double allowed_fraction_of_peak = 1e-3;

struct CrossCheck {
    const char* file;
    // The arguments of ngspice's `tran` command: the netlist's TSTEP and TSTOP
    // (PULSE and SIN defaults depend on them), TSTART 0 and a small TMAX so
    // ngspice's own trapezoidal error and the linear interpolation of its
    // time points onto gravelsim's grid stay far below the tolerance.
    const char* ngspice_tran;
};

void PrintTo(const CrossCheck& c, std::ostream* os) { *os << c.file; }

std::string read_netlist(const char* file) {
    fs::path path = fs::path(GRAVELSIM_TEST_DATA_DIR) / "golden" / file;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// gravelsim's header names the flattened element ("i(x1.l1)"); ngspice keeps
// the element letter in front of the instance path ("i(l.x1.l1)"). Node names
// ("v(x1.mid)") are spelled alike.
std::string ngspice_vector(const std::string& header) {
    if (!header.starts_with("i(") || header.find('.') == std::string::npos) return header;
    std::string path = header.substr(2, header.size() - 3);
    std::size_t last_dot = path.rfind('.');
    char letter = path[last_dot + 1];
    return fmt::format("i({}.{})", letter, path);
}

// ngspice's value at time t, linear between its accepted time points.
double interpolate(const std::vector<double>& time, const std::vector<double>& values, double t) {
    auto it = std::lower_bound(time.begin(), time.end(), t);
    if (it == time.begin()) return values.front();
    if (it == time.end()) return values.back();
    auto i = static_cast<std::size_t>(it - time.begin());
    if (time[i] == t) return values[i];
    double f = (t - time[i - 1]) / (time[i] - time[i - 1]);
    return values[i - 1] + f * (values[i] - values[i - 1]);
}

class NgspiceCrossCheck : public ::testing::TestWithParam<CrossCheck> {};

TEST_P(NgspiceCrossCheck, EveryPrintedSignal_AgreesWithNgspiceWithin1e3OfPeak) {
    const CrossCheck& c = GetParam();
    const std::string netlist = read_netlist(c.file);

    Table ours = test_support::simulate(netlist);
    ASSERT_GT(ours.columns.size(), 1u) << c.file << " printed nothing";
    ASSERT_FALSE(ours.rows.empty());

    std::vector<std::string> vectors;
    for (std::size_t j = 1; j < ours.columns.size(); ++j) vectors.push_back(ngspice_vector(ours.columns[j]));
    auto theirs = test_support::run_ngspice(netlist, c.ngspice_tran, vectors);
    if (!theirs) GTEST_SKIP() << "ngspice not installed";
    ASSERT_GT(theirs->time.size(), 10u);
    // The whole span must be covered or the interpolation would extrapolate.
    EXPECT_NEAR(theirs->time.back(), ours.rows.back()[0], 1e-12 * ours.rows.back()[0]);

    const std::vector<double> time = ours.values("time");
    for (std::size_t j = 1; j < ours.columns.size(); ++j) {
        const std::string& name = ours.columns[j];
        const std::vector<double>& reference = theirs->columns[j - 1];
        double peak = test_support::peak_abs(reference);
        double worst = 0;
        double worst_time = 0;
        for (std::size_t r = 0; r < ours.rows.size(); ++r) {
            double d = std::abs(ours.rows[r][j] - interpolate(theirs->time, reference, time[r]));
            if (d > worst) {
                worst = d;
                worst_time = time[r];
            }
        }
        ASSERT_GT(peak, 0.0) << c.file << ": " << name << " is identically zero in ngspice; the case tests nothing";
        std::printf("[ crosscheck ] %-20s %-16s peak %-12.6g max deviation %-12.4g = %.3g of peak (at t = %g)\n", c.file,
                    name.c_str(), peak, worst, worst / peak, worst_time);
        EXPECT_LE(worst, allowed_fraction_of_peak * peak)
            << c.file << ": " << name << " (ngspice " << vectors[j - 1] << ") deviates by " << worst << " at t = "
            << worst_time << " s; peak " << peak;
    }
}

INSTANTIATE_TEST_SUITE_P(
    GoldenNetlists, NgspiceCrossCheck,
    ::testing::Values(CrossCheck{"rc_step.cir", "10u 5m 0 0.2u"},
                      CrossCheck{"rl_step.cir", "2u 1m 0 0.05u"},
                      CrossCheck{"rlc_pulse.cir", "10u 10m 0 0.2u"},
                      CrossCheck{"pwl_rc.cir", "10u 6m 0 0.2u"},
                      CrossCheck{"two_mass_sin.cir", "1m 3 0 20u"},
                      CrossCheck{"controlled_chain.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"subckt_params.cir", "1u 500u 0 20n"},
                      CrossCheck{"uic_lc.cir", "1u 1m 0 10n uic"},
                      CrossCheck{"ic_hold.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"ic_uic_node.cir", "5u 2m 0 20n uic"},
                      CrossCheck{"param_expr.cir", "5u 3m 0 50n"},
                      CrossCheck{"b_source_rc.cir", "20u 6m 0 0.2u"},
                      CrossCheck{"b_source_feedback.cir", "10u 5m 0 0.1u"},
                      CrossCheck{"b_source_pwl.cir", "20u 6m 0 0.1u"},
                      CrossCheck{"eg_value.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"diode_rectifier.cir", "1u 300u 0 10n"},
                      CrossCheck{"diode_clipper.cir", "5u 3m 0 50n"},
                      CrossCheck{"diode_ic_hold.cir", "10u 3m 0 20n"},
                      CrossCheck{"diode_d1n914.cir", "50n 30u 0 1n"},
                      CrossCheck{"diode_d1n914_isr.cir", "50n 30u 0 1n"},
                      CrossCheck{"diode_zener_clipper.cir", "0.5u 150u 0 5n"},
                      CrossCheck{"source_forms.cir", "10u 3m 0 0.2u"},
                      CrossCheck{"exp_sffm.cir", "5u 3m 0 5n"},
                      CrossCheck{"pwl_delay_repeat.cir", "5u 3m 0 0.1u"},
                      CrossCheck{"value_keywords.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"print_all.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"mutual_inductance.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"user_functions.cir", "10u 2m 0 0.1u"},
                      CrossCheck{"subckt_model.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"switch_rc.cir", "10u 3m 0 10n"},
                      CrossCheck{"passive_models.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"subckt_ic_nodeset.cir", "10u 4m 0 0.1u"},
                      CrossCheck{"am_source.cir", "2u 2m 0 20n"},
                      CrossCheck{"peer_suite_forms.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"uic_coupled.cir", "0.1m 40m 0 1u uic"},
                      CrossCheck{"poly_sources.cir", "10u 2m 0 0.1u"},
                      CrossCheck{"transmission_line.cir", "10p 20n 0 0.2p"},
                      CrossCheck{"dialect_sine.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_ternary.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_ac_forms.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_paren_nodes.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_options_text.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_instance_m.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_table.cir", "10u 3m 0 0.1u"},
                      CrossCheck{"dialect_current_switch.cir", "10u 3m 0 10n"},
                      CrossCheck{"dialect_control_only.cir", "10u 3m 0 0.1u"}),
    [](const ::testing::TestParamInfo<CrossCheck>& info) {
        std::string name = info.param.file;
        name = name.substr(0, name.find('.'));
        std::string out;
        bool upper = true;
        for (char ch : name) {
            if (ch == '_') {
                upper = true;
                continue;
            }
            out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
            upper = false;
        }
        return out;
    });

// The vector-name mapping itself, since a wrong mapping would make ngspice
// fail rather than silently compare the wrong signal.
TEST(NgspiceVectorName, HierarchicalInductorCurrent_KeepsTheElementLetterInFront) {
    EXPECT_EQ(ngspice_vector("i(x1.l1)"), "i(l.x1.l1)");
    EXPECT_EQ(ngspice_vector("i(x3.xa.l1)"), "i(l.x3.xa.l1)");
    EXPECT_EQ(ngspice_vector("i(v1)"), "i(v1)");
    EXPECT_EQ(ngspice_vector("v(x1.mid)"), "v(x1.mid)");
    EXPECT_EQ(ngspice_vector("v(a,b)"), "v(a,b)");
}

}  // namespace
}  // namespace gravelsim
