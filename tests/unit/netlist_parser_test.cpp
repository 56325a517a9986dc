#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/netlist/parser.hpp"

namespace gravelsim::netlist {
namespace {

namespace fs = std::filesystem;
using Strings = std::vector<std::string>;

const char* severity_word(Severity s) {
    return s == Severity::error ? "error" : s == Severity::warning ? "warning" : "note";
}

// A fresh directory per test for .include files, removed afterwards.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() /
                fmt::format("gravelsim_parser_{}_{}_{}", info->test_suite_name(), info->name(), ::getpid());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    fs::path write(const std::string& name, const std::string& text) const {
        fs::path p = path_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
    [[nodiscard]] const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

class ParserTest : public ::testing::Test {
protected:
    Netlist parse(std::string text, const ParseLimits& limits = {}) {
        return parse_text("deck.cir", std::move(text), sources_, diags_, limits);
    }

    // "line:col: severity: message" for every diagnostic, in order.
    Strings diag_lines() const {
        Strings out;
        for (const auto& d : diags_.entries()) {
            out.push_back(fmt::format("{}:{}: {}: {}", d.loc.line, d.loc.col, severity_word(d.severity), d.message));
        }
        return out;
    }
    // The same with the file name, for diagnostics in included files.
    Strings diag_lines_with_file() const {
        Strings out;
        for (const auto& d : diags_.entries()) {
            out.push_back(fmt::format("{}:{}:{}: {}: {}", fs::path(sources_.path(d.loc.file)).filename().string(),
                                      d.loc.line, d.loc.col, severity_word(d.severity), d.message));
        }
        return out;
    }

    static const ElementCard& element(const Scope& scope, std::size_t i) {
        return std::get<ElementCard>(scope.statements.at(i));
    }
    static const DotCard& dot(const Scope& scope, std::size_t i) { return std::get<DotCard>(scope.statements.at(i)); }

    static Strings value_texts(const std::vector<Item>& items) {
        Strings out;
        for (const auto& item : items) out.push_back(item.value.text);
        return out;
    }
    static Strings arg_texts(const Item& item) {
        Strings out;
        for (const auto& v : item.args) out.push_back(v.text);
        return out;
    }
    static void expect_loc(const SourceLoc& loc, std::uint32_t line, std::uint32_t col, std::uint32_t length) {
        EXPECT_EQ(loc.line, line);
        EXPECT_EQ(loc.col, col);
        EXPECT_EQ(loc.length, length);
    }

    SourceManager sources_;
    Diagnostics diags_{1000};
};

// ---------------------------------------------------------------- title

TEST_F(ParserTest, Title_FirstLineIsAlwaysTheTitle) {
    Netlist n = parse(".tran 1m 10m\nR1 a b 1k\n");
    EXPECT_EQ(n.title, ".tran 1m 10m");
    expect_loc(n.title_loc, 1, 1, 12);
    ASSERT_EQ(n.top.statements.size(), 1u);
    EXPECT_EQ(element(n.top, 0).name, "R1");
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Title_CommentLookingTitleAndEmptyTitle) {
    Netlist n = parse("* quarter car model\n");
    EXPECT_EQ(n.title, "* quarter car model");
    Netlist empty = parse("\nR1 a b 1\n");
    EXPECT_EQ(empty.title, "");
    EXPECT_EQ(empty.top.statements.size(), 1u);
}

TEST_F(ParserTest, Title_EmptyFileGivesEmptyNetlist) {
    Netlist n = parse("");
    EXPECT_EQ(n.title, "");
    EXPECT_TRUE(n.top.statements.empty());
    EXPECT_FALSE(n.saw_end);
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Title_CannotBeContinued) {
    Netlist n = parse("title\n+ more\nR1 a b 1\n");
    EXPECT_EQ(n.title, "title");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: continuation line '+' has no card to continue"}));
}

// ---------------------------------------------------------------- comments

TEST_F(ParserTest, Comments_StarLinesAndBlankLinesIgnored) {
    Netlist n = parse("t\n* comment\n   * indented\n\n  \t \nR1 a b 1k\n*R2 c d 1\n");
    ASSERT_EQ(n.top.statements.size(), 1u);
    EXPECT_EQ(element(n.top, 0).loc.line, 6u);
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Comments_SemicolonInline) {
    Netlist n = parse("t\nR1 a b 1k ; load resistor\nR2 a b;c\n");
    EXPECT_EQ(value_texts(element(n.top, 0).items), (Strings{"a", "b", "1k"}));
    EXPECT_EQ(value_texts(element(n.top, 1).items), (Strings{"a", "b"}));
}

TEST_F(ParserTest, Comments_DollarAfterWhitespaceOrAtLineStart) {
    Netlist n = parse("t\n$ whole line\nR1 a b 1k $ inline\n");
    ASSERT_EQ(n.top.statements.size(), 1u);
    EXPECT_EQ(value_texts(element(n.top, 0).items), (Strings{"a", "b", "1k"}));
}

TEST_F(ParserTest, Comments_DollarInsideWordIsNotComment) {
    Netlist n = parse("t\nR1 a$b c 1k\n");
    EXPECT_EQ(value_texts(element(n.top, 0).items), (Strings{"a$b", "c", "1k"}));
}

TEST_F(ParserTest, Comments_NotInsideExpressions) {
    Netlist n = parse("t\n.param a={b;c} d='e $ f'\n");
    // They reach the expression parser, which refuses them where they are,
    // instead of cutting the card short as comments.
    Strings lines = diag_lines();
    ASSERT_EQ(lines.size(), 2u) << fmt::format("{}", fmt::join(lines, "\n"));
    EXPECT_EQ(lines[0].substr(0, 5), "2:12:");
    EXPECT_EQ(lines[1].substr(0, 5), "2:21:");
}

// ---------------------------------------------------------------- CRLF

TEST_F(ParserTest, Crlf_AcceptedEverywhere) {
    Netlist n = parse("title\r\nR1 a b 1k\r\n+ tc=2\r\n.end\r\n");
    EXPECT_EQ(n.title, "title");
    const ElementCard& r = element(n.top, 0);
    ASSERT_EQ(r.items.size(), 4u);
    EXPECT_EQ(r.items[2].value.text, "1k");
    EXPECT_EQ(r.items[3].name, "tc");
    EXPECT_EQ(r.items[3].value.text, "2");
    EXPECT_TRUE(n.saw_end);
    EXPECT_TRUE(diags_.entries().empty());
}

// ---------------------------------------------------------------- continuation

TEST_F(ParserTest, Continuation_TokensKeepPhysicalLocation) {
    Netlist n = parse("t\nR1 a\n+ b\n  +   1k\n");
    const ElementCard& r = element(n.top, 0);
    ASSERT_EQ(r.items.size(), 3u);
    expect_loc(r.items[0].value.loc, 2, 4, 1);
    expect_loc(r.items[1].value.loc, 3, 3, 1);
    expect_loc(r.items[2].value.loc, 4, 7, 2);
    EXPECT_EQ(r.items[2].value.loc.file, r.loc.file);
}

TEST_F(ParserTest, Continuation_AcrossCommentAndBlankLines) {
    Netlist n = parse("t\nR1 a b\n* a comment\n\n+ 1k\nR2 c d 2\n");
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(value_texts(element(n.top, 0).items), (Strings{"a", "b", "1k"}));
    EXPECT_EQ(element(n.top, 1).name, "R2");
}

TEST_F(ParserTest, Continuation_CallSpansLines) {
    Netlist n = parse("t\nV1 in 0 PWL(0 0\n+ 1m 1,\n+ 2m 0)\n");
    const ElementCard& v = element(n.top, 0);
    ASSERT_EQ(v.items.size(), 3u);
    EXPECT_EQ(v.items[2].kind, Item::Kind::call);
    EXPECT_EQ(arg_texts(v.items[2]), (Strings{"0", "0", "1m", "1", "2m", "0"}));
    expect_loc(v.items[2].args[4].loc, 4, 3, 2);
}

TEST_F(ParserTest, Continuation_OrphanAfterTitleIsError) {
    parse("t\n   + R1 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:4: error: continuation line '+' has no card to continue"}));
}

// ---------------------------------------------------------------- elements

TEST_F(ParserTest, Element_NameAndPositionalValues) {
    Netlist n = parse("t\nR1 a b 1k\n");
    const ElementCard& r = element(n.top, 0);
    EXPECT_EQ(r.name, "R1");
    expect_loc(r.loc, 2, 1, 2);
    ASSERT_EQ(r.items.size(), 3u);
    for (const auto& item : r.items) EXPECT_EQ(item.kind, Item::Kind::value);
    EXPECT_EQ(r.items[2].value.text, "1k");
    EXPECT_FALSE(r.items[2].value.braced);
    expect_loc(r.items[2].loc, 2, 8, 2);
}

TEST_F(ParserTest, Element_KeywordElementsAreNotValidated) {
    Netlist n = parse("t\nmass m1 front m=1500\nQ? a b\n");
    const ElementCard& m = element(n.top, 0);
    EXPECT_EQ(m.name, "mass");
    ASSERT_EQ(m.items.size(), 3u);
    EXPECT_EQ(m.items[0].value.text, "m1");
    EXPECT_EQ(m.items[2].kind, Item::Kind::assignment);
    EXPECT_EQ(m.items[2].name, "m");
    EXPECT_EQ(m.items[2].value.text, "1500");
    EXPECT_EQ(element(n.top, 1).name, "Q?");
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Case_KeptAsWritten) {
    Netlist n = parse("t\nRload OUT Gnd 1K\n");
    const ElementCard& r = element(n.top, 0);
    EXPECT_EQ(r.name, "Rload");
    EXPECT_EQ(value_texts(r.items), (Strings{"OUT", "Gnd", "1K"}));
}

TEST_F(ParserTest, Card_MustStartWithAName) {
    Netlist n = parse("t\n= a\n(x) y\n{e} z\nR1 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: expected an element name or a dot command at the start of the card",
                                     "3:1: error: expected an element name or a dot command at the start of the card",
                                     "4:1: error: expected an element name or a dot command at the start of the card"}));
}

