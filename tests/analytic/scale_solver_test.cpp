// The dense and the sparse (KLU) linear solvers give the same waveforms on
// the same networks, and the sparse DC operating point equals a dense solve
// of the same G: only rounding may differ (1e-9 of the peak: the same step
// sequence, residual for residual, on the 100-section chain leaves 1.7e-10).
//
// Over a long run the two are the same only to the integration tolerance:
// their rounding differences (1e-13 of the peak after 40 ms on the chain)
// eventually flip one of IDA's discrete decisions (a Newton iteration more,
// an error-test failure), after which the step sequences differ (2033
// against 2008 steps over 1 s on the chain) and so do the waveforms, by
// about the local error (1e-7 of the peak). So the 1e-9 check covers the
// first 50 ms, and the whole second is checked at 1e-5.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

constexpr double same_to = 1e-9;

std::string read_scale_netlist(const std::string& file) {
    std::ifstream in(std::filesystem::path(GRAVELSIM_TEST_DATA_DIR) / "scale" / file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The netlist printing every node (the first node of each C card), with
// `.options solver=...` and, if tstop is given, simulated only that long.
std::string variant(const std::string& text, const std::string& solver, const std::string& tstop = "") {
    std::stringstream in(text), out;
    std::vector<std::string> nodes;
    std::string print;
    for (std::string line; std::getline(in, line);) {
        if (line.starts_with("C")) {
            std::stringstream words(line);
            std::string name, node;
            words >> name >> node;
            nodes.push_back(node);
        }
        if (line.starts_with(".print")) {
            out << ".print tran";
            for (const auto& n : nodes) out << " v(" << n << ")";
            out << "\n.options solver=" << solver << "\n";
            continue;
        }
        if (!tstop.empty() && line.starts_with(".tran 1m 1")) line.replace(0, 10, ".tran 1m " + tstop);
        out << line << "\n";
    }
    return out.str();
}

void expect_same_waveforms(const std::string& file, const std::string& tstop, double tolerance) {
    const std::string text = read_scale_netlist(file);
    const test_support::Table dense = test_support::simulate(variant(text, "dense", tstop));
    const test_support::Table sparse = test_support::simulate(variant(text, "klu", tstop));
    ASSERT_EQ(dense.columns, sparse.columns);
    ASSERT_EQ(dense.rows.size(), sparse.rows.size());
    ASSERT_GT(dense.columns.size(), 2u);
    double worst = 0;
    for (std::size_t c = 1; c < dense.columns.size(); ++c) {
        const auto a = dense.values(dense.columns[c]);
        const auto b = sparse.values(dense.columns[c]);
        const double peak = test_support::peak_abs(a);
        ASSERT_GT(peak, 0) << dense.columns[c];
        worst = std::max(worst, test_support::max_abs_difference(a, b) / peak);
    }
    std::printf("[ accuracy ] %s over %s s: dense and KLU waveforms differ by %.2e of the peak (%zu signals, %zu rows)\n",
                file.c_str(), tstop.empty() ? "1" : tstop.c_str(), worst, dense.columns.size() - 1, dense.rows.size());
    EXPECT_LT(worst, tolerance);
}

TEST(ScaleSolvers, Chain20_DenseAndKlu_SameWaveformsToRounding) { expect_same_waveforms("chain20.cir", "50m", same_to); }
TEST(ScaleSolvers, Grid5x4_DenseAndKlu_SameWaveformsToRounding) { expect_same_waveforms("grid5x4.cir", "50m", same_to); }
TEST(ScaleSolvers, Train3_DenseAndKlu_SameWaveformsToRounding) { expect_same_waveforms("train3.cir", "50m", same_to); }
TEST(ScaleSolvers, Chain20_DenseAndKlu_SameWaveformsOverOneSecondToTolerance) {
    expect_same_waveforms("chain20.cir", "", 1e-5);
}
TEST(ScaleSolvers, Grid5x4_DenseAndKlu_SameWaveformsOverOneSecondToTolerance) {
    expect_same_waveforms("grid5x4.cir", "", 1e-4);
}
TEST(ScaleSolvers, Train3_DenseAndKlu_SameWaveformsOverOneSecondToTolerance) {
    expect_same_waveforms("train3.cir", "", 1e-5);
}

// A chain of n masses with springs and dampers, resistors to ground on every
// second mass so G is not only an incidence structure, and two sources.
std::string resistive_chain(int n) {
    std::ostringstream s;
    s << "chain for the operating point\n";
    for (int i = 1; i <= n; ++i) {
        const std::string prev = i == 1 ? "0" : "n" + std::to_string(i - 1);
        s << "C" << i << " n" << i << " 0 1\n";
        s << "L" << i << " n" << i << " " << prev << " " << 1e-4 * (1 + 0.01 * i) << "\n";
        s << "R" << i << " n" << i << " " << prev << " " << 0.5 + 0.001 * i << "\n";
        if (i % 2 == 0) s << "Rg" << i << " n" << i << " 0 " << 3.0 + i << "\n";
    }
    s << "Ia 0 n" << n << " SIN(0.5 10 5 0 0 30)\n";
    s << "Ib n" << n / 2 << " 0 SIN(1 3 2 0 0 0)\n";
    s << ".tran 1m 10m\n.print tran v(n1)\n.end\n";
    return s.str();
}

TEST(ScaleSolvers, OperatingPoint_SparseLuEqualsDenseSolve) {
    for (int n : {20, 400}) {
        auto e = test_support::elaborate_text(resistive_chain(n));
        ASSERT_FALSE(e->diags.has_errors()) << e->messages();
        MnaSystem system(*e->circuit);
        for (double t : {0.0, 0.013, 0.31}) {
            const std::vector<double> sparse = solve_operating_point(system, {}, t);
            const Eigen::MatrixXd g(system.g_matrix());
            std::vector<double> b(system.size());
            system.sources(SourceContext{t, nullptr, true}, b);
            const Eigen::VectorXd dense = g.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), g.rows()));
            ASSERT_EQ(sparse.size(), static_cast<std::size_t>(dense.size()));
            const double peak = dense.cwiseAbs().maxCoeff();
            ASSERT_GT(peak, 0);
            double worst = 0;
            for (std::size_t i = 0; i < sparse.size(); ++i)
                worst = std::max(worst, std::abs(sparse[i] - dense[static_cast<Eigen::Index>(i)]));
            EXPECT_LT(worst / peak, same_to) << "n = " << n << ", t = " << t;
        }
    }
}

TEST(ScaleSolvers, ResistiveChain_DenseAndKlu_GiveTheSameWaveforms) {
    std::string text = resistive_chain(100);
    const std::string print = ".print tran v(n1)\n";
    std::string all = ".print tran";
    for (int i = 1; i <= 100; i += 9) all += " v(n" + std::to_string(i) + ")";
    text.replace(text.find(print), print.size(), all + "\n.options solver=SOLVER\n");
    auto with = [&](const std::string& solver) {
        std::string t = text;
        t.replace(t.find("SOLVER"), 6, solver);
        return test_support::simulate(t);
    };
    const auto dense = with("dense");
    const auto sparse = with("klu");
    ASSERT_EQ(dense.rows.size(), sparse.rows.size());
    double worst = 0;
    for (std::size_t c = 1; c < dense.columns.size(); ++c) {
        const auto a = dense.values(dense.columns[c]);
        worst = std::max(worst, test_support::max_abs_difference(a, sparse.values(dense.columns[c])) /
                                    test_support::peak_abs(a));
    }
    EXPECT_LT(worst, same_to);
}

}  // namespace
}  // namespace gravelsim
