#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <fmt/format.h>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/netlist/lexer.hpp"

namespace gravelsim::netlist {
namespace {

class LexerTest : public ::testing::Test {
protected:
    // Reads every logical line of `text` (no title handling at this layer).
    void read(std::string text, std::size_t max_line_length = 1 << 20) {
        file_ = sources_.add("lex.cir", std::move(text));
        LineReader reader(sources_, file_, max_line_length);
        LogicalLine line;
        lines_.clear();
        while (reader.next(line, diags_)) lines_.push_back(line);
    }

    // Lexes the only card of `text`.
    void lex(std::string text) {
        read(std::move(text));
        ASSERT_EQ(lines_.size(), 1u);
        ok_ = lexer_.lex(lines_[0], tokens_, diags_);
    }

    std::vector<std::string> texts() const {
        std::vector<std::string> out;
        for (const auto& t : tokens_) out.emplace_back(t.text);
        return out;
    }

    std::vector<std::string> diag_lines() const {
        std::vector<std::string> out;
        for (const auto& d : diags_.entries()) {
            const char* sev = d.severity == Severity::error ? "error" : d.severity == Severity::warning ? "warning" : "note";
            out.push_back(fmt::format("{}:{}: {}: {}", d.loc.line, d.loc.col, sev, d.message));
        }
        return out;
    }