// ---------------------------------------------------------------- calls

TEST_F(ParserTest, Call_GroupsNameAndArguments) {
    Netlist n = parse("t\nV1 in 0 SIN(0 1 50)\n.print tran v(a,b) PWL(0 0, 1m 1)\n");
    const Item& sin = element(n.top, 0).items[2];
    EXPECT_EQ(sin.kind, Item::Kind::call);
    EXPECT_EQ(sin.name, "SIN");
    expect_loc(sin.name_loc, 2, 9, 3);
    expect_loc(sin.loc, 2, 9, 11);
    EXPECT_EQ(arg_texts(sin), (Strings{"0", "1", "50"}));
    expect_loc(sin.args[2].loc, 2, 17, 2);

    const DotCard& print = dot(n.top, 1);
    EXPECT_EQ(print.command, "print");
    ASSERT_EQ(print.items.size(), 3u);
    EXPECT_EQ(print.items[0].value.text, "tran");
    EXPECT_EQ(print.items[1].name, "v");
    EXPECT_EQ(arg_texts(print.items[1]), (Strings{"a", "b"}));
    EXPECT_EQ(print.items[2].name, "PWL");
    EXPECT_EQ(arg_texts(print.items[2]), (Strings{"0", "0", "1m", "1"}));
}

TEST_F(ParserTest, Call_WhitespaceBeforeParenStillCall) {
    Netlist n = parse("t\nV1 in 0 SIN (0 1 50)\n");
    const ElementCard& v = element(n.top, 0);
    ASSERT_EQ(v.items.size(), 3u);
    EXPECT_EQ(v.items[2].kind, Item::Kind::call);
    EXPECT_EQ(v.items[2].name, "SIN");
    EXPECT_EQ(arg_texts(v.items[2]), (Strings{"0", "1", "50"}));
}

TEST_F(ParserTest, Call_ArgumentsGlueNestedCallsNegativesAndKeyValues) {
    Netlist n = parse("t\n.model d1 D(IS=1e-14 N = 1, f(g(1), 2) -3 {k})\n");
    const DotCard& m = dot(n.top, 0);
    ASSERT_EQ(m.items.size(), 2u);
    EXPECT_EQ(m.items[1].kind, Item::Kind::call);
    EXPECT_EQ(m.items[1].name, "D");
    EXPECT_EQ(arg_texts(m.items[1]), (Strings{"IS=1e-14", "N = 1", "f(g(1), 2)", "-3", "k"}));
    EXPECT_FALSE(m.items[1].args[0].braced);
    EXPECT_TRUE(m.items[1].args[4].braced);
    expect_loc(m.items[1].args[2].loc, 2, 29, 10);
}

TEST_F(ParserTest, Call_EmptyArgumentList) {
    Netlist n = parse("t\n.print f()\n");
    const Item& f = dot(n.top, 0).items[0];
    EXPECT_EQ(f.kind, Item::Kind::call);
    EXPECT_TRUE(f.args.empty());
}

TEST_F(ParserTest, Parens_UnclosedIsErrorAtOpeningParen) {
    Netlist n = parse("t\nV1 in 0 SIN(0 1 50\nR1 a b 1)\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:12: error: '(' is never closed", "3:9: error: unmatched ')'"}));
}

