#include "gravelsim/analysis/ac.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/mna/nonlinear_dae.hpp"

namespace gravelsim {

std::vector<double> ac_frequencies(const AcSpec& spec, double reltol) {
    // ngspice's own arithmetic (acan.c), so both programs solve at the same
    // frequencies to the last bit: a ratio (or step) computed once, the
    // frequencies accumulated by repeated multiplication (addition), and the
    // sweep ended once past fstop by more than reltol of a step.
    const double start = spec.fstart;
    const double stop = spec.fstop;
    const auto steps = static_cast<double>(spec.points);
    double delta = 0;
    switch (spec.sweep) {
        case AcSpec::Sweep::dec: {
            // The ratio is adjusted so the last point lands on fstop, giving
            // floor(N * decades) steps. With no whole step in the span
            // ngspice 39 divides by zero and never ends; gravelsim then keeps
            // N points per decade (one point when fstart = fstop).
            const double whole_steps = std::floor(std::abs(std::log10(stop / start)) * steps);
            if (whole_steps >= 1) delta = std::exp(std::log(stop / start) / whole_steps);
            else delta = stop == start ? 1.0 : std::exp(std::log(10.0) / steps);
            break;
        }
        case AcSpec::Sweep::oct: delta = std::exp(std::log(2.0) / steps); break;
        // ngspice 39 gives `lin 2` only fstart; gravelsim gives both ends.
        case AcSpec::Sweep::lin: delta = spec.points > 1 ? (stop - start) / (steps - 1.0) : 0.0; break;
    }
    const bool linear = spec.sweep == AcSpec::Sweep::lin;
    const double tolerance = linear ? delta * reltol : delta * stop * reltol;
    std::vector<double> f;
    for (double freq = start; freq <= stop + tolerance;) {
        f.push_back(freq);
        // ngspice ends a sweep that cannot advance after its first point.
        if (linear ? delta == 0.0 : delta == 1.0) break;
        freq = linear ? freq + delta : freq * delta;
    }
    return f;
}

void run_ac(const MnaSystem& system, const AcSpec& spec, AcSink& sink) {
    using Complex = std::complex<double>;
    const auto n = static_cast<Eigen::Index>(system.size());
    // A nonlinear network is solved linearised at its DC operating point, as in SPICE.
    std::optional<LinearDae> small_signal;
    if (system.is_nonlinear()) small_signal = linearised_at_operating_point(system);
    const LinearDae& equations = small_signal ? *small_signal : system.dae();
    const auto& starts = equations.column_starts();
    const auto& rows = equations.row_indices();
    const auto& g = equations.g_values();
    const auto& c = equations.c_values();
    Eigen::SparseLU<Eigen::SparseMatrix<Complex>, Eigen::COLAMDOrdering<int>> lu;
    std::vector<Complex> b(static_cast<std::size_t>(n));
    std::vector<FrequencyTerms::Entry> extra;
    bool analysed = false;
    for (double f : ac_frequencies(spec, system.circuit().analysis.options.reltol)) {
        const double omega = 2.0 * std::numbers::pi * f;
        std::vector<Eigen::Triplet<Complex>> triplets;
        triplets.reserve(equations.nonzeros());
        for (Eigen::Index j = 0; j < n; ++j) {
            for (int s = starts[static_cast<std::size_t>(j)]; s < starts[static_cast<std::size_t>(j) + 1]; ++s) {
                auto slot = static_cast<std::size_t>(s);
                // Every pattern slot is kept, even zero, so the symbolic analysis is reused.
                triplets.emplace_back(rows[slot], j, Complex(g[slot], omega * c[slot]));
            }
        }
        extra.clear();
        std::fill(b.begin(), b.end(), Complex{});
        for (const auto& e : system.circuit().elements()) {
            if (const FrequencyTerms* terms = e->frequency_terms()) {
                terms->ac_entries(omega, extra);
                terms->small_signal_entries(extra);
                terms->add_ac_sources(omega, b);
            }
        }
        for (const auto& x : extra) triplets.emplace_back(x.row, x.col, x.value);
        Eigen::SparseMatrix<Complex> a(n, n);
        a.setFromTriplets(triplets.begin(), triplets.end());
        a.makeCompressed();
        if (!analysed || !extra.empty()) {
            lu.analyzePattern(a);
            analysed = true;
        }
        lu.factorize(a);
        Eigen::VectorXcd x;
        bool ok = lu.info() == Eigen::Success;
        if (ok) {
            x = lu.solve(Eigen::Map<Eigen::VectorXcd>(b.data(), n));
            ok = lu.info() == Eigen::Success && x.allFinite();
        }
        if (!ok) {
            throw SimulationError(fmt::format("the AC system is singular at f = {} Hz (a node with no path to ground "
                                              "at that frequency, or a loop of voltage sources)",
                                              f));
        }
        sink.row(f, std::span<const Complex>(x.data(), static_cast<std::size_t>(n)));
    }
}

}  // namespace gravelsim
