#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/netlist/ast.hpp"
#include "gravelsim/netlist/lexer.hpp"

namespace gravelsim::netlist::detail {

// How far the right-hand side of an unbraced `name=value` reaches.
enum class RhsRule {
    // One value: the token after '=' plus whatever is glued to it without
    // whitespace (`tc=-1`, `V=v(c)*2`).
    adjacent,
    // Everything up to the next `name=` at paren depth 0 (.param, .func,
    // subckt params, X instance lines): `.param c = a * 2 + 1 d = 3`.
    param,
    // A B source: adjacent, but its expression keys V and I reach as param
    // does, since ngspice reads `V = ( v(a) > v(b) ) ? 1 : 0` unbraced.
    behavioural,
};

// What a '(' with no name before it may be on this card.
enum class BareParens {
    refused,
    // An element card: PSpice's parenthesised node list, `E1 (out 0) (in 0) 2`,
    // read as its node names, as ngspice 39 reads it.
    node_list,
};

// Groups the tokens of one card into Items. reset() checks the parentheses of
// the whole card up front, so grouping never has to. One grouper serves every
// card of a file, reusing its scratch memory.
class ItemGrouper {
public:
    static constexpr std::size_t npos = static_cast<std::size_t>(-1);

    explicit ItemGrouper(Diagnostics& diags) : diags_(diags) {}
    // Both must outlive the use of the grouper for this card.
    void reset(const LogicalLine& line, std::span<const Token> tokens);

    // Appends the items of tokens [from, size()) to `out`.
    void group(std::size_t from, RhsRule rule, std::vector<Item>& out, BareParens parens = BareParens::refused);

    [[nodiscard]] std::size_t size() const { return tokens_.size(); }
    [[nodiscard]] const Token& token(std::size_t i) const { return tokens_[i]; }
    // Index of the ')' closing the '(' at i; npos if unbalanced (already reported).
    [[nodiscard]] std::size_t match(std::size_t i) const { return match_[i]; }

    // ngspice's `TABLE {expr} [=] (x1, y1) (x2, y2) ...` of E and G, from the
    // TABLE word at `table` to the end of the card: one call item named as
    // written, whose arguments are the expression and then x1, y1, x2, ...
    // Malformed points are reported; false if anything was.
    bool group_table(std::size_t table, std::vector<Item>& out);

    // True if tokens at i read `name =` or `name(...) =`.
    [[nodiscard]] bool starts_assignment(std::size_t i) const { return assignment_equals(i) != npos; }

    [[nodiscard]] Value value_of(std::size_t i) const;
    // Source text of tokens [first, last], delimiters and inner spacing kept;
    // physical lines are joined with one space.
    [[nodiscard]] std::string raw_text(std::size_t first, std::size_t last) const;
    // From the first byte of token `first` (its delimiter, for an expression);
    // the length covers up to `last` when both are on one physical line.
    [[nodiscard]] SourceLoc span_loc(std::size_t first, std::size_t last) const;

private:
    void match_parens();
    // Index of the '=' of an assignment starting at i, or npos.
    [[nodiscard]] std::size_t assignment_equals(std::size_t i) const;
    [[nodiscard]] bool ends_param_rhs(std::size_t i) const;
    [[nodiscard]] bool is_double_equals(std::size_t i) const;
    std::size_t parse_rhs(std::size_t equals, RhsRule rule, Item& item);
    // One call argument or adjacent run starting at i; returns the index past it.
    [[nodiscard]] std::size_t unit_end(std::size_t i) const;
    void collect_args(std::size_t open, Item& item) const;
    // The '(' at `open` closes on plain words only (a node list).
    [[nodiscard]] bool holds_only_words(std::size_t open) const;
    [[nodiscard]] Value joined_value(std::size_t first, std::size_t end) const;

    Diagnostics& diags_;
    const LogicalLine* line_ = nullptr;
    std::span<const Token> tokens_;
    std::vector<std::size_t> match_;
    std::vector<std::size_t> open_;  // scratch stack for match_parens
};

}  // namespace gravelsim::netlist::detail