TEST_F(ParserTest, Parens_UnmatchedCloseIsError) {
    Netlist n = parse("t\nR1 a b 1k)\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:10: error: unmatched ')'"}));
}

TEST_F(ParserTest, Parens_OnlyOutermostUnclosedReported) {
    parse("t\nX f(g(h(1)\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:4: error: '(' is never closed"}));
}

TEST_F(ParserTest, Parens_WithoutNameOnAnElementAreItsNodes) {
    // PSpice's parenthesised node lists, as ngspice 39 reads them.
    Netlist n = parse("t\nE1 (out 0) (in 0) -10\nR1 (a b) 1k\n");
    EXPECT_TRUE(diags_.entries().empty());
    EXPECT_EQ(value_texts(element(n.top, 0).items), (Strings{"out", "0", "in", "0", "-10"}));
    EXPECT_EQ(value_texts(element(n.top, 1).items), (Strings{"a", "b", "1k"}));
    expect_loc(element(n.top, 1).items[1].value.loc, 3, 7, 1);
}

TEST_F(ParserTest, Parens_WithoutNameHoldingMoreThanNamesIsError) {
    Netlist n = parse("t\nR1 (a {b}) 1k\n.foo (c) d\n");
    Strings lines = diag_lines();
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_TRUE(lines[0].starts_with("2:4: error: unexpected '(' without a name before it: a parenthesised node list"))
        << lines[0];
    EXPECT_EQ(lines[1], "3:6: error: unexpected '(' without a name before it");
}

TEST_F(ParserTest, Parens_DeepNestingDoesNotRecurse) {
    std::string deep = "t\nV1 a 0 f" + std::string(100000, '(') + "1" + std::string(100000, ')') + "\n";
    Netlist n = parse(deep);
    EXPECT_TRUE(diags_.entries().empty());
    ASSERT_EQ(element(n.top, 0).items.size(), 3u);
    EXPECT_EQ(element(n.top, 0).items[2].args.size(), 1u);
}

// ---------------------------------------------------------------- assignments

TEST_F(ParserTest, Assignment_WithAndWithoutSpaces) {
    Netlist n = parse("t\nC1 a b 1u IC=0\nC2 a b 1u IC = 0.5\n");
    for (std::size_t i = 0; i < 2; ++i) {
        const ElementCard& c = element(n.top, i);
        ASSERT_EQ(c.items.size(), 4u);
        EXPECT_EQ(c.items[3].kind, Item::Kind::assignment);
        EXPECT_EQ(c.items[3].name, "IC");
        EXPECT_FALSE(c.items[3].key_is_call);
    }
    expect_loc(element(n.top, 0).items[3].name_loc, 2, 11, 2);
    expect_loc(element(n.top, 0).items[3].value.loc, 2, 14, 1);
    EXPECT_EQ(element(n.top, 1).items[3].value.text, "0.5");
    expect_loc(element(n.top, 1).items[3].value.loc, 3, 16, 3);
    expect_loc(element(n.top, 1).items[3].loc, 3, 11, 8);
}

TEST_F(ParserTest, Assignment_BracedValue) {
    Netlist n = parse("t\nK1 a b k={2*k0}\n");
    const Item& k = element(n.top, 0).items[2];
    EXPECT_EQ(k.kind, Item::Kind::assignment);
    EXPECT_EQ(k.name, "k");
    EXPECT_EQ(k.value.text, "2*k0");
    EXPECT_TRUE(k.value.braced);
    expect_loc(k.value.loc, 2, 11, 4);
}

TEST_F(ParserTest, Assignment_KeyIsCall) {
    Netlist n = parse("t\n.ic v(a)=1 v(b, c) = {x}\n");
    const DotCard& ic = dot(n.top, 0);
    EXPECT_EQ(ic.command, "ic");
    ASSERT_EQ(ic.items.size(), 2u);
    EXPECT_EQ(ic.items[0].kind, Item::Kind::assignment);
    EXPECT_TRUE(ic.items[0].key_is_call);
    EXPECT_EQ(ic.items[0].name, "v");
    EXPECT_EQ(arg_texts(ic.items[0]), (Strings{"a"}));
    EXPECT_EQ(ic.items[0].value.text, "1");
    expect_loc(ic.items[0].value.loc, 2, 10, 1);
    EXPECT_TRUE(ic.items[1].key_is_call);
    EXPECT_EQ(arg_texts(ic.items[1]), (Strings{"b", "c"}));
    EXPECT_EQ(ic.items[1].value.text, "x");
    EXPECT_TRUE(ic.items[1].value.braced);
}

TEST_F(ParserTest, Assignment_UnbracedValueTakesGluedTokens) {
    Netlist n = parse("t\nB1 a b V=v(c)*2 tc=-1 w\n");
    const ElementCard& b = element(n.top, 0);
    ASSERT_EQ(b.items.size(), 5u);
    EXPECT_EQ(b.items[2].value.text, "v(c)*2");
    EXPECT_FALSE(b.items[2].value.braced);
    expect_loc(b.items[2].value.loc, 2, 10, 6);
    EXPECT_EQ(b.items[3].value.text, "-1");
    EXPECT_EQ(b.items[4].value.text, "w");
}

TEST_F(ParserTest, Assignment_MissingValueIsErrorAtEquals) {
    parse("t\nC1 a b 1u IC=\nC2 a b 1u IC= )\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:13: error: missing value after '=' for 'IC'",
                                     "3:15: error: unmatched ')'",
                                     "3:13: error: missing value after '=' for 'IC'"}));
}

TEST_F(ParserTest, Assignment_EqualsWithoutNameIsError) {
    parse("t\nR1 a b {r} = 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:12: error: expected a name before '='"}));
}

TEST_F(ParserTest, Braced_ValueAlone) {
    Netlist n = parse("t\nR1 a b {rload * 2}\n");
    const Item& v = element(n.top, 0).items[2];
    EXPECT_EQ(v.kind, Item::Kind::value);
    EXPECT_TRUE(v.value.braced);
    EXPECT_EQ(v.value.text, "rload * 2");
    expect_loc(v.value.loc, 2, 9, 9);
    expect_loc(v.loc, 2, 8, 11);
}

TEST_F(ParserTest, Braced_UnterminatedIsErrorAtOpeningBrace) {
    Netlist n = parse("t\nR1 a b {rload * 2\nR2 a b 1)\n");
    // It ends with its card: the next card is read as before.
    EXPECT_EQ(diag_lines(), (Strings{"2:8: error: unterminated expression: '{' has no matching '}'",
                                     "3:9: error: unmatched ')'"}));
}

TEST_F(ParserTest, Quoted_UnterminatedIsErrorAtOpeningQuote) {
    parse("t\n.param a = 'b + 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:12: error: unterminated expression: opening quote ' has no closing quote"}));
}

