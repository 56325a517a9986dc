#include "nonlinear_problem.hpp"

#include <algorithm>
#include <cmath>

#include "gravelsim/analysis/simulation_error.hpp"
#include "newton_operating_point.hpp"

namespace gravelsim {
namespace {

// Consistent restarts solved again for relations that the solved state
// moved (NonlinearDae::hold_relations), at most this many times.
constexpr int kHoldPasses = 3;

// The elements' modes settled at the start, and with them the operating
// point solved again on the run's own equations (a switch's state there
// decides the network); under UIC the modes follow the values given.
NonlinearDae& settled(NonlinearDae& dae, const MnaSystem& system, const AnalysisSpec& spec, TransientStart& start) {
    if (dae.modes().empty()) return dae;
    if (spec.tran->uic) {
        dae.settle_modes(0.0, start.x);
        return dae;
    }
    start.x = solve_newton_operating_point(system, 0.0, start.x, &dae, spec.initial_conditions);
    return dae;
}

// A point near x where no law is at a symmetric point of its own: the
// linearisation there has every slope a law can have (v |v| has none at
// v = 0, where a network would look structurally different).
std::vector<double> generic_point(std::span<const double> x) {
    std::vector<double> out(x.begin(), x.end());
    constexpr double golden = 0.6180339887498949;
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double phase = std::fmod(golden * static_cast<double>(i + 1), 1.0);
        const double sign = i % 2 == 0 ? 1.0 : -1.0;
        out[i] += sign * 1e-3 * (0.5 + phase) * (1.0 + std::abs(out[i]));
    }
    return out;
}

// The rows whose entries the laws change with the state.
std::vector<bool> law_rows(const NonlinearDae& dae, std::size_t n) {
    std::vector<bool> rows(n, false);
    for (const auto& [row, col] : dae.entries())
        if (row >= 0) rows[static_cast<std::size_t>(row)] = true;
    return rows;
}

}  // namespace

NonlinearProblem::NonlinearProblem(const MnaSystem& system, const AnalysisSpec& spec, TransientStart& start)
    : dae_(system), at_(linearise(system, settled(dae_, system, spec, start), generic_point(start.x))),
      form_(system, at_.dae, law_rows(dae_, system.size())), increment_(form_, dae_, at_), pattern_(with_increment_pattern(form_.dae(), increment_)),
      sources_(system, form_), consistent_(system, form_, &increment_), view_(form_) {
    const auto& starts = pattern_.column_starts();
    const auto& rows = pattern_.row_indices();
    for (const auto& e : increment_.entries()) {
        const auto begin = rows.begin() + starts[static_cast<std::size_t>(e.col)];
        const auto end = rows.begin() + starts[static_cast<std::size_t>(e.col) + 1];
        increment_slot_.push_back(static_cast<std::size_t>(std::lower_bound(begin, end, e.row) - rows.begin()));
    }
}

LinearDae NonlinearProblem::with_increment_pattern(const LinearDae& form, const NonlinearIncrement& increment) {
    std::vector<MatrixEntry> g, c;
    for (std::size_t j = 0; j < form.size(); ++j) {
        for (int s = form.column_starts()[j]; s < form.column_starts()[j + 1]; ++s) {
            const auto slot = static_cast<std::size_t>(s);
            const int row = form.row_indices()[slot];
            g.push_back({row, static_cast<int>(j), form.g_values()[slot]});
            if (form.c_values()[slot] != 0.0) c.push_back({row, static_cast<int>(j), form.c_values()[slot]});
        }
    }
    for (const auto& e : increment.entries()) g.push_back({e.row, e.col, 0.0});
    return LinearDae(form.size(), g, c);
}

void NonlinearProblem::residual(double t, const DelayedSignals* history, std::span<const double> z,
                                std::span<const double> zdot, std::span<double> r) {
    sources_.evaluate(t, history, 0, r);
    pattern_.residual_from(z, zdot, r);
    increment_.evaluate(t, z, zdot, false);
    const auto delta = increment_.delta();
    for (std::size_t i = 0; i < r.size(); ++i) r[i] += delta[i];
}

void NonlinearProblem::jacobian(double t, double cj, std::span<const double> z, std::span<const double> zdot,
                                std::span<double> values) {
    const auto& g = pattern_.g_values();
    const auto& c = pattern_.c_values();
    for (std::size_t s = 0; s < g.size(); ++s) values[s] = g[s] + cj * c[s];
    increment_.evaluate(t, z, zdot, true);
    const auto& entries = increment_.entries();
    const auto v = increment_.values();
    for (std::size_t k = 0; k < entries.size(); ++k) values[increment_slot_[k]] += entries[k].rate ? cj * v[k] : v[k];
}

std::vector<int> NonlinearProblem::restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                                           std::span<double> z, std::span<double> zdot,
                                           std::span<const double> charges) {
    // Relations held from the state before (an event's), then from the
    // state solved (UIC's values, a source's jump are only known then),
    // solved again while that moves one.
    dae_.hold_relations(t, x_before);
    if (charges.empty()) {
        auto jumped = consistent_.restart(t, history, x_before, z, zdot);
        for (int pass = 0; pass < kHoldPasses && dae_.hold_relations(t, view_.values(z)); ++pass)
            jumped = consistent_.restart(t, history, x_before, z, zdot);
        return jumped;
    }
    // Under UIC a junction without IC= starts at the charge its nodes' voltages
    // give it (ngspice's reading), in the linearisation the states are solved in.
    std::vector<double> with_junctions(charges.begin(), charges.end());
    const auto& entries = dae_.charge_entries();
    for (std::size_t e = 0; e < entries.size(); ++e) {
        const auto [row, col] = entries[e];
        if (row >= 0) with_junctions[static_cast<std::size_t>(row)] += at_.charges[e] * x_before[static_cast<std::size_t>(col)];
    }
    auto jumped = consistent_.restart(t, history, x_before, z, zdot, with_junctions);
    for (int pass = 0; pass < kHoldPasses && dae_.hold_relations(t, view_.values(z)); ++pass)
        jumped = consistent_.restart(t, history, x_before, z, zdot, with_junctions);
    return jumped;
}

bool NonlinearProblem::roots_read_projected() const {
    // A transformed form's unknowns are combinations of the MNA ones.
    if (form_.transformed()) return true;
    const auto reads = dae_.root_reads();
    if (!reads) return true;
    const std::vector<bool> moved = consistent_.projected_unknowns();
    return std::any_of(reads->begin(), reads->end(), [&](Unknown u) {
        return u != ground && moved.at(static_cast<std::size_t>(u));
    });
}

void NonlinearProblem::roots(double t, std::span<const double> z, std::span<double> g) {
    dae_.roots(t, view_.values(z), g);
}

bool NonlinearProblem::cross_roots(std::span<const int> found, double t, std::span<const double> z) {
    return dae_.cross_roots(found, t, view_.values(z));
}

bool NonlinearProblem::slide(std::size_t k, double t, std::span<const double> z) {
    return dae_.slide(k, t, view_.values(z));
}

}  // namespace gravelsim
