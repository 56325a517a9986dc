#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "gravelsim/expr/expr.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::expr {
namespace {

constexpr SourceLoc kStart{1, 3, 10, 1};
constexpr std::uint32_t col(std::uint32_t offset) { return kStart.col + offset; }

// Parameters from a map; v(node) probes map node names to fixed slots.
class TestBinder : public Binder {
public:
    std::map<std::string, double> params{{"kf", 3.0}, {"mass", 2.0}, {"zero", 0.0}};
    std::map<std::string, std::size_t> nodes{{"a", 0}, {"b", 1}, {"1", 2}};
    int bind_calls = 0;

    std::optional<double> parameter(std::string_view name) const override {
        auto it = params.find(std::string(name));
        if (it == params.end()) return std::nullopt;
        return it->second;
    }
    std::vector<std::string> parameter_names() const override {
        std::vector<std::string> names;
        for (const auto& [name, value] : params) names.push_back(name);
        return names;
    }
    bool is_probe(std::string_view name) const override { return iequals(name, "v"); }
    std::optional<std::size_t> bind_probe(const Node& call, Diagnostics& diags) override {
        ++bind_calls;
        if (call.children.size() != 1) {
            diags.error(call.loc, "v() takes one node");
            return std::nullopt;
        }
        auto it = nodes.find(call.children[0]->raw);
        if (it == nodes.end()) {
            diags.error(call.children[0]->loc, "unknown node '" + call.children[0]->raw + "'");
            return std::nullopt;
        }
        return it->second;
    }
};

double eval(std::string_view text) {
    TestBinder binder;
    Diagnostics diags;
    auto value = evaluate_constant(text, kStart, binder, diags);
    EXPECT_FALSE(diags.has_errors()) << text << ": "
                                     << (diags.entries().empty() ? "" : diags.entries()[0].message);
    EXPECT_TRUE(value.has_value()) << text;
    return value.value_or(-12345.0);
}

struct Outcome {
    std::optional<double> value;
    Diagnostics diags;
    TestBinder binder;
};

Outcome eval_failing(std::string_view text) {
    Outcome o;
    o.value = evaluate_constant(text, kStart, o.binder, o.diags);
    EXPECT_FALSE(o.value.has_value()) << text;
    EXPECT_TRUE(o.diags.has_errors()) << text;
    return o;
}

std::optional<Program> compile_text(std::string_view text, TestBinder& binder, Diagnostics& diags) {
    NodePtr root = parse(text, kStart, diags);
    if (!root) return std::nullopt;
    return compile(*root, binder, diags);
}

TEST(ExprEval, Arithmetic_MatchesHandComputedValues) {
    EXPECT_EQ(eval("2*3^2"), 18.0);
    EXPECT_EQ(eval("-2^2"), -4.0);
    EXPECT_EQ(eval("2**3**2"), 512.0);
    EXPECT_EQ(eval("2^3^2"), 512.0);
    EXPECT_EQ(eval("2^-1"), 0.5);
    EXPECT_EQ(eval("(-2)^2"), 4.0);
    EXPECT_EQ(eval("7 - 2 - 1"), 4.0);
    EXPECT_EQ(eval("8 / 2 / 2"), 2.0);
    EXPECT_EQ(eval("1 + 2 * 3"), 7.0);
    EXPECT_EQ(eval("(1 + 2) * 3"), 9.0);
    EXPECT_EQ(eval("+5"), 5.0);
    EXPECT_EQ(eval("- -5"), 5.0);
}

TEST(ExprEval, Numbers_UseSpiceSuffixes) {
    EXPECT_EQ(eval("2*1k"), 2000.0);
    EXPECT_EQ(eval("1e3"), 1000.0);
    EXPECT_EQ(eval("1e3 + 1"), 1001.0);
    EXPECT_EQ(eval("10uF * 2"), 2e-5);
    EXPECT_EQ(eval("1meg / 1k"), 1000.0);
    EXPECT_EQ(eval(".5 * 4"), 2.0);
}

TEST(ExprEval, Ternary_SelectsByTruth) {
    EXPECT_EQ(eval("1 ? 2 : 3"), 2.0);
    EXPECT_EQ(eval("0 ? 2 : 3"), 3.0);
    EXPECT_EQ(eval("0.5 ? 2 : 3"), 2.0);
    EXPECT_EQ(eval("0 ? 2 : 0 ? 3 : 4"), 4.0);
    EXPECT_EQ(eval("0 ? 2 : 1 ? 3 : 4"), 3.0);
    EXPECT_EQ(eval("kf > 2 ? kf * 10 : -1"), 30.0);
}

TEST(ExprEval, ComparisonsAndLogic_GiveOneOrZero) {
    EXPECT_EQ(eval("3 < 4"), 1.0);
    EXPECT_EQ(eval("4 < 4"), 0.0);
    EXPECT_EQ(eval("4 <= 4"), 1.0);
    EXPECT_EQ(eval("3 > 4"), 0.0);
    EXPECT_EQ(eval("3 >= 4"), 0.0);
    EXPECT_EQ(eval("2 == 2"), 1.0);
    EXPECT_EQ(eval("2 != 2"), 0.0);
    EXPECT_EQ(eval("2 && 0"), 0.0);
    EXPECT_EQ(eval("2 && -3"), 1.0);
    EXPECT_EQ(eval("0 || 0"), 0.0);
    EXPECT_EQ(eval("0 || 0.1"), 1.0);
    EXPECT_EQ(eval("!0"), 1.0);
    EXPECT_EQ(eval("!3"), 0.0);
    EXPECT_EQ(eval("1 + 2 * 3 > 6 && 1"), 1.0);
    EXPECT_EQ(eval("1 < 2 == 1"), 1.0);
}

TEST(ExprEval, Builtins_MatchTheMathLibrary) {
    const double pi = std::numbers::pi;
    EXPECT_DOUBLE_EQ(eval("sin(pi/2)"), 1.0);
    EXPECT_DOUBLE_EQ(eval("cos(0)"), 1.0);
    EXPECT_DOUBLE_EQ(eval("tan(pi/4)"), 1.0);
    EXPECT_DOUBLE_EQ(eval("asin(1)"), pi / 2);
    EXPECT_DOUBLE_EQ(eval("acos(-1)"), pi);
    EXPECT_DOUBLE_EQ(eval("atan(1)"), pi / 4);
    EXPECT_DOUBLE_EQ(eval("atan2(1, -1)"), 3 * pi / 4);
    EXPECT_DOUBLE_EQ(eval("sinh(1)"), (std::exp(1.0) - std::exp(-1.0)) / 2);
    EXPECT_DOUBLE_EQ(eval("cosh(1)"), (std::exp(1.0) + std::exp(-1.0)) / 2);
    EXPECT_DOUBLE_EQ(eval("tanh(0.5)"), std::tanh(0.5));
    EXPECT_DOUBLE_EQ(eval("exp(1)"), std::numbers::e);
    EXPECT_DOUBLE_EQ(eval("log(exp(2))"), 2.0);
    EXPECT_DOUBLE_EQ(eval("ln(exp(3))"), 3.0);
    EXPECT_DOUBLE_EQ(eval("log10(1000)"), 3.0);
    EXPECT_EQ(eval("sqrt(16)"), 4.0);
    EXPECT_EQ(eval("abs(-3)"), 3.0);
    EXPECT_EQ(eval("min(3, -1)"), -1.0);
    EXPECT_EQ(eval("max(1k, 2)"), 1000.0);
    EXPECT_EQ(eval("pow(2, 10)"), 1024.0);
    EXPECT_EQ(eval("floor(-1.5)"), -2.0);
    EXPECT_EQ(eval("ceil(-1.5)"), -1.0);
    EXPECT_EQ(eval("int(-1.7)"), -1.0);
    EXPECT_EQ(eval("int(1.7)"), 1.0);
    EXPECT_EQ(eval("sgn(-5)"), -1.0);
    EXPECT_EQ(eval("sgn(0)"), 0.0);
    EXPECT_EQ(eval("sgn(2.5)"), 1.0);
}

// ngspice's further functions: the inverse hyperbolics (its B sources and
// .param), nint rounding halves to even, sqr and arctan (.param), and max/min
// of a single argument, which ngspice's examples write around a .func call.
TEST(ExprEval, NgspiceExtraFunctions_MatchTheirDefinitions) {
    EXPECT_DOUBLE_EQ(eval("asinh(1)"), std::log(1.0 + std::sqrt(2.0)));
    EXPECT_DOUBLE_EQ(eval("acosh(2)"), std::log(2.0 + std::sqrt(3.0)));
    EXPECT_DOUBLE_EQ(eval("atanh(0.5)"), 0.5 * std::log(3.0));
    EXPECT_EQ(eval("nint(2.5)"), 2.0);
    EXPECT_EQ(eval("nint(3.5)"), 4.0);
    EXPECT_EQ(eval("nint(-1.6)"), -2.0);
    EXPECT_EQ(eval("sqr(-3)"), 9.0);
    EXPECT_DOUBLE_EQ(eval("arctan(1)"), std::numbers::pi / 4);
    EXPECT_EQ(eval("max(7)"), 7.0);
    EXPECT_EQ(eval("min(-2)"), -2.0);
}

TEST(ExprEval, BuiltinsAndPi_AreCaseInsensitive) {
    EXPECT_DOUBLE_EQ(eval("SIN(PI/2)"), 1.0);
    EXPECT_EQ(eval("Max(1, 2)"), 2.0);
    EXPECT_DOUBLE_EQ(eval("2*pi"), 2 * std::numbers::pi);
}

TEST(ExprEval, BuiltinNames_ListEveryFunction) {
    auto names = builtin_function_names();
    for (const char* expected : {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                                 "exp", "log", "log10", "sqrt", "abs", "min", "max", "pow", "floor", "ceil",
                                 "int", "sgn"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
    }
}

TEST(ExprEval, Parameters_FoldFromTheBinder) {
    EXPECT_EQ(eval("kf * 2"), 6.0);
    EXPECT_EQ(eval("mass * kf + 1"), 7.0);
}

TEST(ExprEval, BinderParameter_ShadowsPi) {
    TestBinder binder;
    binder.params["pi"] = 3.0;
    Diagnostics diags;
    EXPECT_EQ(evaluate_constant("pi * 2", kStart, binder, diags), 6.0);
}

TEST(ExprEval, UnknownParameter_SuggestsClosestName) {
    auto o = eval_failing("1 + kff");
    ASSERT_EQ(o.diags.entries().size(), 1u);
    EXPECT_EQ(o.diags.entries()[0].message, "unknown parameter 'kff' (did you mean 'kf'?)");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(4));
    EXPECT_EQ(o.diags.entries()[0].loc.length, 3u);
}

TEST(ExprEval, UnknownParameter_WithNothingClose_HasNoSuggestion) {
    auto o = eval_failing("frobnicate");
    EXPECT_EQ(o.diags.entries()[0].message, "unknown parameter 'frobnicate'");
}

TEST(ExprEval, UnknownFunction_SuggestsBuiltin) {
    auto o = eval_failing("2 * sine(1)");
    ASSERT_EQ(o.diags.entries().size(), 1u);
    EXPECT_EQ(o.diags.entries()[0].message, "unknown function 'sine' (did you mean 'sin'?)");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(4));
    EXPECT_EQ(o.diags.entries()[0].loc.length, 4u);
}

