// The sparse solves of .ac and of the DC operating point equal dense solves
// of the same equations to rounding (1e-10 of the largest unknown).
//
// Neither analysis has a dense/KLU choice: `.options solver=` selects the
// transient's linear solver only, and .ac and .op always factorise with
// Eigen's SparseLU (COLAMD ordering). So the dense path compared against here
// is the test's own: the full matrices G + j omega C + D(omega) (D: delay
// lines) and G + G_dc, built entry by entry from the elements' stamps and
// solved by full-pivoting dense LU. The transient's dense/KLU comparison is
// in scale_solver_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "gravelsim/analysis/ac.hpp"
#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using Complex = std::complex<double>;
constexpr double same_to = 1e-10;

std::string read_scale_netlist(const std::string& file) {
    std::ifstream in(std::filesystem::path(GRAVELSIM_TEST_DATA_DIR) / "scale" / file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The scale netlist with an AC phasor on every current source (phases
// spread so the drives do not act in step) and an .ac sweep in place of its
// .tran card.
std::string with_ac_sweep(const std::string& text) {
    std::stringstream in(text), out;
    int source = 0;
    for (std::string line; std::getline(in, line);) {
        if (line.starts_with("I")) line += " AC 1 " + std::to_string(37 * source++);
        if (line.starts_with(".tran")) line = ".ac dec 10 0.1 100";
        if (line.starts_with(".print")) continue;
        out << line << "\n";
    }
    return out.str();
}

class KeepSolutions final : public AcSink {
public:
    void row(double f, std::span<const Complex> x) override {
        frequencies.push_back(f);
        solutions.emplace_back(x.begin(), x.end());
    }
    std::vector<double> frequencies;
    std::vector<std::vector<Complex>> solutions;
};

// (G + j omega C + D(omega)) and b_ac as full matrices, from the stamps.
Eigen::VectorXcd dense_ac_solve(const MnaSystem& system, double omega) {
    const auto n = static_cast<Eigen::Index>(system.size());
    const Eigen::MatrixXd g(system.g_matrix());
    const Eigen::MatrixXd c(system.c_matrix());
    Eigen::MatrixXcd a = g.cast<Complex>() + Complex(0, omega) * c.cast<Complex>();
    std::vector<FrequencyTerms::Entry> extra;
    std::vector<Complex> b(static_cast<std::size_t>(n));
    for (const auto& e : system.circuit().elements()) {
        if (const FrequencyTerms* terms = e->frequency_terms()) {
            terms->ac_entries(omega, extra);
            terms->add_ac_sources(omega, b);
        }
    }
    for (const auto& x : extra) a(x.row, x.col) += x.value;
    return a.fullPivLu().solve(Eigen::Map<const Eigen::VectorXcd>(b.data(), n));
}

void expect_ac_equals_dense_solve(const std::string& name, const std::string& netlist) {
    auto e = test_support::elaborate_text(netlist);
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    ASSERT_TRUE(e->circuit->analysis.ac.has_value());
    MnaSystem system(*e->circuit);
    KeepSolutions sparse;
    run_ac(system, *e->circuit->analysis.ac, sparse);
    ASSERT_GT(sparse.frequencies.size(), 10u);
    double worst = 0;
    for (std::size_t k = 0; k < sparse.frequencies.size(); ++k) {
        const Eigen::VectorXcd dense = dense_ac_solve(system, 2 * std::numbers::pi * sparse.frequencies[k]);
        ASSERT_EQ(static_cast<std::size_t>(dense.size()), sparse.solutions[k].size());
        const double peak = dense.cwiseAbs().maxCoeff();
        ASSERT_GT(peak, 0) << name << " at " << sparse.frequencies[k] << " Hz";
        double difference = 0;
        for (Eigen::Index i = 0; i < dense.size(); ++i)
            difference = std::max(difference, std::abs(sparse.solutions[k][static_cast<std::size_t>(i)] - dense[i]));
        worst = std::max(worst, difference / peak);
        EXPECT_LT(difference / peak, same_to) << name << " at " << sparse.frequencies[k] << " Hz";
    }
    std::printf("[ accuracy ] %s: sparse and dense AC solves differ by %.2e of the largest unknown (%zu frequencies)\n",
                name.c_str(), worst, sparse.frequencies.size());
}

TEST(ScaleSolversAc, Chain20_SparseLuEqualsDenseSolve) {
    expect_ac_equals_dense_solve("chain20", with_ac_sweep(read_scale_netlist("chain20.cir")));
}
TEST(ScaleSolversAc, Grid5x4_SparseLuEqualsDenseSolve) {
    expect_ac_equals_dense_solve("grid5x4", with_ac_sweep(read_scale_netlist("grid5x4.cir")));
}
TEST(ScaleSolversAc, Train3_SparseLuEqualsDenseSolve) {
    expect_ac_equals_dense_solve("train3", with_ac_sweep(read_scale_netlist("train3.cir")));
}

// Delay lines add complex entries of their own (and make run_ac analyse the
// pattern again at every frequency); weights, a force and a displacement
// source drive it.
const char* const delayed_quarter_cars =
    "two quarter cars, one actively damped with a delay\n"
    "mass body s m=400 g=9.81\n"
    "mass wheel u m=40 g=9.81\n"
    "spring ks s u k=20000\n"
    "damper bs s u b=1500\n"
    "spring kt u t k=200000\n"
    "displacement road t 0 AC 0.01\n"
    "actuator act s u sense={-0.5*i(bs)} delay=0.002\n"
    "mass body2 s2 m=350\n"
    "spring ks2 s2 s k=15000\n"
    "damper bs2 s2 0 b=900\n"
    "force push s2 0 AC 100 45\n"
    ".ac dec 20 0.1 100\n"
    ".end\n";

TEST(ScaleSolversAc, DelayedQuarterCars_SparseLuEqualsDenseSolve) {
    expect_ac_equals_dense_solve("delayed quarter cars", delayed_quarter_cars);
}

// The operating point of the same network: G plus the delay lines' DC
// entries (u(t - tau) = u(t)), with the weights as sources.
TEST(ScaleSolversAc, DelayedQuarterCars_OperatingPointEqualsDenseSolve) {
    auto e = test_support::elaborate_text(delayed_quarter_cars);
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    MnaSystem system(*e->circuit);
    const std::vector<double> sparse = solve_operating_point(system, {}, 0.0);
    Eigen::MatrixXd a(system.g_matrix());
    std::vector<FrequencyTerms::Entry> at_rest;
    for (const auto& element : system.circuit().elements())
        if (const FrequencyTerms* terms = element->frequency_terms()) terms->ac_entries(0.0, at_rest);
    ASSERT_FALSE(at_rest.empty()) << "the delay line should add DC entries";
    for (const auto& m : at_rest) a(m.row, m.col) += m.value.real();
    std::vector<double> b(system.size());
    system.sources(SourceContext{0.0, nullptr, true}, b);
    const Eigen::VectorXd dense = a.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), a.rows()));
    ASSERT_EQ(sparse.size(), static_cast<std::size_t>(dense.size()));
    const double peak = dense.cwiseAbs().maxCoeff();
    ASSERT_GT(peak, 0);
    double worst = 0;
    for (std::size_t i = 0; i < sparse.size(); ++i)
        worst = std::max(worst, std::abs(sparse[i] - dense[static_cast<Eigen::Index>(i)]));
    EXPECT_LT(worst / peak, same_to);
}

}  // namespace
}  // namespace gravelsim
