#include "gravelsim/netlist/lexer.hpp"

#include <algorithm>
#include <array>
#include <string_view>

namespace gravelsim::netlist {

namespace {

// Bytes that end a word, as a table: the lexer asks for every byte of the
// text, and a 100 MiB netlist must be refused within a second or two.
constexpr std::array<bool, 256> kEndsWord = [] {
    std::array<bool, 256> table{};
    for (char c : std::string_view("=(),{}';")) table[static_cast<unsigned char>(c)] = true;
    for (char c : std::string_view(" \t\r\f\v")) table[static_cast<unsigned char>(c)] = true;
    return table;
}();

bool ends_word(char c) { return kEndsWord[static_cast<unsigned char>(c)]; }

std::uint32_t at_least_one(std::size_t n) { return static_cast<std::uint32_t>(std::max<std::size_t>(n, 1)); }

}  // namespace

// Scans an expression opening at line part `part`, offset `pos`, which may be
// closed on a later continuation line (ngspice joins the lines first, so
// `{a +` / `+ b}` is one expression). On return part/pos are past the close.
bool Lexer::lex_expression(const LogicalLine& line, std::size_t& part, std::size_t& pos, Token& token,
                           Diagnostics& diags) {
    const char open = line.text(part)[pos];
    const char close = open == '{' ? '}' : '\'';
    const std::size_t open_part = part;
    const std::size_t open_pos = pos;
    int depth = 1;
    std::string* joined = nullptr;
    std::size_t piece = pos + 1;
    std::size_t k = pos + 1;
    for (;;) {
        std::string_view s = line.text(part);
        for (; k < s.size(); ++k) {
            char c = s[k];
            if (c == close) {
                if (--depth == 0) break;
            } else if (c == open && open == '{') {
                ++depth;
            }
        }
        if (k < s.size()) {
            if (joined) {
                joined->append(s.substr(piece, k - piece));
                token.text = *joined;
            } else {
                token.text = s.substr(piece, k - piece);
            }
            break;
        }
        if (part + 1 == line.parts.size()) {
            diags.error(line.loc(open_part, open_pos, 1),
                        open == '{' ? "unterminated expression: '{' has no matching '}'"
                                    : "unterminated expression: opening quote ' has no closing quote");
            return false;
        }
        if (!joined) joined = &joined_.emplace_back();
        joined->append(s.substr(piece));
        joined->push_back(' ');
        ++part;
        piece = k = line.parts[part].content;
    }
    token.kind = TokenKind::expression;
    token.open = open;
    token.first_part = static_cast<std::uint32_t>(open_part);
    token.last_part = static_cast<std::uint32_t>(part);
    token.begin = static_cast<std::uint32_t>(open_pos);
    token.end = static_cast<std::uint32_t>(k + 1);
    std::size_t first_piece = open_part == part ? token.text.size() : line.text(open_part).size() - open_pos - 1;
    token.loc = line.loc(open_part, open_pos + 1, at_least_one(first_piece));
    pos = k + 1;
    return true;
}

bool Lexer::lex(const LogicalLine& line, std::vector<Token>& tokens, Diagnostics& diags) {
    tokens.clear();
    joined_.clear();
    only_words_ = true;
    bool ok = true;
    for (std::size_t part = 0; part < line.parts.size(); ++part) {
        std::size_t pos = line.parts[part].content;
        bool space = true;
        std::string_view s = line.text(part);
        while (pos < s.size()) {
            char c = s[pos];
            if (is_blank(c)) {
                space = true;
                ++pos;
                continue;
            }
            // ngspice: ';' always starts a comment, '$' only after whitespace
            // (so `a$b` is one word).
            if (c == ';' || (c == '$' && space)) break;

            Token token;
            token.space_before = space;
            token.first_part = token.last_part = static_cast<std::uint32_t>(part);
            token.begin = static_cast<std::uint32_t>(pos);
            space = false;
            if (!ends_word(c)) {
                std::size_t end = pos + 1;
                while (end < s.size() && !ends_word(s[end])) ++end;
                token.text = s.substr(pos, end - pos);
                token.end = static_cast<std::uint32_t>(end);
                token.loc = line.loc(part, pos, end - pos);
                pos = end;
                tokens.push_back(token);
                continue;
            }
            only_words_ = false;
            switch (c) {
                case '=': token.kind = TokenKind::equals; break;
                case '(': token.kind = TokenKind::lparen; break;
                case ')': token.kind = TokenKind::rparen; break;
                case ',': token.kind = TokenKind::comma; break;
                case '}':
                    diags.error(line.loc(part, pos, 1), "unmatched '}'");
                    ok = false;
                    ++pos;
                    continue;
                case '{':
                case '\'':
                    if (!lex_expression(line, part, pos, token, diags)) return false;
                    tokens.push_back(token);
                    // An expression may end on a later line part.
                    s = line.text(part);
                    continue;
                default:  // a blank or ';', handled above
                    break;
            }
            token.text = s.substr(pos, 1);
            token.end = static_cast<std::uint32_t>(pos + 1);
            token.loc = line.loc(part, pos, 1);
            ++pos;
            tokens.push_back(token);
        }
    }
    return ok;
}

}  // namespace gravelsim::netlist
