#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_loc.hpp"
#include "gravelsim/diag/source_manager.hpp"

// The two lowest layers of netlist reading: LineReader turns a file into
// logical lines (a card plus its '+' continuation lines, comment and blank
// lines dropped) and Lexer turns one logical line into tokens. Both keep
// physical positions so every diagnostic points where the text really is.

namespace gravelsim::netlist {

// One physical line, held by position rather than by string_view: registering
// another file (an .include) may move the text the view would point into.
struct PhysicalLine {
    std::size_t offset = 0;     // of the line's first byte in the file text
    std::size_t length = 0;     // without "\n" or "\r\n"
    std::uint32_t line = 0;     // 1-based
    std::uint32_t content = 0;  // where tokens may start within the line: 0, or past the '+'
};

struct LogicalLine {
    std::uint32_t file = 0;
    std::string_view file_text;  // valid until the SourceManager registers another file
    std::vector<PhysicalLine> parts;
    // A part was too long or held a NUL byte; that was reported and the card
    // must be dropped whole (its tokens would be garbage).
    bool unusable = false;

    [[nodiscard]] std::string_view text(std::size_t part) const {
        return file_text.substr(parts[part].offset, parts[part].length);
    }
    [[nodiscard]] SourceLoc loc(std::size_t part, std::size_t offset, std::size_t length) const {
        return SourceLoc{file, parts[part].line, static_cast<std::uint32_t>(offset + 1),
                         static_cast<std::uint32_t>(length)};
    }
};

class LineReader {
public:
    LineReader(const SourceManager& sources, std::uint32_t file, std::size_t max_line_length);

    // Consumes the first physical line verbatim (the title of a top-level
    // netlist); false if the file is empty.
    bool read_first_line(PhysicalLine& out, bool& usable, Diagnostics& diags);

    // The next card; false at end of file. A '+' line with nothing before it
    // to continue is reported and skipped.
    bool next(LogicalLine& out, Diagnostics& diags);


private:
    enum class Kind : std::uint8_t { ignorable, continuation, card };
    struct Scanned {
        PhysicalLine line;
        Kind kind = Kind::ignorable;
        bool usable = true;
        std::size_t first_char = 0;  // offset of the first non-blank byte
    };

    bool scan(std::string_view text, Scanned& out, Diagnostics* diags);

    const SourceManager& sources_;
    std::uint32_t file_;
    std::size_t max_line_length_;
    std::size_t pos_ = 0;
    std::uint32_t line_ = 0;
    // The card line the previous next() read while looking for continuations.
    std::optional<Scanned> pending_;
};

enum class TokenKind : std::uint8_t { word, equals, lparen, rparen, comma, expression };

// Offsets are within a part of the LogicalLine. Only an expression may span
// parts (a '{' closed on a continuation line); then first_part != last_part.
struct Token {
    TokenKind kind = TokenKind::word;
    bool space_before = false;  // whitespace or the start of a physical line precedes it
    char open = 0;              // expression: '{' or '\''
    std::uint32_t first_part = 0;
    std::uint32_t last_part = 0;
    std::uint32_t begin = 0;    // first byte, delimiter included, in first_part
    std::uint32_t end = 0;      // one past the last byte, delimiter included, in last_part
    std::string_view text;      // expression: the raw text between the delimiters
    SourceLoc loc;              // of text's first byte; length = text length (at least 1)
};

class Lexer {
public:
    // Replaces `tokens` with those of `line`. Text of tokens from an earlier
    // call may dangle afterwards (expressions spanning lines are joined in
    // storage the lexer reuses). Returns false if an error was reported.
    bool lex(const LogicalLine& line, std::vector<Token>& tokens, Diagnostics& diags);
    // True if the last line lexed held only words (no '=', parentheses,
    // commas or expressions): nothing in such a card can be malformed.
    [[nodiscard]] bool only_words() const { return only_words_; }

private:
    bool lex_expression(const LogicalLine& line, std::size_t& part, std::size_t& pos, Token& token,
                        Diagnostics& diags);

    // Pieces of expressions that span physical lines, joined with one space.
    // A deque so that earlier strings (and views into them) never move.
    std::deque<std::string> joined_;
    bool only_words_ = true;
};

[[nodiscard]] inline bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

}  // namespace gravelsim::netlist
