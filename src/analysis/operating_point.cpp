#include "gravelsim/analysis/operating_point.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"

namespace gravelsim {
namespace {

// Names the unknowns that carry the null space of a singular matrix, so the
// user learns where the network is under-determined.
std::string singular_culprits(const Eigen::SparseMatrix<double>& a, const Circuit& circuit) {
    constexpr Eigen::Index dense_limit = 2000;
    std::vector<std::pair<double, Eigen::Index>> weights;
    if (a.rows() <= dense_limit) {
        Eigen::MatrixXd dense(a);
        Eigen::FullPivLU<Eigen::MatrixXd> lu(dense);
        Eigen::MatrixXd kernel = lu.kernel();
        for (Eigen::Index i = 0; i < kernel.rows(); ++i) weights.emplace_back(kernel.row(i).norm(), i);
    } else {
        Eigen::VectorXd row_norm = Eigen::VectorXd::Zero(a.rows());
        for (Eigen::Index k = 0; k < a.outerSize(); ++k)
            for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it) row_norm[it.row()] += std::abs(it.value());
        for (Eigen::Index i = 0; i < a.rows(); ++i)
            if (row_norm[i] == 0.0) weights.emplace_back(1.0, i);
    }
    std::sort(weights.begin(), weights.end(), [](auto& x, auto& y) { return x.first > y.first; });
    std::string names;
    std::size_t shown = 0;
    for (const auto& [w, i] : weights) {
        if (w < 1e-9 || shown == 6) break;
        std::string name = i < static_cast<Eigen::Index>(circuit.unknown_count())
                               ? circuit.unknown_name(static_cast<Unknown>(i))
                               : fmt::format("the .ic constraint #{}", i - static_cast<Eigen::Index>(circuit.unknown_count()) + 1);
        names += (names.empty() ? "" : ", ") + name;
        ++shown;
    }
    return names.empty() ? "(could not isolate the unknowns)" : names;
}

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

std::vector<NodeInitialCondition> holds_to_apply(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                                 std::vector<std::string>& warnings) {
    if (held.empty()) return held;
    FixedVoltages graph;
    for (const auto& e : system.circuit().elements()) e->describe_topology(graph);
    std::vector<NodeInitialCondition> kept;
    for (const auto& ic : held) {
        std::vector<std::string> fixers = fixers_of(graph, ic.node, kept, false);
        if (fixers.empty()) {
            kept.push_back(ic);
            continue;
        }
        std::string list;
        for (std::size_t k = 0; k < fixers.size(); ++k) list += (k ? ", " : "") + fixers[k];
        warnings.push_back(fmt::format(".ic {}={:g} is not applied: {} already fix{} that node's voltage, which the "
                                       "operating point keeps",
                                       system.circuit().unknown_name(ic.node), ic.value, list,
                                       fixers.size() == 1 ? "es" : ""));
    }
    return kept;
}

std::vector<double> solve_operating_point(const MnaSystem& system, const std::vector<NodeInitialCondition>& held,
                                          double t) {
    const auto n = static_cast<Eigen::Index>(system.size());
    const auto m = static_cast<Eigen::Index>(held.size());
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(system.nonzeros() + 2 * held.size());
    const auto& starts = system.column_starts();
    const auto& rows = system.row_indices();
    const auto& g = system.g_values();
    for (Eigen::Index j = 0; j < n; ++j) {
        for (int s = starts[static_cast<std::size_t>(j)]; s < starts[static_cast<std::size_t>(j) + 1]; ++s) {
            auto slot = static_cast<std::size_t>(s);
            if (g[slot] != 0.0) triplets.emplace_back(rows[slot], j, g[slot]);
        }
    }
    Stamper dc_extra;
    for (const auto& e : system.circuit().elements()) e->stamp_dc_extra(dc_extra);
    for (const auto& m : dc_extra.g_entries()) triplets.emplace_back(m.row, m.col, m.value);
    // Each held node gets an extra unknown: the current that holds it.
    for (Eigen::Index k = 0; k < m; ++k) {
        Unknown node = held[static_cast<std::size_t>(k)].node;
        triplets.emplace_back(node, n + k, 1.0);
        triplets.emplace_back(n + k, node, 1.0);
    }
    Eigen::SparseMatrix<double> a(n + m, n + m);
    a.setFromTriplets(triplets.begin(), triplets.end());
    a.makeCompressed();

    std::vector<double> b_all(static_cast<std::size_t>(n + m), 0.0);
    system.sources(SourceContext{t, nullptr, true}, std::span<double>(b_all.data(), static_cast<std::size_t>(n)));
    for (Eigen::Index k = 0; k < m; ++k) b_all[static_cast<std::size_t>(n + k)] = held[static_cast<std::size_t>(k)].value;
    Eigen::Map<Eigen::VectorXd> b(b_all.data(), n + m);

    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(a);
    Eigen::VectorXd x;
    bool ok = lu.info() == Eigen::Success;
    if (ok) {
        x = lu.solve(b);
        ok = lu.info() == Eigen::Success && x.allFinite();
    }
    if (!ok && m > 0) {
        // A hold on a node the network already fixes is the usual cause: say which.
        FixedVoltages graph;
        for (const auto& e : system.circuit().elements()) e->describe_topology(graph);
        for (const auto& ic : held) {
            std::vector<std::string> fixers = fixers_of(graph, ic.node, held, true);
            if (fixers.empty()) continue;
            std::string list;
            for (std::size_t k = 0; k < fixers.size(); ++k) list += (k ? ", " : "") + fixers[k];
            const std::string& label = system.circuit().unknown_name(ic.node);
            throw SimulationError(fmt::format(
                "the DC operating point is singular: .ic {}={:g} holds a node whose voltage the network already fixes "
                "at DC (through {}; an inductor is a short there); remove that .ic value, or use '.tran ... uic' to "
                "start from it instead",
                label, ic.value, list));
        }
    }
    if (!ok) {
        throw SimulationError(fmt::format("the DC operating point is singular; the network does not determine {}",
                                          singular_culprits(a, system.circuit())));
    }
    return std::vector<double>(x.data(), x.data() + n);
}

}  // namespace gravelsim
