// .ac netlists under tests/netlists/golden/ run unchanged through ngspice's
// ac analysis and through gravelsim: the same frequencies to the last bit,
// and every .print ac column within 1e-9 relative (magnitudes, real and
// imaginary parts) or 1e-7 rad (phases) of ngspice's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/ngspice_ac.hpp"
#include "support/small_signal.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;
using test_support::NgspiceTable;
using test_support::Table;

struct AcCrossCheck {
    const char* file;
    const char* ngspice_ac;  // the arguments of the netlist's own .ac card
};

void PrintTo(const AcCrossCheck& c, std::ostream* os) { *os << c.file; }

std::string read_netlist(const char* file) {
    fs::path path = fs::path(GRAVELSIM_TEST_DATA_DIR) / "golden" / file;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// ngspice's console functions for a current's parts: im(l1) is mag(i(l1)).
std::string ngspice_vector(const std::string& header) {
    const std::size_t open = header.find('(');
    const std::string function = header.substr(0, open);
    const std::string inside = header.substr(open);
    if (function == "im") return "mag(i" + inside + ")";
    if (function == "ip") return "ph(i" + inside + ")";
    if (function == "ir") return "real(i" + inside + ")";
    if (function == "ii") return "imag(i" + inside + ")";
    if (function == "idb") return "db(i" + inside + ")";
    return header;
}

bool is_phase(const std::string& header) { return header.starts_with("vp(") || header.starts_with("ip("); }
bool is_decibel(const std::string& header) { return header.find("db(") != std::string::npos; }

class NgspiceAc : public ::testing::TestWithParam<AcCrossCheck> {};

TEST_P(NgspiceAc, SameFrequenciesAndResponse) {
    const AcCrossCheck& check = GetParam();
    const std::string netlist = read_netlist(check.file);
    Table ours = test_support::ac_table(netlist);
    ASSERT_FALSE(ours.rows.empty());
    std::vector<std::string> vectors;
    for (std::size_t c = 1; c < ours.columns.size(); ++c) vectors.push_back(ngspice_vector(ours.columns[c]));
    std::optional<NgspiceTable> reference = test_support::run_ngspice_ac(netlist, check.ngspice_ac, vectors);
    if (!reference) GTEST_SKIP() << "ngspice is not installed; the .ac cross-check of " << check.file << " needs it";

    ASSERT_EQ(ours.rows.size(), reference->time.size()) << "number of frequencies";
    for (std::size_t k = 0; k < ours.rows.size(); ++k) {
        // ngspice writes 17 significant digits, which read back to the same double.
        ASSERT_EQ(ours.rows[k][0], reference->time[k]) << "frequency #" << k;
        for (std::size_t c = 1; c < ours.columns.size(); ++c) {
            const std::string& name = ours.columns[c];
            const double mine = ours.rows[k][c];
            const double theirs = reference->columns[c - 1][k];
            if (is_phase(name)) {
                // The same angle, whichever side of +-pi each program puts it.
                const double d = std::remainder(mine - theirs, 2 * std::numbers::pi);
                EXPECT_LT(std::abs(d), 1e-7) << name << " at " << ours.rows[k][0] << " Hz: " << mine << " vs " << theirs;
            } else if (is_decibel(name)) {
                EXPECT_NEAR(mine, theirs, 1e-8) << name << " at " << ours.rows[k][0] << " Hz";
            } else {
                // Real and imaginary parts are held to 1e-9 of the whole phasor's size.
                double scale = std::abs(theirs);
                for (std::size_t o = 1; o < ours.columns.size(); ++o) {
                    const bool same_probe = ours.columns[o].substr(ours.columns[o].find('(')) == name.substr(name.find('('));
                    if (same_probe && !is_phase(ours.columns[o]) && !is_decibel(ours.columns[o]))
                        scale = std::max(scale, std::abs(reference->columns[o - 1][k]));
                }
                EXPECT_NEAR(mine, theirs, 1e-9 * scale) << name << " at " << ours.rows[k][0] << " Hz";
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(GoldenAc, NgspiceAc,
                         ::testing::Values(AcCrossCheck{"rc_ac.cir", "dec 10 1 1meg"},
                                           AcCrossCheck{"rc_ac_keywords.cir", "dec 10 1 1meg"},
                                           AcCrossCheck{"resistor_ac_value.cir", "dec 10 1 1meg"},
                                           AcCrossCheck{"rlc_ac.cir", "oct 8 10 100k"},
                                           AcCrossCheck{"halfcar_ac.cir", "lin 200 0.05 10"},
                                           AcCrossCheck{"dialect_ac_magnitude.cir", "dec 10 1 1meg"},
                                           AcCrossCheck{"diode_junction_ac.cir", "dec 5 1k 100meg"}),
                         [](const auto& info) {
                             std::string name = info.param.file;
                             return name.substr(0, name.find('.'));
                         });

// The frequency grids alone, on grids whose last point is or is not on
// fstop, against ngspice's own ac command on a trivial circuit.
class NgspiceAcGrid : public ::testing::TestWithParam<const char*> {};

TEST_P(NgspiceAcGrid, SameFrequenciesToTheLastBit) {
    const std::string args = GetParam();
    const std::string netlist = "grid\nV1 in 0 AC 1\nR1 in 0 1\n.ac " + args + "\n.print ac vm(in)\n";
    Table ours = test_support::ac_table(netlist);
    std::optional<NgspiceTable> reference = test_support::run_ngspice_ac(netlist, args, {"vm(in)"});
    if (!reference) GTEST_SKIP() << "ngspice is not installed; the grid of .ac " << args << " is checked against it";
    ASSERT_EQ(ours.rows.size(), reference->time.size());
    for (std::size_t k = 0; k < ours.rows.size(); ++k) EXPECT_EQ(ours.rows[k][0], reference->time[k]) << k;
}

INSTANTIATE_TEST_SUITE_P(Grids, NgspiceAcGrid,
                         ::testing::Values("dec 10 1 1k", "dec 3 10 1000", "dec 10 1 7", "dec 7 1k 1meg",
                                           "dec 10 1k 2k", "dec 1000 0.1 100", "oct 2 1 10", "oct 5 3 300",
                                           "lin 7 0.1 1.3", "lin 1000 0.5 50", "lin 1 5 5"));

}  // namespace
}  // namespace gravelsim
