// x(node) inside an expression (a B source, a force law): the node's
// displacement from where it was unloaded, kept as an unknown of its own
// with X' = v(node). At the operating point X' = 0 makes that row v = 0 and
// a law that carries a load finds its static deflection from the force
// balance, as a spring does; a law that carries none (a damping that
// depends on a deflection) leaves X to a tiny leak, eps X, which puts it at
// 0 without moving v measurably. Under UIC X starts at 0. One per node,
// shared by every expression that reads it.
#include <fmt/format.h>

#include "builders.hpp"

namespace gravelsim::elements {
namespace {

class DisplacementIntegrator final : public Element, private NonlinearLoad {
public:
    DisplacementIntegrator(std::string name, SourceLoc loc, Unknown node, Unknown displacement)
        : Element(std::move(name), loc), node_(node), x_(displacement) {}

    const char* kind() const override { return "displacement"; }
    [[nodiscard]] Unknown displacement() const { return x_; }

    // The row v(node) - X' = 0.
    void stamp(Stamper& s) const override {
        s.add_g(x_, node_, 1.0);
        s.add_c(x_, x_, -1.0);
    }
    const NonlinearLoad* nonlinear() const override { return this; }
    void describe_topology(TopologyGraph& g) const override { g.reads(node_, *this, loc(), node_); }
    bool has_through_current() const override { return false; }
    std::optional<double> current(const SolutionView&, const SourceContext&) const override { return std::nullopt; }
    std::pair<Unknown, Unknown> terminals() const override { return {node_, ground}; }

private:
    void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override { out.emplace_back(x_, x_); }

    // At the operating point the row v(node) + eps X = 0: see the top.
    void load(const LoadPoint& at, LoadOutput& out) const override {
        const double leak = at.operating_point ? operating_point_leak : 0.0;
        out.add_f(x_, leak * at.x[static_cast<std::size_t>(x_)]);
        if (!out.wants_jacobian()) return;
        out.set_jacobian(0, leak);
    }

    // 1/s: against displacements of a metre, 1e-9 m/s of velocity, far below any vntol.
    static constexpr double operating_point_leak = 1e-9;

    Unknown node_, x_;
};

}  // namespace

Unknown displacement_unknown(Circuit& circuit, Unknown node, SourceLoc loc) {
    const std::string name = fmt::format("{}#integrator", circuit.unknown_name(node));
    if (const auto* existing = dynamic_cast<const DisplacementIntegrator*>(circuit.find_element(name)))
        return existing->displacement();
    const Unknown x = circuit.add_branch("x#" + circuit.unknown_name(node));
    circuit.add_element(std::make_unique<DisplacementIntegrator>(name, loc, node, x));
    return x;
}

}  // namespace gravelsim::elements