    SourceManager sources_;
    Diagnostics diags_;
    std::uint32_t file_ = 0;
    std::vector<LogicalLine> lines_;
    Lexer lexer_;
    std::vector<Token> tokens_;
    bool ok_ = false;
};

using Strings = std::vector<std::string>;

TEST_F(LexerTest, Words_SplitOnWhitespace) {
    lex("R1 a\tb   1k\n");
    EXPECT_TRUE(ok_);
    EXPECT_EQ(texts(), (Strings{"R1", "a", "b", "1k"}));
    for (const auto& t : tokens_) EXPECT_EQ(t.kind, TokenKind::word);
    EXPECT_EQ(tokens_[3].loc.line, 1u);
    EXPECT_EQ(tokens_[3].loc.col, 10u);
    EXPECT_EQ(tokens_[3].loc.length, 2u);
    EXPECT_EQ(tokens_[3].loc.file, file_);
}

TEST_F(LexerTest, Punctuation_IsSeparateTokens) {
    lex("V1 SIN(0,1)=x\n");
    EXPECT_EQ(texts(), (Strings{"V1", "SIN", "(", "0", ",", "1", ")", "=", "x"}));
    EXPECT_EQ(tokens_[2].kind, TokenKind::lparen);
    EXPECT_EQ(tokens_[4].kind, TokenKind::comma);
    EXPECT_EQ(tokens_[6].kind, TokenKind::rparen);
    EXPECT_EQ(tokens_[7].kind, TokenKind::equals);
    EXPECT_EQ(tokens_[7].loc.col, 12u);
}

TEST_F(LexerTest, SpaceBefore_MarksWhitespaceAndLineStart) {
    lex("a b(c) = d\n");
    ASSERT_EQ(tokens_.size(), 7u);
    EXPECT_TRUE(tokens_[0].space_before);   // line start
    EXPECT_TRUE(tokens_[1].space_before);   // b
    EXPECT_FALSE(tokens_[2].space_before);  // (
    EXPECT_FALSE(tokens_[4].space_before);  // )
    EXPECT_TRUE(tokens_[5].space_before);   // =
}

TEST_F(LexerTest, BraceExpression_NestedBracesAreOneToken) {
    lex("x {a*{b}+c} y\n");
    ASSERT_EQ(tokens_.size(), 3u);
    EXPECT_EQ(tokens_[1].kind, TokenKind::expression);
    EXPECT_EQ(tokens_[1].open, '{');
    EXPECT_EQ(tokens_[1].text, "a*{b}+c");
    EXPECT_EQ(tokens_[1].loc.col, 4u);  // first char inside the braces
    EXPECT_EQ(tokens_[1].loc.length, 7u);
    EXPECT_EQ(tokens_[1].begin, 2u);
    EXPECT_EQ(tokens_[1].end, 11u);
}

TEST_F(LexerTest, QuotedExpression_IsOneTokenWithRawText) {
    lex("d = 'a + (1'\n");
    ASSERT_EQ(tokens_.size(), 3u);
    EXPECT_EQ(tokens_[2].kind, TokenKind::expression);
    EXPECT_EQ(tokens_[2].open, '\'');
    EXPECT_EQ(tokens_[2].text, "a + (1");
    EXPECT_EQ(tokens_[2].loc.col, 6u);
}

TEST_F(LexerTest, ExpressionEndsWord) {
    lex("k={2*k0}\n");
    EXPECT_EQ(texts(), (Strings{"k", "=", "2*k0"}));
    EXPECT_FALSE(tokens_[2].space_before);
}

TEST_F(LexerTest, SemicolonComment_EndsLineAnywhere) {
    lex("R1 a b 1k ; the load\n");
    EXPECT_EQ(texts(), (Strings{"R1", "a", "b", "1k"}));
    diags_ = Diagnostics{};
    lex("R1 a;b\n");
    EXPECT_EQ(texts(), (Strings{"R1", "a"}));
}

TEST_F(LexerTest, DollarComment_OnlyAfterWhitespace) {
    lex("R1 a$b c $ comment\n");
    EXPECT_EQ(texts(), (Strings{"R1", "a$b", "c"}));
}

TEST_F(LexerTest, Comments_NotInsideExpressions) {
    lex("p {a;b} 'c $ d' e\n");
    EXPECT_EQ(texts(), (Strings{"p", "a;b", "c $ d", "e"}));
}

TEST_F(LexerTest, UnterminatedBrace_ErrorAtOpeningChar) {
    lex("R1 a b {1k*2\n");
    EXPECT_FALSE(ok_);
    EXPECT_EQ(diag_lines(), (Strings{"1:8: error: unterminated expression: '{' has no matching '}'"}));
}

TEST_F(LexerTest, UnterminatedQuote_ErrorAtOpeningChar) {
    lex("x 'a + b\n");
    EXPECT_FALSE(ok_);
    EXPECT_EQ(diag_lines(), (Strings{"1:3: error: unterminated expression: opening quote ' has no closing quote"}));
}

TEST_F(LexerTest, UnmatchedCloseBrace_IsReportedAndSkipped) {
    lex("a } b\n");
    EXPECT_FALSE(ok_);
    EXPECT_EQ(texts(), (Strings{"a", "b"}));
    EXPECT_EQ(diag_lines(), (Strings{"1:3: error: unmatched '}'"}));
}

TEST_F(LexerTest, Continuation_TokensKeepPhysicalLocation) {
    lex("V1 a 0\n+  PWL(0 0\n  + 1m 1)\n");
    ASSERT_EQ(lines_[0].parts.size(), 3u);
    EXPECT_EQ(texts(), (Strings{"V1", "a", "0", "PWL", "(", "0", "0", "1m", "1", ")"}));
    EXPECT_EQ(tokens_[3].loc.line, 2u);
    EXPECT_EQ(tokens_[3].loc.col, 4u);
    EXPECT_EQ(tokens_[7].loc.line, 3u);
    EXPECT_EQ(tokens_[7].loc.col, 5u);
    EXPECT_TRUE(tokens_[7].space_before);
    EXPECT_EQ(tokens_[7].first_part, 2u);
}

TEST_F(LexerTest, Continuation_PlusDirectlyFollowedByToken) {
    lex("a\n+b\n");
    EXPECT_EQ(texts(), (Strings{"a", "b"}));
    EXPECT_EQ(tokens_[1].loc.col, 2u);
    EXPECT_TRUE(tokens_[1].space_before);
}

TEST_F(LexerTest, Continuation_ExpressionMayCloseOnLaterLine) {
    lex(".param x = {a +\n+ b} y\n");
    ASSERT_EQ(tokens_.size(), 5u);
    EXPECT_EQ(tokens_[3].text, "a +  b");  // pieces joined by one space
    EXPECT_EQ(tokens_[3].first_part, 0u);
    EXPECT_EQ(tokens_[3].last_part, 1u);
    EXPECT_EQ(tokens_[3].loc.line, 1u);
    EXPECT_EQ(tokens_[3].loc.col, 13u);
    EXPECT_EQ(tokens_[4].text, "y");
    EXPECT_EQ(tokens_[4].loc.line, 2u);
    EXPECT_EQ(tokens_[4].loc.col, 6u);
    EXPECT_TRUE(tokens_[4].space_before);
}

TEST_F(LexerTest, Continuation_CommentInFirstLineDoesNotHideNext) {
    lex("a b ; note\n+ c\n");
    EXPECT_EQ(texts(), (Strings{"a", "b", "c"}));
}

TEST_F(LexerTest, Reader_SkipsCommentAndBlankLines) {
    read("* full comment\n   * indented comment\n\n   \t\n; semicolon line\n$ dollar line\nR1 a b 1\n");
    ASSERT_EQ(lines_.size(), 1u);
    EXPECT_EQ(lines_[0].parts[0].line, 7u);
    EXPECT_TRUE(diags_.entries().empty());
}

TEST_F(LexerTest, Reader_ContinuationAcrossCommentLines) {
    read("R1 a b\n* between\n\n+ 1k\nR2 c d 2\n");
    ASSERT_EQ(lines_.size(), 2u);
    ASSERT_EQ(lines_[0].parts.size(), 2u);
    EXPECT_EQ(lines_[0].parts[1].line, 4u);
    EXPECT_EQ(lines_[0].text(1), "+ 1k");
    EXPECT_EQ(lines_[0].parts[1].content, 1u);
    EXPECT_EQ(lines_[1].parts[0].line, 5u);
}

TEST_F(LexerTest, Reader_OrphanContinuationIsError) {
    read("  + a b\nR1 a b 1\n");
    ASSERT_EQ(lines_.size(), 1u);
    EXPECT_EQ(diag_lines(), (Strings{"1:3: error: continuation line '+' has no card to continue"}));
}

TEST_F(LexerTest, Reader_CrlfStripped) {
    read("R1 a b 1k\r\n+ tc=1\r\nR2 c d 2\r\n");
    ASSERT_EQ(lines_.size(), 2u);
    EXPECT_EQ(lines_[0].text(0), "R1 a b 1k");
    EXPECT_EQ(lines_[0].text(1), "+ tc=1");
    EXPECT_EQ(lines_[1].text(0), "R2 c d 2");
}

TEST_F(LexerTest, Reader_LastLineWithoutNewline) {
    read("R1 a b 1k\nR2 c d 2");
    ASSERT_EQ(lines_.size(), 2u);
    EXPECT_EQ(lines_[1].text(0), "R2 c d 2");
}

TEST_F(LexerTest, Reader_LongLineIsErrorAndUnusable) {
    read("R1 a b 1k\nR2 " + std::string(100, 'x') + "\n+ more\nR3 c d 3\n", 50);
    ASSERT_EQ(lines_.size(), 3u);
    EXPECT_FALSE(lines_[0].unusable);
    EXPECT_TRUE(lines_[1].unusable);
    EXPECT_FALSE(lines_[2].unusable);
    EXPECT_EQ(diag_lines(), (Strings{"2:1: error: line is 103 bytes long; the limit is 50"}));
}

TEST_F(LexerTest, Reader_NulByteIsErrorAndUnusable) {
    read(std::string("R1 a b 1k\nR2 c\0d 2\nR3 e f 3\n", 28));
    ASSERT_EQ(lines_.size(), 3u);
    EXPECT_TRUE(lines_[1].unusable);
    EXPECT_EQ(diag_lines(), (Strings{"2:5: error: unexpected NUL byte"}));
}

TEST_F(LexerTest, InvalidUtf8_BytesStayInWords) {
    lex("R\xff\xfe a\xc3 b 1\n");
    EXPECT_EQ(texts(), (Strings{"R\xff\xfe", "a\xc3", "b", "1"}));
}

}  // namespace
}  // namespace gravelsim::netlist
