#pragma once
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "gravelsim/road/road_profile.hpp"

namespace gravelsim::road_detail {

// A synthesis that is costly (an inverse FFT of 10 km of road takes a tenth
// of a second, longer under a sanitizer) and needed only when a run samples
// the road: `gravelsim check`, the elaborator's errors and warnings and a
// sweep's elaboration of every point ask only what the road is, not its
// heights. The paths are made on the first sample of either, once, safely
// from several threads.
class DeferredPaths {
public:
    explicit DeferredPaths(std::function<RoadPaths()> make) : make_(std::move(make)) {}
    const RoadPaths& paths() const;

private:
    std::function<RoadPaths()> make_;
    mutable std::once_flag once_;
    mutable RoadPaths made_;
};

// What a caller may learn about a deferred path without making it; each
// the value the made profile itself reports.
struct DeferredFacts {
    std::string description;
    double shortest_wavelength = 0.0;
    double repeats_after = 0.0;
    int polynomial_degree = -1;
    // The made profile's sample spacing: its knots are the multiples of it,
    // and it has no corners (C2 quintic pieces).
    double spacing = 0.0;
};

// The left (right = false) or right path of `synthesis`, made on first use.
RoadProfilePtr make_deferred_road(std::shared_ptr<const DeferredPaths> synthesis, bool right, DeferredFacts facts);

}  // namespace gravelsim::road_detail
