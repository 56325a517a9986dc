// ngspice's TABLE form of E and G:
//
//   E1 n+ n- TABLE {expr} = (x1, y1) (x2, y2) ... (xn, yn)
//   G1 n+ n- TABLE {expr} = (x1, y1) ...            (a current from n+ to n-)
//
// The output is the table's piecewise-linear curve at the expression, held
// at y1 below x1 and at yn above xn. ngspice 39 rounds every corner,
// including the two where the curve turns flat at the ends: within d of a
// corner x_i, d = 0.1 times the shorter of the segments that meet there, the
// two straight lines are joined by the parabola that is tangent to both.
// (Measured with ngspice's dc sweep on tables of equal and unequal segments:
// the value at a corner is y_i + (s_right - s_left) d / 4 and the curve is
// straight again at x_i +- d.) The law is built as a B source's expression
// tree, so it has the exact Jacobian and the corners' switching events of
// any expression.
//
// As a sum of rounded ramps: y(x) = y1 + sum_i (s_i - s_{i-1}) q_i(x - x_i),
// with s_i the slope right of x_i (0 beyond the ends) and q_i the ramp
// max(u, 0) rounded over |u| < d_i to (u + d_i)^2 / (4 d_i).
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "builders.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

using expr::Node;
using expr::NodePtr;

// The share of the shorter neighbouring segment over which ngspice 39 rounds a corner.
constexpr double kCornerFraction = 0.1;

NodePtr number(double value, SourceLoc loc) {
    return std::make_shared<Node>(Node{Node::Kind::number, loc, value, "", "", {}});
}

NodePtr binary(const char* op, NodePtr a, NodePtr b, SourceLoc loc) {
    return std::make_shared<Node>(Node{Node::Kind::binary, loc, 0, op, "", {std::move(a), std::move(b)}});
}

NodePtr choose(NodePtr condition, NodePtr if_true, NodePtr if_false, SourceLoc loc) {
    return std::make_shared<Node>(
        Node{Node::Kind::ternary, loc, 0, "?:", "", {std::move(condition), std::move(if_true), std::move(if_false)}});
}

// max(u, 0) rounded over |u| < d, with u = x - corner.
NodePtr rounded_ramp(const NodePtr& x, double corner, double d, SourceLoc loc) {
    NodePtr u = binary("-", x, number(corner, loc), loc);
    NodePtr shifted = binary("+", u, number(d, loc), loc);
    NodePtr parabola = binary("/", binary("*", shifted, shifted, loc), number(4 * d, loc), loc);
    return choose(binary("<=", u, number(-d, loc), loc), number(0, loc),
                  choose(binary(">=", u, number(d, loc), loc), u, parabola, loc), loc);
}

struct Point {
    double x, y;
    SourceLoc loc;  // of x
};

std::optional<std::vector<Point>> read_points(CardReader& reader, const netlist::Item& table) {
    std::vector<Point> points;
    bool ok = true;
    for (std::size_t k = 1; k + 1 < table.args.size(); k += 2) {
        auto x = reader.context().evaluate(table.args[k]);
        auto y = reader.context().evaluate(table.args[k + 1]);
        if (!x || !y) {
            ok = false;
            continue;
        }
        if (!points.empty() && !(*x > points.back().x)) {
            reader.error(table.args[k].loc,
                         fmt::format("{}: TABLE x values must increase: {:g} follows {:g} (ngspice 39 reads the "
                                     "points in increasing x; write them in that order, without repeats)",
                                     reader.context().qualified(reader.name()), *x, points.back().x));
            ok = false;
            continue;
        }
        points.push_back(Point{*x, *y, table.args[k].loc});
    }
    if (!ok) return std::nullopt;
    if (points.size() < 2) {
        reader.error(table.loc, fmt::format("{}: TABLE needs at least two points (x, y); for a constant, write the "
                                            "value as a DC source",
                                            reader.context().qualified(reader.name())));
        return std::nullopt;
    }
    return points;
}

}  // namespace

bool has_table_form(const CardReader& reader) {
    const netlist::Item* next = reader.peek();
    return next != nullptr && next->kind == netlist::Item::Kind::call && iequals(next->name, "table") &&
           !next->args.empty() && next->args[0].braced;
}

std::unique_ptr<Element> build_table_source(CardReader& reader, Unknown a, Unknown b, bool voltage) {
    const netlist::Item& table = *reader.next();
    expr::NodePtr control = expr::parse(table.args[0].text, table.args[0].loc, reader.context().diags());
    auto points = read_points(reader, table);
    if (!reader.finish() || !control || !points) return nullptr;

    const std::size_t n = points->size();
    auto slope_right = [&](std::size_t i) {  // of the segment right of point i; flat beyond the last
        if (i + 1 >= n) return 0.0;
        return ((*points)[i + 1].y - (*points)[i].y) / ((*points)[i + 1].x - (*points)[i].x);
    };
    NodePtr law = number((*points)[0].y, (*points)[0].loc);
    for (std::size_t i = 0; i < n; ++i) {
        const Point& p = (*points)[i];
        const double left = i == 0 ? 0.0 : slope_right(i - 1);
        const double turn = slope_right(i) - left;
        if (turn == 0.0) continue;
        double shorter = std::numeric_limits<double>::infinity();
        if (i > 0) shorter = std::min(shorter, p.x - (*points)[i - 1].x);
        if (i + 1 < n) shorter = std::min(shorter, (*points)[i + 1].x - p.x);
        NodePtr ramp = rounded_ramp(control, p.x, kCornerFraction * shorter, p.loc);
        law = binary("+", law, binary("*", number(turn, p.loc), ramp, p.loc), p.loc);
    }
    return make_law_source(reader, a, b, *law, voltage, voltage ? "voltage source (TABLE)" : "current source (TABLE)");
}

}  // namespace gravelsim::elements
