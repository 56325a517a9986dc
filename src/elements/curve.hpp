#pragma once
// A measured characteristic: force against deflection or velocity, given as
// points with strictly increasing abscissae. Linear between the points
// (its interior abscissae are corners) or a monotone C1 cubic (PCHIP,
// Fritsch-Carlson), straight on outside them with the end slopes.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "builders.hpp"

namespace gravelsim::elements {

class Curve {
public:
    enum class Interpolation { linear, pchip };
    struct Point {
        double x, y;
    };

    Curve(std::vector<Point> points, Interpolation interpolation);

    struct Value {
        double y, slope;
    };
    [[nodiscard]] Value at(double x) const;
    // The abscissae where the slope jumps (the interior points of a linear
    // curve; none for PCHIP, whose slope is continuous).
    [[nodiscard]] std::vector<double> corners() const;
    [[nodiscard]] const std::vector<Point>& points() const { return points_; }

private:
    std::vector<Point> points_;
    Interpolation interpolation_;
    std::vector<double> slopes_;  // PCHIP: the slope at each point
};

// Reads curve=(x1,y1 x2,y2 ...) or curve=FILE (pairs "x,y" one per line, a
// header line allowed, relative to the netlist) and interp=linear|pchip from
// the card; reports every problem at its place. `abscissa` names the
// curve's argument in messages ("deflection", "velocity").
std::optional<Curve> read_curve(CardReader& reader, const char* abscissa);

}  // namespace gravelsim::elements