TEST_F(ParserTest, Braced_ExpressionContinuedOnNextLine) {
    Netlist n = parse("t\n.param a = {b +\n+ c} d=1\n");
    const DotCard& p = dot(n.top, 0);
    ASSERT_EQ(p.items.size(), 2u);
    EXPECT_EQ(p.items[0].value.text, "b +  c");
    EXPECT_TRUE(p.items[0].value.braced);
    expect_loc(p.items[0].value.loc, 2, 13, 3);
    EXPECT_EQ(p.items[1].name, "d");
    expect_loc(p.items[1].name_loc, 3, 6, 1);
}

// ---------------------------------------------------------------- .param

TEST_F(ParserTest, Param_RhsRunsToNextAssignment) {
    Netlist n = parse("t\n.param a=1k b = {a*2} c=a*2+1 d = 'a + 1' e = a * 2 + 1 f=2\n");
    const DotCard& p = dot(n.top, 0);
    EXPECT_EQ(p.command, "param");
    ASSERT_EQ(p.items.size(), 6u);
    Strings names;
    for (const auto& item : p.items) {
        EXPECT_EQ(item.kind, Item::Kind::assignment);
        names.push_back(item.name);
    }
    EXPECT_EQ(names, (Strings{"a", "b", "c", "d", "e", "f"}));
    EXPECT_EQ(value_texts(p.items), (Strings{"1k", "a*2", "a*2+1", "a + 1", "a * 2 + 1", "2"}));
    EXPECT_FALSE(p.items[0].value.braced);
    EXPECT_TRUE(p.items[1].value.braced);
    EXPECT_FALSE(p.items[2].value.braced);
    EXPECT_TRUE(p.items[3].value.braced);
    EXPECT_FALSE(p.items[4].value.braced);
    expect_loc(p.items[4].value.loc, 2, 47, 9);
    expect_loc(p.items[3].value.loc, 2, 36, 5);
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Param_RhsKeepsComparisonOperators) {
    Netlist n = parse("t\n.param x = a == b y = c <= d z=e>=1 w = f != g\n");
    const DotCard& p = dot(n.top, 0);
    ASSERT_EQ(p.items.size(), 4u);
    EXPECT_EQ(value_texts(p.items), (Strings{"a == b", "c <= d", "e>=1", "f != g"}));
}

TEST_F(ParserTest, Param_RhsWithCallsAndCommas) {
    Netlist n = parse("t\n.param m = max(a, b) * 2 n = 1, o = 2\n");
    const DotCard& p = dot(n.top, 0);
    ASSERT_EQ(p.items.size(), 3u);
    EXPECT_EQ(value_texts(p.items), (Strings{"max(a, b) * 2", "1", "2"}));
}

TEST_F(ParserTest, Param_RhsSpanningContinuationLines) {
    Netlist n = parse("t\n.param a = 1 +\n+ 2 b=3\n");
    const DotCard& p = dot(n.top, 0);
    ASSERT_EQ(p.items.size(), 2u);
    EXPECT_EQ(p.items[0].value.text, "1 + 2");
    expect_loc(p.items[0].value.loc, 2, 12, 1);
    EXPECT_EQ(p.items[1].value.text, "3");
    expect_loc(p.items[1].value.loc, 3, 7, 1);
}

TEST_F(ParserTest, Param_FunctionDefinitionKey) {
    Netlist n = parse("t\n.param f(x) = x * 2 g = 1\n.func h(y) = y + 1\n");
    const DotCard& p = dot(n.top, 0);
    ASSERT_EQ(p.items.size(), 2u);
    EXPECT_TRUE(p.items[0].key_is_call);
    EXPECT_EQ(p.items[0].name, "f");
    EXPECT_EQ(arg_texts(p.items[0]), (Strings{"x"}));
    EXPECT_EQ(p.items[0].value.text, "x * 2");
    const DotCard& f = dot(n.top, 1);
    EXPECT_EQ(f.command, "func");
    ASSERT_EQ(f.items.size(), 1u);
    EXPECT_EQ(f.items[0].value.text, "y + 1");
}

TEST_F(ParserTest, Param_MissingValueIsError) {
    Netlist n = parse("t\n.param a= b=2\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:9: error: missing value after '=' for 'a'"}));
}

TEST_F(ParserTest, Param_UppercaseCommandLowered) {
    Netlist n = parse("t\n.PARAM Rload = 1k\n");
    const DotCard& p = dot(n.top, 0);
    EXPECT_EQ(p.command, "param");
    EXPECT_EQ(p.items[0].name, "Rload");
}

// ---------------------------------------------------------------- X instances

TEST_F(ParserTest, Instance_ParamsAfterSubcktNameUseParamRule) {
    Netlist n = parse("t\nX1 a b amp gain = 2 * g0 r={r0}\nx2 c d amp PARAMS: gain=3\n");
    const ElementCard& x = element(n.top, 0);
    ASSERT_EQ(x.items.size(), 5u);
    EXPECT_EQ(value_texts(x.items), (Strings{"a", "b", "amp", "2 * g0", "r0"}));
    EXPECT_EQ(x.items[3].kind, Item::Kind::assignment);
    EXPECT_EQ(x.items[3].name, "gain");
    expect_loc(x.items[3].value.loc, 2, 19, 6);
    EXPECT_TRUE(x.items[4].value.braced);

    const ElementCard& x2 = element(n.top, 1);
    ASSERT_EQ(x2.items.size(), 4u);
    EXPECT_EQ(x2.items[3].name, "gain");
}

TEST_F(ParserTest, Instance_OtherElementsUseGluedRule) {
    Netlist n = parse("t\nR1 a b r = 2 * g0\n");
    const ElementCard& r = element(n.top, 0);
    EXPECT_EQ(value_texts(r.items), (Strings{"a", "b", "2", "*", "g0"}));
}

// ---------------------------------------------------------------- subckt

TEST_F(ParserTest, Subckt_PinsParamsAndBody) {
    Netlist n = parse("t\n.subckt quarter wheel body params: ks=20k cs = 1.5k\n"
                      "Rk wheel body {ks}\n.ends quarter\nX1 w b quarter\n");
    EXPECT_TRUE(diags_.entries().empty());
    ASSERT_EQ(n.top.subckts.size(), 1u);
    const SubcktDef& s = *n.top.subckts[0];
    EXPECT_EQ(s.name, "quarter");
    expect_loc(s.loc, 2, 1, 7);
    expect_loc(s.name_loc, 2, 9, 7);
    ASSERT_EQ(s.pins.size(), 2u);
    EXPECT_EQ(s.pins[0].text, "wheel");
    EXPECT_EQ(s.pins[1].text, "body");
    ASSERT_EQ(s.params.size(), 2u);
    EXPECT_EQ(s.params[0].name, "ks");
    EXPECT_EQ(s.params[0].value.text, "20k");
    EXPECT_EQ(s.params[1].name, "cs");
    EXPECT_EQ(s.params[1].value.text, "1.5k");
    ASSERT_EQ(s.body.statements.size(), 1u);
    EXPECT_EQ(element(s.body, 0).name, "Rk");
    ASSERT_EQ(n.top.statements.size(), 1u);
    EXPECT_EQ(element(n.top, 0).name, "X1");
}

