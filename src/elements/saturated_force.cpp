// An actuator's force limit: the force pushing `on` (reacting on `against`)
// is the demand v(control) clipped to [-limit, limit]. The demand is a node
// the actuator's command (and lag) drives; the clipping's two corners are
// located as events, as a tabulated curve's are.
#include <algorithm>

#include "builders.hpp"

namespace gravelsim::elements {
namespace {

class SaturatedForce final : public Element, private NonlinearLoad {
public:
    SaturatedForce(std::string name, SourceLoc loc, Unknown on, Unknown against, Unknown control, double limit)
        : Element(std::move(name), loc), on_(on), against_(against), control_(control), limit_(limit) {}

    const char* kind() const override { return "actuator"; }
    void stamp(Stamper&) const override {}
    const NonlinearLoad* nonlinear() const override { return this; }
    void describe_topology(TopologyGraph& g) const override {
        for (Unknown n : {on_, against_, control_}) g.touches(n, *this);
    }
    // i(NAME): the force on `on`, as the unlimited actuator's.
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        return std::clamp(s.value(control_), -limit_, limit_);
    }
    // A current from `against` through the actuator into `on`.
    std::pair<Unknown, Unknown> terminals() const override { return {against_, on_}; }

private:
    [[nodiscard]] double demand(std::span<const double> x) const { return x[static_cast<std::size_t>(control_)]; }

    void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override {
        out.emplace_back(on_, control_);
        out.emplace_back(against_, control_);
    }

    void load(const LoadPoint& at, LoadOutput& out) const override {
        const double u = demand(at.x);
        const double force = std::clamp(u, -limit_, limit_);
        // KCL rows sum the currents leaving a node: the force enters `on`.
        out.add_f(on_, -force);
        out.add_f(against_, force);
        if (!out.wants_jacobian()) return;
        const double slope = (u > -limit_ && u < limit_) ? 1.0 : 0.0;
        out.set_jacobian(0, -slope);
        out.set_jacobian(1, slope);
    }

    std::size_t root_count() const override { return 2; }
    void roots(const LoadPoint& at, std::span<double> g) const override {
        const double u = demand(at.x);
        g[0] = u - limit_;
        g[1] = u + limit_;
    }

    Unknown on_, against_, control_;
    double limit_;
};

}  // namespace

std::unique_ptr<Element> make_saturated_force(std::string name, SourceLoc loc, Unknown on, Unknown against,
                                              Unknown control, double limit) {
    return std::make_unique<SaturatedForce>(std::move(name), loc, on, against, control, limit);
}

}  // namespace gravelsim::elements
