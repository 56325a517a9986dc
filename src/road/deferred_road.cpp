#include "deferred_road.hpp"

#include <cmath>

namespace gravelsim::road_detail {

const RoadPaths& DeferredPaths::paths() const {
    std::call_once(once_, [this] { made_ = make_(); });
    return made_;
}

namespace {

class DeferredRoad final : public RoadProfile {
public:
    DeferredRoad(std::shared_ptr<const DeferredPaths> synthesis, bool right, DeferredFacts facts)
        : synthesis_(std::move(synthesis)), right_(right), facts_(std::move(facts)) {}

    [[nodiscard]] double height(double s) const override { return made().height(s); }
    [[nodiscard]] double slope(double s) const override { return made().slope(s); }
    [[nodiscard]] double higher_derivative(double s, int order) const override {
        return made().higher_derivative(s, order);
    }
    // Known without the synthesis, so that elaboration's checks for jumps
    // and the integrator's breakpoints do not make the road.
    [[nodiscard]] std::vector<double> corners(double s0, double s1) const override {
        (void)s0;
        (void)s1;
        return {};
    }
    [[nodiscard]] std::vector<double> knots(double s0, double s1) const override {
        std::vector<double> out;
        for (double k = std::ceil(s0 / facts_.spacing); k * facts_.spacing <= s1; k += 1.0)
            out.push_back(k * facts_.spacing);
        return out;
    }
    [[nodiscard]] double antiderivative(double s) const override { return made().antiderivative(s); }

    [[nodiscard]] std::string describe() const override { return facts_.description; }
    [[nodiscard]] double shortest_wavelength() const override { return facts_.shortest_wavelength; }
    [[nodiscard]] int polynomial_degree() const override { return facts_.polynomial_degree; }
    [[nodiscard]] double repeats_after() const override { return facts_.repeats_after; }

private:
    [[nodiscard]] const RoadProfile& made() const {
        const RoadPaths& paths = synthesis_->paths();
        return right_ ? *paths.right : *paths.left;
    }

    std::shared_ptr<const DeferredPaths> synthesis_;
    bool right_;
    DeferredFacts facts_;
};

}  // namespace

RoadProfilePtr make_deferred_road(std::shared_ptr<const DeferredPaths> synthesis, bool right, DeferredFacts facts) {
    return std::make_shared<DeferredRoad>(std::move(synthesis), right, std::move(facts));
}

}  // namespace gravelsim::road_detail
