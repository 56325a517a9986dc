// pwl(x, x1, y1, x2, y2, ...) in expressions, as ngspice defines it: linear
// between the points, straight on with the end segments outside them; its
// derivative the active segment's slope; its interior abscissae the corners
// the transient locates; points that must be constants.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gravelsim/expr/expr.hpp"

namespace gravelsim::expr {
namespace {

// `a` is a run-time variable (slot 0); `w` a parameter.
class OneVariable final : public Binder {
public:
    std::optional<double> parameter(std::string_view name) const override {
        if (name == "w") return 2.0;
        return std::nullopt;
    }
    std::vector<std::string> parameter_names() const override { return {"w"}; }
    std::optional<std::size_t> bind_variable(std::string_view name) override {
        if (name == "a") return 0;
        return std::nullopt;
    }
};

struct Compiled {
    Diagnostics diags;
    std::optional<Program> program;
};

Compiled compile_text(const std::string& text) {
    Compiled c;
    NodePtr tree = parse(text, SourceLoc{0, 1, 1, 1}, c.diags);
    EXPECT_TRUE(tree) << text;
    if (!tree) return c;
    OneVariable binder;
    c.program = compile(*tree, binder, c.diags);
    return c;
}

// The tabulated curve 0 -> 0, 1 -> 2, 3 -> 3 (slopes 2 and 0.5).
constexpr const char* kCurve = "pwl(a, 0, 0, 1, 2, 3, 3)";

TEST(ExprPwl, InterpolatesBetweenThePoints) {
    auto c = compile_text(kCurve);
    ASSERT_TRUE(c.program) << (c.diags.entries().empty() ? "" : c.diags.entries()[0].message);
    EXPECT_DOUBLE_EQ(c.program->evaluate(std::vector<double>{0.5}), 1.0);
    EXPECT_DOUBLE_EQ(c.program->evaluate(std::vector<double>{1.0}), 2.0);
    EXPECT_DOUBLE_EQ(c.program->evaluate(std::vector<double>{2.0}), 2.5);
}

TEST(ExprPwl, ExtrapolatesWithTheEndSlopes) {
    auto c = compile_text(kCurve);
    ASSERT_TRUE(c.program);
    EXPECT_DOUBLE_EQ(c.program->evaluate(std::vector<double>{-1.0}), -2.0);
    EXPECT_DOUBLE_EQ(c.program->evaluate(std::vector<double>{5.0}), 4.0);
}

TEST(ExprPwl, DerivativeIsTheActiveSegmentsSlope) {
    auto c = compile_text("3 * " + std::string(kCurve));
    ASSERT_TRUE(c.program);
    std::vector<double> gradient(1);
    EXPECT_DOUBLE_EQ(c.program->evaluate_with_gradient(std::vector<double>{0.25}, gradient), 1.5);
    EXPECT_DOUBLE_EQ(gradient[0], 6.0);
    c.program->evaluate_with_gradient(std::vector<double>{2.0}, gradient);
    EXPECT_DOUBLE_EQ(gradient[0], 1.5);
    c.program->evaluate_with_gradient(std::vector<double>{-4.0}, gradient);
    EXPECT_DOUBLE_EQ(gradient[0], 6.0);
    c.program->evaluate_with_gradient(std::vector<double>{9.0}, gradient);
    EXPECT_DOUBLE_EQ(gradient[0], 1.5);
}

TEST(ExprPwl, InteriorAbscissaeAreTheCorners) {
    // Four points: corners at x2 = 1 and x3 = 3, none at the ends.
    auto c = compile_text("pwl(a, 0, 0, 1, 2, 3, 3, 4, 0)");
    ASSERT_TRUE(c.program);
    ASSERT_EQ(c.program->switching_count(), 2u);
    std::vector<double> g(2);
    c.program->switching(std::vector<double>{2.0}, g);
    EXPECT_EQ(g, (std::vector<double>{1.0, -1.0}));
    // Two points are one straight line: no corner.
    EXPECT_EQ(compile_text("pwl(a, 0, 1, 2, 5)").program->switching_count(), 0u);
}

TEST(ExprPwl, PointsMayBeParameterExpressions) {
    auto c = compile_text("pwl(a, 0, 0, w, 2*w)");
    ASSERT_TRUE(c.program);
    EXPECT_DOUBLE_EQ(c.program->evaluate(std::vector<double>{3.0}), 6.0);
    // A constant x folds the whole call.
    auto folded = compile_text("pwl(w, 0, 0, 1, 10)");
    ASSERT_TRUE(folded.program);
    EXPECT_TRUE(folded.program->is_constant());
    EXPECT_DOUBLE_EQ(folded.program->evaluate({}), 20.0);
}

void expect_error_at(const std::string& text, std::uint32_t column, const std::string& fragment) {
    auto c = compile_text(text);
    EXPECT_FALSE(c.program) << text;
    ASSERT_FALSE(c.diags.entries().empty()) << text;
    const auto& d = c.diags.entries()[0];
    EXPECT_EQ(d.loc.col, column) << text << ": " << d.message;
    EXPECT_NE(d.message.find(fragment), std::string::npos) << d.message;
}

TEST(ExprPwl, BadPoints_AreErrorsAtTheArgument) {
    expect_error_at("pwl(a, 0, 0, 1)", 1, "at least two (x, y) points");
    expect_error_at("pwl(a, 0, 0, 1, 1, 2)", 1, "an x without its y");
    expect_error_at("pwl(a, 0, 0, a, 1)", 14, "abscissa 2 must be a constant");
    expect_error_at("pwl(a, 0, 0, 1, a)", 17, "value 2 must be a constant");
    expect_error_at("pwl(a, 0, 0, 2, 1, 2, 3)", 20, "abscissae must increase: x3 = 2 after x2 = 2");
}

}  // namespace
}  // namespace gravelsim::expr