TEST_F(ParserTest, Subckt_ParamsKeywordUppercaseAndBareAssignments) {
    Netlist n = parse("t\n.SUBCKT a p q PARAMS: k=1\n.ENDS\n.subckt b p k = 2 * x m=3\n.ends b\n");
    ASSERT_EQ(n.top.subckts.size(), 2u);
    EXPECT_EQ(n.top.subckts[0]->params.size(), 1u);
    EXPECT_EQ(n.top.subckts[0]->pins.size(), 2u);
    const SubcktDef& b = *n.top.subckts[1];
    ASSERT_EQ(b.pins.size(), 1u);
    ASSERT_EQ(b.params.size(), 2u);
    EXPECT_EQ(b.params[0].value.text, "2 * x");
    EXPECT_EQ(b.params[1].value.text, "3");
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Subckt_NestedDefinitionsAreScoped) {
    Netlist n = parse("t\n.subckt outer a\n.subckt inner b\nR1 b 0 1\n.ends inner\nXi a inner\n.ends outer\n");
    EXPECT_TRUE(diags_.entries().empty());
    ASSERT_EQ(n.top.subckts.size(), 1u);
    const SubcktDef& outer = *n.top.subckts[0];
    EXPECT_EQ(outer.name, "outer");
    ASSERT_EQ(outer.body.subckts.size(), 1u);
    EXPECT_EQ(outer.body.subckts[0]->name, "inner");
    ASSERT_EQ(outer.body.statements.size(), 1u);
    EXPECT_EQ(element(outer.body, 0).name, "Xi");
    EXPECT_EQ(element(outer.body.subckts[0]->body, 0).name, "R1");
    EXPECT_TRUE(n.top.statements.empty());
}

TEST_F(ParserTest, Subckt_EndsNameIsCaseInsensitive) {
    parse("t\n.subckt Quarter a\n.ends QUARTER\n");
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, Subckt_EndsNameMismatchIsError) {
    Netlist n = parse("t\n.subckt quarter a\n.ends half\n.ends\n");
    EXPECT_EQ(diag_lines(), (Strings{"3:7: error: '.ends half' does not match the open '.subckt quarter'",
                                     "2:1: note: '.subckt quarter' starts here",
                                     // the definition was closed anyway
                                     "4:1: error: '.ends' without a matching '.subckt'"}));
}

TEST_F(ParserTest, Subckt_MissingEndsIsErrorAtSubcktCard) {
    Netlist n = parse("t\nR0 x y 1\n  .subckt quarter a\nR1 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"3:3: error: '.subckt quarter' is never closed by '.ends'"}));
}

TEST_F(ParserTest, Subckt_MissingEndsBeforeEnd) {
    Netlist n = parse("t\n.subckt a p\n.subckt b q\n.end\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: '.subckt a' is never closed by '.ends'",
                                     "3:1: error: '.subckt b' is never closed by '.ends'"}));
    EXPECT_TRUE(n.saw_end);
}

TEST_F(ParserTest, Subckt_StrayEndsIsError) {
    parse("t\nR1 a b 1\n.ends foo\n");
    EXPECT_EQ(diag_lines(), (Strings{"3:1: error: '.ends' without a matching '.subckt'"}));
}

TEST_F(ParserTest, Subckt_MissingNameIsError) {
    Netlist n = parse("t\n.subckt\nR1 a b 1\n.ends\nR2 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: '.subckt' needs a name"}));
}

TEST_F(ParserTest, Subckt_NonAssignmentAfterParamsIsError) {
    Netlist n = parse("t\n.subckt s a params: oops k=1\n.ends\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:21: error: expected 'name=value' after 'params:' of '.subckt s'"}));
}

TEST_F(ParserTest, Subckt_BadPinIsError) {
    Netlist n = parse("t\n.subckt s a {b} c\n.ends\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:13: error: expected a pin name of '.subckt s', found '{b}'"}));
}

TEST_F(ParserTest, Subckt_LexErrorStillOpensTheDefinition) {
    Netlist n = parse("t\n.subckt s a params: k={1\nR1 a 0 1\n.ends s\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:23: error: unterminated expression: '{' has no matching '}'"}));
}

TEST_F(ParserTest, Subckt_NestingDepthIsLimited) {
    ParseLimits limits;
    limits.max_subckt_depth = 3;
    std::string text = "t\n";
    for (int i = 0; i < 5; ++i) text += fmt::format(".subckt s{} a\n", i);
    for (int i = 4; i >= 0; --i) text += fmt::format(".ends s{}\n", i);
    Netlist n = parse(text, limits);
    EXPECT_EQ(diag_lines(), (Strings{"5:1: error: '.subckt' definitions are nested deeper than 3",
                                     "6:1: error: '.subckt' definitions are nested deeper than 3"}));
}

// ---------------------------------------------------------------- .include

TEST_F(ParserTest, Include_RelativeToIncludingFile) {
    TempDir dir;
    dir.write("main.cir", "main\n.include parts/spring.cir\nR9 a b 1\n");
    dir.write("parts/spring.cir", "Rk a b 1k\n.inc ../common.cir\n");
    dir.write("common.cir", "* shared\nCc a b 1u\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    EXPECT_EQ(n.title, "main");
    ASSERT_EQ(n.top.statements.size(), 3u);
    // The included file's first line is a card, not a title.
    const ElementCard& rk = element(n.top, 0);
    EXPECT_EQ(rk.name, "Rk");
    EXPECT_EQ(fs::path(sources_.path(rk.loc.file)), (dir.path() / "parts/spring.cir").lexically_normal());
    expect_loc(rk.loc, 1, 1, 2);
    const ElementCard& cc = element(n.top, 1);
    EXPECT_EQ(cc.name, "Cc");
    EXPECT_EQ(fs::path(sources_.path(cc.loc.file)), (dir.path() / "common.cir").lexically_normal());
    expect_loc(cc.items[2].loc, 2, 8, 2);
    EXPECT_EQ(element(n.top, 2).name, "R9");
}

TEST_F(ParserTest, Include_StatementsLandInCurrentScope) {
    TempDir dir;
    dir.write("body.cir", "R1 a b 1\n.subckt inner x\n.ends\n");
    dir.write("main.cir", "t\n.subckt outer a b\n.include \"body.cir\"\n.ends outer\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    ASSERT_EQ(n.top.subckts.size(), 1u);
    const SubcktDef& outer = *n.top.subckts[0];
    ASSERT_EQ(outer.body.statements.size(), 1u);
    ASSERT_EQ(outer.body.subckts.size(), 1u);
    EXPECT_EQ(outer.body.subckts[0]->name, "inner");
}

TEST_F(ParserTest, Include_QuotedNameWithSpaces) {
    TempDir dir;
    dir.write("my parts.cir", "R1 a b 1\n");
    dir.write("main.cir", "t\n.INCLUDE \"my parts.cir\" ; quoted\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    EXPECT_EQ(n.top.statements.size(), 1u);
}

TEST_F(ParserTest, Include_UnterminatedQuoteIsError) {
    parse("t\n.include \"parts.cir\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:10: error: unterminated '\"' in the file name"}));
}

TEST_F(ParserTest, Include_WithoutFileNameIsError) {
    parse("t\n.include\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: '.include' needs a file name"}));
}