TEST(ExprEval, WrongArgumentCount_IsReported) {
    auto o = eval_failing("max(1, 2, 3)");
    EXPECT_EQ(o.diags.entries()[0].message, "function 'max' takes 2 arguments, got 3");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(0));
    o = eval_failing("1 + sin(1, 2)");
    EXPECT_EQ(o.diags.entries()[0].message, "function 'sin' takes 1 argument, got 2");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(4));
    o = eval_failing("sqrt()");
    EXPECT_EQ(o.diags.entries()[0].message, "function 'sqrt' takes 1 argument, got 0");
}

TEST(ExprEval, EveryNameError_IsReportedInOnePass) {
    auto o = eval_failing("kff + sine(zz) + atan2(1) + mas");
    EXPECT_EQ(o.diags.error_count(), 5u);
    EXPECT_TRUE(o.diags.contains("unknown parameter 'kff'"));
    EXPECT_TRUE(o.diags.contains("unknown function 'sine'"));
    EXPECT_TRUE(o.diags.contains("unknown parameter 'zz'"));
    EXPECT_TRUE(o.diags.contains("function 'atan2' takes 2 arguments, got 1"));
    EXPECT_TRUE(o.diags.contains("unknown parameter 'mas' (did you mean 'mass'?)"));
}

TEST(ExprEval, UnknownNameInUntakenBranch_IsStillAnError) {
    auto o = eval_failing("1 ? 2 : nope");
    EXPECT_TRUE(o.diags.contains("unknown parameter 'nope'"));
}

