#include "curve.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace gravelsim::elements {
namespace {

// Fritsch-Carlson slopes: zero at a local extremum of the data, a weighted
// harmonic mean of the neighbouring secants elsewhere, so the cubic between
// two points never overshoots them; the end slopes by the three-point
// formula, kept the data's sign and at most three times its end secant.
std::vector<double> pchip_slopes(const std::vector<Curve::Point>& p) {
    const std::size_t n = p.size();
    std::vector<double> h(n - 1), secant(n - 1), m(n, 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        h[k] = p[k + 1].x - p[k].x;
        secant[k] = (p[k + 1].y - p[k].y) / h[k];
    }
    if (n == 2) return {secant[0], secant[0]};
    for (std::size_t k = 1; k + 1 < n; ++k) {
        if (secant[k - 1] * secant[k] <= 0.0) continue;
        const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
        m[k] = (w1 + w2) / (w1 / secant[k - 1] + w2 / secant[k]);
    }
    auto end_slope = [](double h0, double h1, double s0, double s1) {
        double d = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
        if (d * s0 <= 0.0) return 0.0;
        if (s0 * s1 <= 0.0 && std::abs(d) > std::abs(3.0 * s0)) return 3.0 * s0;
        return d;
    };
    m[0] = end_slope(h[0], h[1], secant[0], secant[1]);
    m[n - 1] = end_slope(h[n - 2], h[n - 3], secant[n - 2], secant[n - 3]);
    return m;
}

// A plain SI number filling all of `text`.
std::optional<double> plain_number(std::string_view text) {
    double value = 0.0;
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
    return value;
}

struct Token {
    std::string text;
    std::size_t offset;  // in the written value, for the caret
};

// Splits at blanks and commas.
std::vector<Token> split(std::string_view text, std::size_t base) {
    std::vector<Token> out;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == ',')) ++i;
        const std::size_t start = i;
        while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != ',') ++i;
        if (i > start) out.push_back({std::string(text.substr(start, i - start)), base + start});
    }
    return out;
}

}  // namespace

Curve::Curve(std::vector<Point> points, Interpolation interpolation)
    : points_(std::move(points)), interpolation_(interpolation) {
    if (interpolation_ == Interpolation::pchip) slopes_ = pchip_slopes(points_);
}

Curve::Value Curve::at(double x) const {
    const std::size_t n = points_.size();
    if (std::isnan(x)) return {x, x};
    // The segment holding x; the first and last run on outside the points.
    std::size_t k = 0;
    if (x >= points_[n - 1].x) {
        k = n - 2;
    } else if (x > points_[0].x) {
        k = static_cast<std::size_t>(std::upper_bound(points_.begin(), points_.end(), x,
                                                      [](double v, const Point& p) { return v < p.x; }) -
                                     points_.begin()) - 1;
    }
    const Point& a = points_[k];
    const Point& b = points_[k + 1];
    const double h = b.x - a.x;
    if (interpolation_ == Interpolation::linear) {
        const double s = (b.y - a.y) / h;
        return {a.y + s * (x - a.x), s};
    }
    if (x <= points_[0].x) return {a.y + slopes_[0] * (x - a.x), slopes_[0]};
    if (x >= points_[n - 1].x) return {b.y + slopes_[n - 1] * (x - b.x), slopes_[n - 1]};
    // Cubic Hermite on [a, b] with the PCHIP slopes.
    const double t = (x - a.x) / h, t2 = t * t, t3 = t2 * t;
    const double ma = slopes_[k], mb = slopes_[k + 1];
    const double y = (2 * t3 - 3 * t2 + 1) * a.y + (t3 - 2 * t2 + t) * h * ma + (-2 * t3 + 3 * t2) * b.y +
                     (t3 - t2) * h * mb;
    const double dy = ((6 * t2 - 6 * t) * a.y + (3 * t2 - 4 * t + 1) * h * ma + (-6 * t2 + 6 * t) * b.y +
                       (3 * t2 - 2 * t) * h * mb) /
                      h;
    return {y, dy};
}

std::vector<double> Curve::corners() const {
    std::vector<double> out;
    if (interpolation_ != Interpolation::linear) return out;
    for (std::size_t k = 1; k + 1 < points_.size(); ++k) out.push_back(points_[k].x);
    return out;
}

std::optional<Curve> read_curve(CardReader& reader, const char* abscissa) {
    const netlist::Value* written = reader.option_text("curve");
    const netlist::Value* interp = reader.option_text("interp");
    if (written == nullptr) return std::nullopt;
    Curve::Interpolation interpolation = Curve::Interpolation::linear;
    if (interp != nullptr) {
        if (interp->text == "pchip") {
            interpolation = Curve::Interpolation::pchip;
        } else if (interp->text != "linear") {
            reader.error(interp->loc, fmt::format("{}: interp= is linear or pchip, got '{}'", reader.name(), interp->text));
            return std::nullopt;
        }
    }
    std::vector<Curve::Point> points;
    const std::string& text = written->text;
    std::vector<Token> tokens;
    std::vector<SourceLoc> where;  // per token
    if (!text.empty() && text.front() == '(') {
        if (text.back() != ')') {
            reader.error(written->loc, fmt::format("{}: curve=( ... ) is not closed", reader.name()));
            return std::nullopt;
        }
        tokens = split(std::string_view(text).substr(1, text.size() - 2), 1);
        for (const Token& t : tokens)
            where.push_back(written->loc.advanced(static_cast<std::uint32_t>(t.offset),
                                                  static_cast<std::uint32_t>(t.text.size())));
    } else {
        const std::string path = reader.context().file_path(*written);
        std::ifstream in(path);
        if (!in) {
            reader.error(written->loc, fmt::format("{}: cannot read the curve file '{}'", reader.name(), path));
            return std::nullopt;
        }
        std::string line;
        bool first = true;
        while (std::getline(in, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            auto row = split(line, 0);
            if (row.empty() || line.front() == '#') continue;
            // A header line ("deflection,force") is allowed first.
            if (first && !plain_number(row[0].text)) {
                first = false;
                continue;
            }
            first = false;
            for (auto& t : row) {
                tokens.push_back(t);
                where.push_back(written->loc);
            }
        }
    }
    if (tokens.size() % 2 != 0) {
        reader.error(where.back(), fmt::format("{}: curve points come in pairs ({}, force); the last one has no force",
                                               reader.name(), abscissa));
        return std::nullopt;
    }
    for (std::size_t i = 0; i < tokens.size(); i += 2) {
        auto x = plain_number(tokens[i].text);
        auto y = plain_number(tokens[i + 1].text);
        if (!x || !y) {
            const std::size_t bad = x ? i + 1 : i;
            reader.error(where[bad], fmt::format("{}: '{}' in curve= is not a plain SI number", reader.name(),
                                                 tokens[bad].text));
            return std::nullopt;
        }
        if (!points.empty() && !(*x > points.back().x)) {
            reader.error(where[i], fmt::format("{}: curve {}s must increase strictly: {} after {}", reader.name(),
                                               abscissa, *x, points.back().x));
            return std::nullopt;
        }
        points.push_back({*x, *y});
    }
    if (points.size() < 2) {
        reader.error(written->loc, fmt::format("{}: a curve needs at least two points", reader.name()));
        return std::nullopt;
    }
    return Curve(std::move(points), interpolation);
}

}  // namespace gravelsim::elements