TEST_F(ParserTest, Include_MissingFileIsErrorAtPathWithReason) {
    TempDir dir;
    dir.write("main.cir", "t\n.include   nothere.cir\nR1 a b 1\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    std::string expected = (dir.path() / "nothere.cir").lexically_normal().string();
    EXPECT_EQ(diag_lines(),
              (Strings{"2:12: error: cannot open include file '" + expected + "': No such file or directory"}));
    expect_loc(diags_.entries()[0].loc, 2, 12, 11);
}

TEST_F(ParserTest, Include_DirectoryIsErrorWithReason) {
    TempDir dir;
    fs::create_directories(dir.path() / "sub");
    dir.write("main.cir", "t\n.include sub\n");
    parse_file(dir.path() / "main.cir", sources_, diags_);
    ASSERT_EQ(diags_.entries().size(), 1u);
    EXPECT_TRUE(diags_.contains("Is a directory")) << diags_.render(sources_);
}

TEST_F(ParserTest, Include_CycleIsErrorNamingTheChain) {
    TempDir dir;
    dir.write("a.cir", "top\nRa x y 1\n.include b.cir\n");
    dir.write("b.cir", "Rb x y 1\n.include ./a.cir\n");
    fs::path a = dir.path() / "a.cir";
    Netlist n = parse_file(a, sources_, diags_);
    std::string la = a.string();
    std::string lb = (dir.path() / "b.cir").string();
    EXPECT_EQ(diag_lines_with_file(), (Strings{"b.cir:2:10: error: include cycle: " + la + " -> " + lb + " -> " + la}));
}

TEST_F(ParserTest, Include_SelfIncludeIsCycle) {
    TempDir dir;
    dir.write("a.cir", "t\n.include a.cir\n");
    parse_file(dir.path() / "a.cir", sources_, diags_);
    ASSERT_EQ(diags_.entries().size(), 1u);
    EXPECT_TRUE(diags_.contains("include cycle: ")) << diags_.render(sources_);
}

TEST_F(ParserTest, Include_DepthIsLimited) {
    TempDir dir;
    for (int i = 0; i < 6; ++i) dir.write(fmt::format("f{}.cir", i), fmt::format("R{} a b 1\n.include f{}.cir\n", i, i + 1));
    dir.write("main.cir", "t\n.include f0.cir\n");
    ParseLimits limits;
    limits.max_include_depth = 3;
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_, limits);
    EXPECT_EQ(diag_lines_with_file(), (Strings{"f2.cir:2:10: error: '.include' files are nested deeper than 3"}));
}

TEST_F(ParserTest, Include_SubcktMustCloseInTheSameFile) {
    TempDir dir;
    dir.write("open.cir", ".subckt half a\nR1 a 0 1\n");
    dir.write("main.cir", "t\n.include open.cir\n.ends half\n");
    parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_EQ(diag_lines_with_file(), (Strings{"open.cir:1:1: error: '.subckt half' is never closed by '.ends'",
                                               "main.cir:3:1: error: '.ends' without a matching '.subckt'"}));
}

TEST_F(ParserTest, Include_EndInIncludedFileEndsOnlyThatFile) {
    TempDir dir;
    dir.write("part.cir", "R1 a b 1\n.end\nR2 a b 1\n");
    dir.write("main.cir", "t\n.include part.cir\nR3 a b 1\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_EQ(diag_lines_with_file(), (Strings{"part.cir:2:1: warning: '.end' in an included file ends only that file"}));
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(element(n.top, 1).name, "R3");
    EXPECT_FALSE(n.saw_end);
}

TEST_F(ParserTest, Include_ErrorsInIncludedFileCarryItsLocation) {
    TempDir dir;
    dir.write("bad.cir", "\n\nR1 a b {x\n");
    dir.write("main.cir", "t\n.include bad.cir\n");
    parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_EQ(diag_lines_with_file(),
              (Strings{"bad.cir:3:8: error: unterminated expression: '{' has no matching '}'"}));
}

TEST_F(ParserTest, Include_ParseTextLabelIsTheBaseDirectory) {
    TempDir dir;
    dir.write("lib/part.cir", "R1 a b 1\n");
    Netlist n = parse_text((dir.path() / "lib" / "deck.cir").string(), "t\n.include part.cir\n", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    EXPECT_EQ(n.top.statements.size(), 1u);
}

TEST_F(ParserTest, Include_TinyIncludingFileSurvivesSourceGrowth) {
    // Short texts live inside std::string itself, so registering more files
    // moves them; the reader must not keep views across an include.
    TempDir dir;
    dir.write("b", "Rb x y 1\n");
    dir.write("c", "Rc x y 1\n");
    Netlist n = parse_text((dir.path() / "a").string(), "t\n.inc b\nR\n.inc c\nS\n", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    Strings names;
    for (const auto& s : n.top.statements) names.push_back(std::get<ElementCard>(s).name);
    EXPECT_EQ(names, (Strings{"Rb", "R", "Rc", "S"}));
}

TEST_F(ParserTest, ParseFile_MissingTopFileIsError) {
    Netlist n = parse_file("/nonexistent/gravelsim/deck.cir", sources_, diags_);
    ASSERT_EQ(diags_.entries().size(), 1u);
    EXPECT_FALSE(diags_.entries()[0].loc.valid());
    EXPECT_EQ(diags_.entries()[0].message, "cannot open '/nonexistent/gravelsim/deck.cir': No such file or directory");
    EXPECT_TRUE(n.top.statements.empty());
}

// ---------------------------------------------------------------- .control / .end / .lib

TEST_F(ParserTest, Control_UnreadableCommandIgnoredWithAWarning) {
    Netlist n = parse("t\nR1 a b 1\n.control\nrun\nplot v(a) {junk\n.endc\nR2 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"5:1: warning: this 'plot' command of a .control block cannot be read as a "
                                     "netlist card; ignored"}));
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(element(n.top, 1).name, "R2");
}

TEST_F(ParserTest, Control_NeverClosedIsError) {
    Netlist n = parse("t\n.control\nrun\nR2 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"4:1: warning: 'r2' in a .control block is not run by gravelsim; ignored",
                                     "2:1: error: '.control' is never closed by '.endc'"}));
    EXPECT_TRUE(n.top.statements.empty());
}