TEST(ExprEval, DivisionByZero_ReportsInfAtExpression) {
    auto o = eval_failing("1/0");
    ASSERT_EQ(o.diags.entries().size(), 1u);  // the whole expression is the division: no note
    EXPECT_EQ(o.diags.entries()[0].message, "expression evaluates to inf");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(0));
    EXPECT_EQ(o.diags.entries()[0].loc.length, 3u);
    EXPECT_EQ(eval_failing("-1/0").diags.entries()[0].message, "expression evaluates to -inf");
    EXPECT_EQ(eval_failing("0/0").diags.entries()[0].message, "expression evaluates to nan");
}

TEST(ExprEval, DivisionByZero_InsideLargerExpression_NotesTheDivision) {
    //                         0123456789012345
    auto o = eval_failing("2 + mass/(kf-3) * 4");
    ASSERT_EQ(o.diags.entries().size(), 2u);
    EXPECT_EQ(o.diags.entries()[0].message, "expression evaluates to inf");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(0));
    EXPECT_EQ(o.diags.entries()[1].severity, Severity::note);
    EXPECT_EQ(o.diags.entries()[1].message, "division by zero");
    EXPECT_EQ(o.diags.entries()[1].loc.col, col(4));
    EXPECT_EQ(o.diags.entries()[1].loc.length, 11u);
}

