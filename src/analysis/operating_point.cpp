#include "gravelsim/analysis/operating_point.hpp"
#include "newton_operating_point.hpp"
#include "singular_culprits.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/mna/nonlinear_dae.hpp"

namespace gravelsim {
namespace {

// The edges that fix a voltage difference at DC (V, E, H, delay lines, and
// inductors, which are shorts there), to say what a .ic holds against.
class FixedVoltages final : public TopologyGraph {
public:
    void dc_path(Unknown, Unknown, const Element&) override {}
    void voltage_constraint(Unknown a, Unknown b, const Element& by) override { edges.push_back({a, b, &by, false}); }
    void inductive(Unknown a, Unknown b, const Element& by) override { edges.push_back({a, b, &by, true}); }
    void capacitive(Unknown, Unknown, const Element&) override {}
    void touches(Unknown, const Element&) override {}
    struct Edge {
        Unknown a, b;
        const Element* by;
        bool inductor;
    };
    std::vector<Edge> edges;
};

// The elements through which `node` is tied by fixed voltages to ground or
// to another held node; empty if it is not.
std::vector<std::string> fixers_of(const FixedVoltages& graph, Unknown node, const std::vector<NodeInitialCondition>& held,
                                   bool through_inductors) {
    std::vector<std::pair<Unknown, const Element*>> came_from;  // visited node, edge used to reach it
    std::vector<Unknown> queue{node};
    came_from.emplace_back(node, nullptr);
    auto visited = [&](Unknown u) {
        return std::any_of(came_from.begin(), came_from.end(), [&](const auto& c) { return c.first == u; });
    };
    auto is_anchor = [&](Unknown u) {
        if (u == ground) return true;
        return u != node && std::any_of(held.begin(), held.end(), [&](const auto& h) { return h.node == u; });
    };
    std::vector<std::string> path;
    for (std::size_t head = 0; head < queue.size(); ++head) {
        Unknown u = queue[head];
        for (const auto& e : graph.edges) {
            if (e.inductor && !through_inductors) continue;
            Unknown other = e.a == u ? e.b : (e.b == u ? e.a : u);
            if (other == u || visited(other)) continue;
            came_from.emplace_back(other, e.by);
            if (is_anchor(other)) {
                // Walk back to the held node.
                for (Unknown at = other; at != node;) {
                    auto it = std::find_if(came_from.begin(), came_from.end(), [&](const auto& c) { return c.first == at; });
                    path.push_back(fmt::format("{} '{}'", it->second->kind(), it->second->name()));
                    Unknown a = 0, b = 0;
                    for (const auto& f : graph.edges)
                        if (f.by == it->second) { a = f.a; b = f.b; }
                    at = a == at ? b : a;
                }
                return path;
            }
            queue.push_back(other);
        }
    }
    return path;
}

}  // namespace

namespace {

// G (plus the DC stamps) with one extra row and column per hold: the
// current that holds the node, and the hold's equation v = value - eps j
// (eps = 0: a hard hold; eps > 0: a Norton source of conductance 1/eps).
struct OperatingPointSolve {
    Eigen::SparseMatrix<double> a;
    std::vector<double> x;
    bool ok = false;
};

OperatingPointSolve solve_with_holds(const MnaSystem& system, const std::vector<NodeInitialCondition>& held, double t,
                                     double eps, std::span<const SweptSource> swept = {}) {
    const auto n = static_cast<Eigen::Index>(system.size());
    const auto m = static_cast<Eigen::Index>(held.size());
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(system.nonzeros() + 3 * held.size());
    const auto& starts = system.column_starts();
    const auto& rows = system.row_indices();
    const auto& g = system.g_values();
    for (Eigen::Index j = 0; j < n; ++j) {
        for (int s = starts[static_cast<std::size_t>(j)]; s < starts[static_cast<std::size_t>(j) + 1]; ++s) {
            auto slot = static_cast<std::size_t>(s);
            if (g[slot] != 0.0) triplets.emplace_back(rows[slot], j, g[slot]);
        }
    }
    // A delay line at rest: u(t - tau) = u(t), its frequency terms at omega = 0.
    std::vector<FrequencyTerms::Entry> at_rest;
    for (const auto& e : system.circuit().elements())
        if (const FrequencyTerms* terms = e->frequency_terms()) terms->ac_entries(0.0, at_rest);
    for (const auto& entry : at_rest) triplets.emplace_back(entry.row, entry.col, entry.value.real());
    for (Eigen::Index k = 0; k < m; ++k) {
        Unknown node = held[static_cast<std::size_t>(k)].node;
        triplets.emplace_back(node, n + k, 1.0);
        triplets.emplace_back(n + k, node, 1.0);
        if (eps > 0) triplets.emplace_back(n + k, n + k, eps);
    }
    OperatingPointSolve out;
    out.a.resize(n + m, n + m);
    out.a.setFromTriplets(triplets.begin(), triplets.end());
    out.a.makeCompressed();

    std::vector<double> b_all(static_cast<std::size_t>(n + m), 0.0);
    SourceContext ctx{t, nullptr, true};
    ctx.swept = swept;
    system.sources(ctx, std::span<double>(b_all.data(), static_cast<std::size_t>(n)));
    for (Eigen::Index k = 0; k < m; ++k) b_all[static_cast<std::size_t>(n + k)] = held[static_cast<std::size_t>(k)].value;
    Eigen::Map<Eigen::VectorXd> b(b_all.data(), n + m);

    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(out.a);
    out.ok = lu.info() == Eigen::Success;
    if (out.ok) {
        Eigen::VectorXd x = lu.solve(b);
        out.ok = lu.info() == Eigen::Success && x.allFinite();
        if (out.ok) out.x.assign(x.data(), x.data() + n);
    }
    return out;
}

std::string joined_list(const std::vector<std::string>& items) {
    std::string list;
    for (std::size_t k = 0; k < items.size(); ++k) list += (k ? ", " : "") + items[k];
    return list;
}

// The holds' limit of infinite conductance, which ngspice approximates by
// 1e10 S, at a cost: that hold's rounding reaches the finite currents (4e-4
// of them in tests). A hold resistance of 1e-5 of the network's smallest
// resistance, extrapolated to zero from it and its double (the error is
// linear in it), gives the limit to rounding of the network itself.
constexpr double hold_resistance_fraction = 1e-5;

// The first state (an unknown with a capacitance or inductance in its
// column) that has no limit as the hold resistance goes to zero: halving
// that resistance nearly doubles it (the hold's current, flowing in the
// source that wins, sensed by a CCVS or CCCS into an inductor or a
// capacitor), where a convergent state moves by O(resistance).
std::optional<Unknown> unbounded_state(const MnaSystem& system, const std::vector<double>& soft,
                                       const std::vector<double>& softer) {
    const Eigen::SparseMatrix<double> c = system.c_matrix();
    for (Eigen::Index j = 0; j < c.outerSize(); ++j) {
        bool state = false;
        for (Eigen::SparseMatrix<double>::InnerIterator it(c, j); it; ++it) state = state || it.value() != 0.0;
        if (!state) continue;
        const auto k = static_cast<std::size_t>(j);
        const double size = std::max(std::abs(soft[k]), std::abs(softer[k]));
        if (size > 1e-9 && std::abs(soft[k] - softer[k]) > 0.1 * size) return static_cast<Unknown>(j);
    }
    return std::nullopt;
}

}  // namespace

std::vector<double> solve_operating_point(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                          double t) {
    HeldOperatingPoint op = solve_held_operating_point(system, held, t);
    return std::move(op.x);
}

namespace {

// Where the holds contradict the network: a warning per hold that sources
// fix (empty where none does). Throws for a hold that an inductor ties to a
// fixed voltage, whose ngspice hold current would flow on through it.
std::vector<std::string> hold_conflicts(const MnaSystem& system, const std::vector<NodeInitialCondition>& held) {
    FixedVoltages graph;
    for (const auto& e : system.circuit().elements()) e->describe_topology(graph);
    std::vector<std::string> warnings;
    for (const auto& ic : held) {
        const std::string& label = system.circuit().unknown_name(ic.node);
        std::vector<std::string> by_sources = fixers_of(graph, ic.node, held, false);
        if (!by_sources.empty()) {
            warnings.push_back(fmt::format(
                ".ic {}={:g} conflicts with {}, which fix{} that node at DC: as with ngspice's holds (1e10 S "
                "Norton sources) the sources win and conflicting holds meet halfway; the row at t = 0 is the "
                "state just after the holds are released",
                label, ic.value, joined_list(by_sources), by_sources.size() == 1 ? "es" : ""));
            continue;
        }
        std::vector<std::string> through_inductors = fixers_of(graph, ic.node, held, true);
        if (through_inductors.empty()) continue;
        throw SimulationError(fmt::format(
            "the DC operating point is singular: .ic {}={:g} holds a node whose voltage the network already fixes "
            "at DC (through {}; an inductor is a short there); remove that .ic value, or use '.tran ... uic' to "
            "start from it instead (ngspice's 1e10 S hold would drive its current on through the inductor)",
            label, ic.value, joined_list(through_inductors)));
    }
    return warnings;
}

std::string holds_list(const MnaSystem& system, const std::vector<NodeInitialCondition>& held) {
    std::vector<std::string> holds;
    for (const auto& ic : held) holds.push_back(fmt::format("{}={:g}", system.circuit().unknown_name(ic.node), ic.value));
    return joined_list(holds);
}

// The holds' limit of zero resistance from the operating points with the
// hold resistance eps and 2 eps (its error is linear in eps); throws where
// a state has no limit.
HeldOperatingPoint extrapolated_holds(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                      std::vector<double> soft, const std::vector<double>& softer,
                                      std::vector<std::string> warnings) {
    if (const auto state = unbounded_state(system, soft, softer)) {
        throw SimulationError(fmt::format(
            "the DC operating point has no limit: the .ic holds {} conflict with the sources, and the "
            "current of a hold that a source overrides (unbounded as the hold's resistance goes to zero; "
            "ngspice's 1e10 S makes it 1e10 A per volt of conflict) reaches {}, a state, through the "
            "network (a source controlled by that current); remove the conflicting .ic values, or use "
            "'.tran ... uic' to start from them instead",
            holds_list(system, held), system.circuit().unknown_name(*state)));
    }
    for (std::size_t i = 0; i < soft.size(); ++i) soft[i] = 2 * soft[i] - softer[i];
    return {std::move(soft), true, std::move(warnings)};
}

// The hold resistance: hold_resistance_fraction of the network's smallest resistance.
double hold_resistance(const MnaSystem& system) {
    double largest = 0.0;
    for (double g : system.g_values()) largest = std::max(largest, std::abs(g));
    return hold_resistance_fraction / std::max(largest, 1e-300);
}

HeldOperatingPoint nonlinear_held_operating_point(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                                  double t) {
    try {
        return {solve_newton_operating_point(system, t, {}, nullptr, held), false, {}};
    } catch (const SimulationError& e) {
        std::vector<std::string> warnings = hold_conflicts(system, held);
        if (warnings.empty())
            throw SimulationError(fmt::format("{} (with the .ic holds {})", e.what(), holds_list(system, held)));
        // The sources win against the holds, as on the linear path.
        const double eps = hold_resistance(system);
        std::vector<double> soft = solve_newton_operating_point(system, t, {}, nullptr, held, eps);
        std::vector<double> softer = solve_newton_operating_point(system, t, soft, nullptr, held, 2 * eps);
        return extrapolated_holds(system, held, std::move(soft), softer, std::move(warnings));
    }
}

}  // namespace

HeldOperatingPoint solve_held_operating_point(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                              double t) {
    if (system.is_nonlinear()) {
        if (held.empty()) return {solve_newton_operating_point(system, t, {}), false, {}};
        return nonlinear_held_operating_point(system, held, t);
    }
    OperatingPointSolve hard = solve_with_holds(system, held, t, 0.0);
    if (hard.ok) return {std::move(hard.x), false, {}};
    if (!held.empty()) {
        std::vector<std::string> warnings = hold_conflicts(system, held);
        if (!warnings.empty()) {
            const double eps = hold_resistance(system);
            OperatingPointSolve soft = solve_with_holds(system, held, t, eps);
            OperatingPointSolve softer = solve_with_holds(system, held, t, 2 * eps);
            if (soft.ok && softer.ok) return extrapolated_holds(system, held, std::move(soft.x), softer.x, std::move(warnings));
        }
    }
    throw SimulationError(fmt::format("the DC operating point is singular; the network does not determine {}",
                                      singular_culprits(hard.a, system.circuit())));
}

std::vector<double> solve_swept_operating_point(const MnaSystem& system, std::span<const SweptSource> swept,
                                                std::vector<double> guess) {
    if (system.is_nonlinear()) {
        try {
            return solve_newton_operating_point(system, 0.0, std::move(guess), nullptr, {}, 0.0, swept);
        } catch (const NonlinearNetworkError& e) {
            throw SimulationError(e.what());
        }
    }
    OperatingPointSolve solved = solve_with_holds(system, {}, 0.0, 0.0, swept);
    if (solved.ok) return std::move(solved.x);
    throw SimulationError(fmt::format("the DC operating point is singular; the network does not determine {}",
                                      singular_culprits(solved.a, system.circuit())));
}

namespace {

// Whether every nonlinear element's Jacobian is the same at any point (a B
// source whose law is linear): then its small-signal network needs no
// operating point. Probed at three unrelated points.
bool jacobian_is_constant(NonlinearDae& dae) {
    if (!dae.modes().empty()) return false;
    std::vector<double> first_entries, first_charges;
    for (int probe = 0; probe < 3; ++probe) {
        std::vector<double> x(dae.size());
        for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(1.7 * static_cast<double>(i + 1) + 2.3 * probe);
        dae.load_elements(0.0, x, {}, true);
        const auto entries = dae.entry_values();
        const auto charges = dae.charge_values();
        if (probe == 0) {
            first_entries.assign(entries.begin(), entries.end());
            first_charges.assign(charges.begin(), charges.end());
            continue;
        }
        const auto same = [](std::span<const double> a, const std::vector<double>& b) {
            for (std::size_t k = 0; k < b.size(); ++k)
                if (std::abs(a[k] - b[k]) > 1e-12 * (std::abs(a[k]) + std::abs(b[k]))) return false;
            return true;
        };
        if (!same(entries, first_entries) || !same(charges, first_charges)) return false;
    }
    return true;
}

}  // namespace

LinearDae linearised_at_operating_point(const MnaSystem& system) {
    try {
        NonlinearDae dae(system);
        std::vector<double> x;
        try {
            x = solve_operating_point(system, system.circuit().analysis.initial_conditions, 0.0);
        } catch (const SimulationError&) {
            // A network that has no DC operating point (a free mass) whose
            // nonlinear elements are linear laws linearises anywhere, as a
            // linear network is analysed without one.
            if (!jacobian_is_constant(dae)) throw;
            x.assign(system.size(), 0.0);
        }
        if (!dae.modes().empty()) x = solve_newton_operating_point(system, 0.0, x, &dae);  // the switches' states
        return dae.linearised(0.0, x);
    } catch (const NonlinearNetworkError& e) {
        throw SimulationError(e.what());
    }
}

}  // namespace gravelsim