TEST_F(ParserTest, Control_AnalysisAndPlotStandForDotCardsWithoutADotAnalysis) {
    Netlist n = parse("t\nR1 a 0 1\n.control\nset color0=white\ntran 1u 1m\nplot v(a) xlimit 0 1m\n.endc\n");
    EXPECT_EQ(diag_lines(),
              (Strings{"4:1: warning: 'set' in a .control block is not run by gravelsim; ignored",
                       "6:11: warning: 'xlimit 0 1m' of this 'plot' command are not a vector gravelsim prints; "
                       "ignored"}));
    ASSERT_EQ(n.top.statements.size(), 3u);
    const auto& tran = std::get<DotCard>(n.top.statements[1]);
    EXPECT_EQ(tran.command, "tran");
    EXPECT_EQ(value_texts(tran.items), (Strings{"1u", "1m"}));
    expect_loc(tran.loc, 5, 1, 4);
    const auto& print = std::get<DotCard>(n.top.statements[2]);
    EXPECT_EQ(print.command, "print");
    ASSERT_EQ(print.items.size(), 2u);
    EXPECT_EQ(print.items[0].value.text, "tran");
    EXPECT_EQ(print.items[1].name, "v");
}

TEST_F(ParserTest, Control_AnalysisNotRunBesideADotAnalysis) {
    Netlist n = parse("t\nR1 a 0 1\n.tran 1u 1m\n.control\nac dec 10 1 1k\n.endc\n");
    EXPECT_EQ(diag_lines(), (Strings{"5:1: warning: 'ac' in a .control block is not run: the netlist's own analysis "
                                     "cards are (ngspice would run both)"}));
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(std::get<DotCard>(n.top.statements[1]).command, "tran");
}

TEST_F(ParserTest, Control_PlotAfterRunPrintsTheNetlistsTransient) {
    Netlist n = parse("t\nR1 a 0 1\n.tran 1u 1m\n.control\nrun\nplot v(a)\n.endc\n");
    EXPECT_TRUE(diags_.entries().empty());
    ASSERT_EQ(n.top.statements.size(), 3u);
    const auto& print = std::get<DotCard>(n.top.statements[2]);
    EXPECT_EQ(print.command, "print");
    EXPECT_EQ(print.items[0].value.text, "tran");
}

TEST_F(ParserTest, Control_StrayEndcIsError) {
    parse("t\n.endc\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: '.endc' without a matching '.control'"}));
}

TEST_F(ParserTest, End_StopsParsingAndIsRecorded) {
    Netlist n = parse("t\nR1 a b 1\n.END\nR2 a b {oops\n");
    EXPECT_TRUE(n.saw_end);
    EXPECT_EQ(n.top.statements.size(), 1u);
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, End_AbsentLeavesSawEndFalse) {
    Netlist n = parse("t\nR1 a b 1\n.ends_not\n");
    EXPECT_FALSE(n.saw_end);
    EXPECT_EQ(dot(n.top, 1).command, "ends_not");
}

TEST_F(ParserTest, Lib_ReadsOnlyTheNamedSection) {
    TempDir dir;
    dir.write("models.lib", "* corners\n.lib fast\nRf a b 1\n.endl\n.LIB slow\nRs a b 2\n.subckt cell x\n.ends\n.endl slow\n");
    dir.write("main.cir", "main\n.lib models.lib SLOW\nR9 a b 1\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(element(n.top, 0).name, "Rs");
    EXPECT_EQ(element(n.top, 1).name, "R9");
    ASSERT_EQ(n.top.subckts.size(), 1u);
}

TEST_F(ParserTest, Lib_SectionsOfTheTopFileAreDefinitionsOnly) {
    // A file may hold sections and read one of them itself.
    TempDir dir;
    dir.write("main.cir", "main\n.lib tt\nRt a b 1\n.endl\n.lib ff\nRf a b 1\n.endl\n.lib main.cir tt\nR9 a b 1\n");
    Netlist n = parse_file(dir.path() / "main.cir", sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty()) << diags_.render(sources_);
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(element(n.top, 0).name, "Rt");
    EXPECT_EQ(element(n.top, 1).name, "R9");
}

TEST_F(ParserTest, Lib_MissingSectionUnclosedSectionAndStrayEndl_AreErrors) {
    TempDir dir;
    dir.write("models.lib", ".lib tt\nR1 a b 1\n");
    dir.write("main.cir", "main\n.lib models.lib ff\n.endl\n.lib models.lib tt\n");
    parse_file(dir.path() / "main.cir", sources_, diags_);
    const std::string text = diags_.render(sources_);
    EXPECT_NE(text.find("2:17: error: no library section 'ff' in"), std::string::npos) << text;
    EXPECT_NE(text.find("3:1: error: '.endl' without a library section ('.lib NAME') to close"), std::string::npos) << text;
    EXPECT_NE(text.find("1:1: error: library section 'tt' is never closed by '.endl'"), std::string::npos) << text;
}

TEST_F(ParserTest, Lib_WithoutSectionNameIsError) {
    TempDir dir;
    dir.write("models.lib", ".lib tt\n.endl\n");
    dir.write("main.cir", "main\n.lib models.lib\n");
    parse_file(dir.path() / "main.cir", sources_, diags_);
    // `.lib models.lib` alone opens a section named models.lib, never closed.
    EXPECT_NE(diags_.render(sources_).find("library section 'models.lib' is never closed"), std::string::npos)
        << diags_.render(sources_);
}

// ---------------------------------------------------------------- dot cards

TEST_F(ParserTest, DotCard_CommandLowerCasedItemsAsWritten) {
    Netlist n = parse("t\n.TRAN 1m 10M uic\n.Options RelTol=1e-4\n");
    const DotCard& tran = dot(n.top, 0);
    EXPECT_EQ(tran.command, "tran");
    expect_loc(tran.loc, 2, 1, 5);
    EXPECT_EQ(value_texts(tran.items), (Strings{"1m", "10M", "uic"}));
    const DotCard& opt = dot(n.top, 1);
    EXPECT_EQ(opt.command, "options");
    EXPECT_EQ(opt.items[0].name, "RelTol");
}

TEST_F(ParserTest, DotCard_EmptyCommandIsError) {
    Netlist n = parse("t\n. tran\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: expected a command name after '.'"}));
    EXPECT_TRUE(n.top.statements.empty());
}