TEST(ExprEval, NonFiniteFunctionResult_NotesTheCall) {
    auto o = eval_failing("1 + sqrt(-1)");
    EXPECT_EQ(o.diags.entries()[0].message, "expression evaluates to nan");
    ASSERT_EQ(o.diags.entries().size(), 2u);
    EXPECT_EQ(o.diags.entries()[1].message, "this part evaluates to nan");
    EXPECT_EQ(o.diags.entries()[1].loc.col, col(4));
    EXPECT_EQ(eval_failing("log(0)").diags.entries()[0].message, "expression evaluates to -inf");
    EXPECT_EQ(eval_failing("1e308 * 10").diags.entries()[0].message, "expression evaluates to inf");
    EXPECT_EQ(eval_failing("max(0/0, 1)").diags.entries()[0].message, "expression evaluates to nan");
}

TEST(ExprEval, ConstantCondition_IgnoresTheUntakenBranchValue) {
    // Folding picks the branch, so sqrt(-1) never poisons the result.
    EXPECT_EQ(eval("kf > 0 ? sqrt(kf*3) : sqrt(-1)"), 3.0);
}

TEST(ExprEval, ProbeInConstant_IsRejectedAtTheCall) {
    auto o = eval_failing("1 + v(a)");
    ASSERT_EQ(o.diags.entries().size(), 1u);
    EXPECT_EQ(o.diags.entries()[0].message, "probe 'v(a)' is not allowed here; only parameters and constants");
    EXPECT_EQ(o.diags.entries()[0].loc.col, col(4));
    EXPECT_EQ(o.diags.entries()[0].loc.length, 4u);
    EXPECT_EQ(o.binder.bind_calls, 0);
}

TEST(ExprEval, ParseError_InConstant_ReturnsNullopt) {
    auto o = eval_failing("1 +");
    EXPECT_EQ(o.diags.entries()[0].message, "unexpected end of expression");
}

TEST(ExprEval, Probes_BindToSlotsAndEvaluate) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("2*v(a) + v(b) - v(a)", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_FALSE(program->is_constant());
    EXPECT_EQ(program->probe_slots(), (std::vector<std::size_t>{0, 1}));
    const std::vector<double> values{1.5, 4.0};
    EXPECT_EQ(program->evaluate(values), 5.5);
    const std::vector<double> others{-1.0, 10.0};
    EXPECT_EQ(program->evaluate(others), 9.0);
    EXPECT_EQ(binder.bind_calls, 3);
}