// ---------------------------------------------------------------- robustness

TEST_F(ParserTest, LongLine_IsErrorAndParsingContinues) {
    ParseLimits limits;
    limits.max_line_length = 40;
    Netlist n = parse("t\nR1 a b " + std::string(60, '1') + "\n+ tc=1\nR2 a b 1)\n", limits);
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: line is 67 bytes long; the limit is 40", "4:9: error: unmatched ')'"}));
}

TEST_F(ParserTest, Nul_IsErrorAndParsingContinues) {
    Netlist n = parse(std::string("t\nR1 a\0 b 1\nR2 a b 1)\n", 22));
    EXPECT_EQ(diag_lines(), (Strings{"2:5: error: unexpected NUL byte", "3:9: error: unmatched ')'"}));
}

TEST_F(ParserTest, InvalidUtf8_DoesNotCrash) {
    Netlist n = parse("t\xff\nR\xc3\x28 a\xa0\xa1 b 1\n\xfe\xff\n");
    // "R\xc3(" opens a call that is never closed; the bytes are otherwise words.
    EXPECT_EQ(diag_lines(), (Strings{"2:3: error: '(' is never closed"}));
    EXPECT_EQ(n.title, "t\xff");
}

TEST_F(ParserTest, Garbage_DoesNotCrash) {
    std::string junk;
    for (int i = 0; i < 20000; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) % 256));
    parse("t\n" + junk);
    SUCCEED();
}

TEST_F(ParserTest, Recovery_ReportsEveryProblemAndKeepsGoing) {
    Netlist n = parse("t\nR1 a b {x\nR2 a b 1\n.ends\nR3 a b c)\nV1 a 0 SIN(0 1\nR4 a b 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"2:8: error: unterminated expression: '{' has no matching '}'",
                                     "4:1: error: '.ends' without a matching '.subckt'",
                                     "5:9: error: unmatched ')'",
                                     "6:11: error: '(' is never closed"}));
}

// ---------------------------------------------------------------- large inputs
// Speed is measured by tools/bench, not asserted here: these check that large
// inputs parse completely and correctly.

TEST_F(ParserTest, LargeInput_MillionElementLinesAllParsed) {
    std::string text = "big\n";
    text.reserve(30'000'000);
    for (int i = 0; i < 1'000'000; ++i) text += fmt::format("R{} n{} n{} 1k\n", i, i, i + 1);
    Netlist n = parse(std::move(text));
    EXPECT_EQ(n.top.statements.size(), 1'000'000u);
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(ParserTest, LargeInput_LongContinuedCardKeepsEveryArgument) {
    std::string text = "t\nV1 a 0 PWL(\n";
    for (int i = 0; i < 200'000; ++i) text += fmt::format("+ {}m {}\n", i, i % 2);
    text += "+ )\n.param p = 1\n";
    for (int i = 0; i < 200'000; ++i) text += fmt::format("+ + {}\n", i);
    Netlist n = parse(std::move(text));
    EXPECT_TRUE(diags_.entries().empty());
    ASSERT_EQ(n.top.statements.size(), 2u);
    EXPECT_EQ(element(n.top, 0).items[2].args.size(), 400'000u);
}

// ---------------------------------------------------------------- checked before built

TEST_F(ParserTest, Checked_ExpressionSyntaxIsAParseError) {
    // Where the expression parser would stop, not where the elaborator would get to it.
    Netlist n = parse("t\nR1 a 0 {2*(1+}\nV1 a 0 SIN(0 {1**} 50)\n.tran 1m {1m+*2}\n");
    Strings lines = diag_lines();
    ASSERT_EQ(lines.size(), 3u) << fmt::format("{}", fmt::join(lines, "\n"));
    EXPECT_EQ(lines[0].substr(0, 12), "2:14: error:");
    EXPECT_EQ(lines[1].substr(0, 2), "3:");
    EXPECT_EQ(lines[2].substr(0, 2), "4:");
}

TEST_F(ParserTest, Checked_EvenInASubcircuitNobodyUses) {
    parse("t\n.subckt unused a params: k={3*}\nR1 a 0 {k/}\n.ends\n");
    Strings lines = diag_lines();
    ASSERT_EQ(lines.size(), 2u) << fmt::format("{}", fmt::join(lines, "\n"));
    EXPECT_EQ(lines[0].substr(0, 2), "2:");
    EXPECT_EQ(lines[1].substr(0, 2), "3:");
}

TEST_F(ParserTest, Checked_NamesAreNotJudgedHere) {
    // Unknown parameters and functions are the elaborator's to report, with suggestions.
    Netlist n = parse("t\nR1 a 0 {nosuch * frobnicate(2)}\n.print tran {v(a) * 2}\n");
    EXPECT_TRUE(diags_.entries().empty());
    EXPECT_EQ(n.top.statements.size(), 2u);
}

TEST_F(ParserTest, Checked_ABrokenTextBuildsNoTree) {
    // Everything is still checked (both errors are found), but none of it is kept.
    Netlist n = parse("the title\nR1 a 0 1k\nR2 a 0 {1+}\nC1 a 0 1u\nR3 a b )\n.end\n");
    EXPECT_EQ(diags_.error_count(), 2u);
    EXPECT_TRUE(n.top.statements.empty());
    EXPECT_TRUE(n.top.subckts.empty());
    EXPECT_EQ(n.title, "the title");
}

TEST_F(ParserTest, Checked_WarningsAreReportedOnce) {
    // The tree is built in a second pass over the same text; it must not repeat them.
    Netlist n = parse("t\n.control\nset x=1\n.endc\nR1 a 0 1\n");
    EXPECT_EQ(diag_lines(), (Strings{"3:1: warning: 'set' in a .control block is not run by gravelsim; ignored"}));
    EXPECT_EQ(n.top.statements.size(), 1u);
}

TEST_F(ParserTest, Checked_AnIncludedFileIsReadOnceForBothPasses) {
    TempDir dir;
    fs::path inc = dir.write("part.inc", "R9 a 0 9\n");
    fs::path top = dir.write("top.cir", "t\n.include part.inc\n.include part.inc\n");
    Netlist n = parse_file(top, sources_, diags_);
    EXPECT_TRUE(diags_.entries().empty());
    ASSERT_EQ(n.top.statements.size(), 2u);
    // The top file and the included one, each registered once.
    EXPECT_EQ(sources_.file_count(), 3u);  // index 0 is "no file"
}

}  // namespace
}  // namespace gravelsim::netlist