TEST(ExprEval, ProbeOnNumericNodeName_UsesRawText) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("V(1) * 1k", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_EQ(program->probe_slots(), (std::vector<std::size_t>{2}));
    const std::vector<double> values{0.0, 0.0, 0.25};
    EXPECT_EQ(program->evaluate(values), 250.0);
}

TEST(ExprEval, RuntimeSelectAndComparisons_UseProbeValues) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("v(a) > 0 ? v(a) : -v(a)", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_EQ(program->evaluate(std::vector<double>{-3.0}), 3.0);
    EXPECT_EQ(program->evaluate(std::vector<double>{2.0}), 2.0);
    program = compile_text("max(v(a), kf) + sgn(v(a)) + (v(a) && 1)", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_EQ(program->evaluate(std::vector<double>{5.0}), 7.0);
    EXPECT_EQ(program->evaluate(std::vector<double>{-5.0}), 3.0);  // 3 - 1 + 1
    EXPECT_FALSE(diags.has_errors());
}

TEST(ExprEval, UnboundProbe_ReportsBinderError) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("v(nowhere) + 1", binder, diags);
    EXPECT_FALSE(program);
    ASSERT_EQ(diags.entries().size(), 1u);
    EXPECT_EQ(diags.entries()[0].message, "unknown node 'nowhere'");
    EXPECT_EQ(diags.entries()[0].loc.col, col(2));
}

TEST(ExprEval, MissingProbeValue_ReadsAsNan) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("v(b) + 1", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_TRUE(std::isnan(program->evaluate(std::vector<double>{1.0})));
}

TEST(ExprEval, ParameterOnlyExpression_FoldsToConstant) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("2*kf + sin(0) + max(mass, 1)", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_TRUE(program->is_constant());
    EXPECT_TRUE(program->probe_slots().empty());
    EXPECT_EQ(program->evaluate({}), 8.0);
}

TEST(ExprEval, ConstantCondition_DropsProbesOfUntakenBranch) {
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text("kf > 1 ? 5 : v(a)", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_TRUE(program->is_constant());
    EXPECT_EQ(program->evaluate({}), 5.0);
    program = compile_text("zero ? 5 : v(b) * (kf + 1)", binder, diags);
    ASSERT_TRUE(program);
    EXPECT_FALSE(program->is_constant());
    EXPECT_EQ(program->probe_slots(), (std::vector<std::size_t>{1}));
    EXPECT_EQ(program->evaluate(std::vector<double>{0.0, 2.0}), 8.0);
}

TEST(ExprEval, DeepProgram_NeedsMoreThanTheInlineStack) {
    // Right-nested sums keep every v(a) on the stack until the innermost is read.
    std::string text;
    for (int i = 0; i < 150; ++i) text += "v(a)+(";
    text += "v(a)" + std::string(150, ')');
    TestBinder binder;
    Diagnostics diags;
    NodePtr root = parse(text, kStart, diags);
    ASSERT_TRUE(root);
    auto program = compile(*root, binder, diags);
    ASSERT_TRUE(program);
    EXPECT_EQ(program->evaluate(std::vector<double>{2.0}), 302.0);
}

TEST(ExprEval, LongSum_CompilesAndEvaluates) {
    std::string text = "v(a)";
    for (int i = 0; i < 1499; ++i) text += "+v(a)";
    TestBinder binder;
    Diagnostics diags;
    auto program = compile_text(text, binder, diags);
    ASSERT_TRUE(program);
    EXPECT_EQ(program->evaluate(std::vector<double>{0.5}), 750.0);
}

TEST(ExprEval, HandBuiltMalformedTree_IsAnErrorNotACrash) {
    auto bad = std::make_shared<Node>();
    bad->kind = Node::Kind::binary;
    bad->text = "%";
    bad->loc = kStart;
    TestBinder binder;
    Diagnostics diags;
    EXPECT_FALSE(compile(*bad, binder, diags));
    EXPECT_TRUE(diags.contains("malformed expression operator '%'"));
}

}  // namespace
}  // namespace gravelsim::expr
