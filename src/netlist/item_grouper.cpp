#include "item_grouper.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"

namespace gravelsim::netlist::detail {

namespace {

bool is_name_like(std::string_view word) {
    auto alpha = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
    if (word.empty() || !alpha(word.front())) return false;
    return std::all_of(word.begin(), word.end(), [&](char c) {
        return alpha(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '.';
    });
}

bool is_value_start(const Token& t) { return t.kind == TokenKind::word || t.kind == TokenKind::expression; }

}  // namespace

void ItemGrouper::reset(const LogicalLine& line, std::span<const Token> tokens) {
    line_ = &line;
    tokens_ = tokens;
    match_parens();
}

void ItemGrouper::match_parens() {
    match_.assign(tokens_.size(), npos);
    open_.clear();
    for (std::size_t i = 0; i < tokens_.size(); ++i) {
        if (tokens_[i].kind == TokenKind::lparen) {
            open_.push_back(i);
        } else if (tokens_[i].kind == TokenKind::rparen) {
            if (open_.empty()) {
                diags_.error(tokens_[i].loc, "unmatched ')'");
                continue;
            }
            match_[open_.back()] = i;
            match_[i] = open_.back();
            open_.pop_back();
        }
    }
    // Only the outermost: the inner ones are unclosed because it is.
    if (!open_.empty()) diags_.error(tokens_[open_.front()].loc, "'(' is never closed");
}

bool ItemGrouper::is_double_equals(std::size_t i) const {
    return i + 1 < tokens_.size() && tokens_[i + 1].kind == TokenKind::equals && !tokens_[i + 1].space_before;
}

std::size_t ItemGrouper::assignment_equals(std::size_t i) const {
    const std::size_t n = tokens_.size();
    if (i >= n || tokens_[i].kind != TokenKind::word) return npos;
    std::size_t j = i + 1;
    if (j < n && tokens_[j].kind == TokenKind::lparen) {
        if (match_[j] == npos) return npos;
        j = match_[j] + 1;
    }
    if (j < n && tokens_[j].kind == TokenKind::equals && !is_double_equals(j)) return j;
    return npos;
}

// `a == b` and `x <= 1` stay inside a right-hand side: the key must look like
// a name and its '=' must not be half of '=='.
bool ItemGrouper::ends_param_rhs(std::size_t i) const {
    return tokens_[i].kind == TokenKind::word && is_name_like(tokens_[i].text) && starts_assignment(i);
}

std::size_t ItemGrouper::unit_end(std::size_t i) const {
    if (tokens_[i].kind == TokenKind::lparen && match_[i] != npos) return match_[i] + 1;
    return i + 1;
}

Value ItemGrouper::value_of(std::size_t i) const {
    const Token& t = tokens_[i];
    if (is_value_start(t)) return Value{std::string(t.text), t.loc, t.kind == TokenKind::expression};
    return Value{raw_text(i, i), span_loc(i, i), false};
}

Value ItemGrouper::joined_value(std::size_t first, std::size_t end) const {
    if (end == first + 1 && is_value_start(tokens_[first])) return value_of(first);
    return Value{raw_text(first, end - 1), span_loc(first, end - 1), false};
}

std::string ItemGrouper::raw_text(std::size_t first, std::size_t last) const {
    std::string out;
    for (std::size_t k = first; k <= last; ++k) {
        const Token& t = tokens_[k];
        if (k > first) {
            const Token& prev = tokens_[k - 1];
            // Between two tokens of one physical line there is only whitespace.
            if (prev.last_part == t.first_part) {
                out.append(line_->text(t.first_part).substr(prev.end, t.begin - prev.end));
            } else {
                out.push_back(' ');
            }
        }
        if (t.first_part == t.last_part) {
            out.append(line_->text(t.first_part).substr(t.begin, t.end - t.begin));
        } else {
            out.push_back(t.open);
            out.append(t.text);
            out.push_back(t.open == '{' ? '}' : '\'');
        }
    }
    return out;
}

SourceLoc ItemGrouper::span_loc(std::size_t first, std::size_t last) const {
    const Token& a = tokens_[first];
    const Token& b = tokens_[last];
    std::size_t length = a.first_part == b.last_part ? b.end - a.begin
                         : a.first_part == a.last_part ? a.end - a.begin
                                                       : line_->text(a.first_part).size() - a.begin;
    return line_->loc(a.first_part, a.begin, length);
}

void ItemGrouper::collect_args(std::size_t open, Item& item) const {
    const std::size_t close = match_[open];
    item.args.reserve(close - open - 1);
    std::size_t k = open + 1;
    while (k < close) {
        if (tokens_[k].kind == TokenKind::comma) {
            ++k;
            continue;
        }
        // An argument is whatever is glued together (`-1`, `g(1)`), and
        // `IS = 1e-14` inside a model's list stays one argument.
        std::size_t start = k;
        k = unit_end(k);
        while (k < close && tokens_[k].kind != TokenKind::comma &&
               (!tokens_[k].space_before || tokens_[k].kind == TokenKind::equals ||
                tokens_[k - 1].kind == TokenKind::equals)) {
            k = unit_end(k);
        }
        item.args.push_back(joined_value(start, k));
    }
}

bool ItemGrouper::holds_only_words(std::size_t open) const {
    for (std::size_t k = open + 1; k < match_[open]; ++k)
        if (tokens_[k].kind != TokenKind::word) return false;
    return match_[open] > open + 1;
}

bool ItemGrouper::group_table(std::size_t table, std::vector<Item>& out) {
    const std::size_t n = tokens_.size();
    const Token& keyword = tokens_[table];
    std::size_t i = table + 1;
    if (i >= n || tokens_[i].kind != TokenKind::expression) {
        diags_.error(i < n ? tokens_[i].loc : keyword.loc,
                     "TABLE needs its controlling expression in braces next: TABLE {v(in)} = (x1, y1) (x2, y2) ...");
        return false;
    }
    Item item;
    item.kind = Item::Kind::call;
    item.name = std::string(keyword.text);
    item.name_loc = keyword.loc;
    item.args.push_back(value_of(i));
    ++i;
    if (i < n && tokens_[i].kind == TokenKind::equals) ++i;
    bool ok = true;
    for (; i < n; i = match_[i] == npos ? n : match_[i] + 1) {
        if (tokens_[i].kind != TokenKind::lparen) {
            diags_.error(tokens_[i].loc, "a TABLE point is a pair in parentheses, (x, y), as ngspice 39 reads them");
            ok = false;
            break;
        }
        if (match_[i] == npos) return false;  // reported by match_parens
        Item point;
        collect_args(i, point);
        if (point.args.size() != 2) {
            diags_.error(span_loc(i, match_[i]), fmt::format("a TABLE point is a pair (x, y); this one holds {} "
                                                             "value{}",
                                                             point.args.size(), point.args.size() == 1 ? "" : "s"));
            ok = false;
            continue;
        }
        for (Value& v : point.args) item.args.push_back(std::move(v));
    }
    item.loc = span_loc(table, n - 1);
    out.push_back(std::move(item));
    return ok;
}

std::size_t ItemGrouper::parse_rhs(std::size_t equals, RhsRule rule, Item& item) {
    const std::size_t n = tokens_.size();
    if (rule == RhsRule::behavioural)
        rule = iequals(item.name, "v") || iequals(item.name, "i") ? RhsRule::param : RhsRule::adjacent;
    const std::size_t first = equals + 1;
    std::size_t end = first;
    if (rule == RhsRule::adjacent) {
        auto can_start = [&](std::size_t k) {
            return is_value_start(tokens_[k]) || (tokens_[k].kind == TokenKind::lparen && match_[k] != npos);
        };
        if (first < n && can_start(first)) {
            end = unit_end(first);
            while (end < n && !tokens_[end].space_before && can_start(end)) end = unit_end(end);
        }
    } else {
        while (end < n && tokens_[end].kind != TokenKind::comma && !ends_param_rhs(end)) {
            if (tokens_[end].kind == TokenKind::lparen && match_[end] == npos) {
                end = n;  // reported already; the rest of the card is this value
                break;
            }
            end = unit_end(end);
        }
    }
    if (end == first) {
        diags_.error(tokens_[equals].loc, fmt::format("missing value after '=' for '{}'", item.name));
        return first;
    }
    item.value = joined_value(first, end);
    return end;
}

void ItemGrouper::group(std::size_t from, RhsRule rule, std::vector<Item>& out, BareParens parens) {
    const std::size_t n = tokens_.size();
    out.reserve(out.size() + std::min<std::size_t>(n - std::min(from, n), 8));
    std::size_t i = from;
    while (i < n) {
        const Token& t = tokens_[i];
        switch (t.kind) {
            case TokenKind::comma:
            case TokenKind::rparen:  // an unmatched one, reported by match_parens
                ++i;
                continue;
            case TokenKind::equals:
                diags_.error(t.loc, "expected a name before '='");
                ++i;
                continue;
            case TokenKind::lparen:
                if (match_[i] == npos) return;
                if (parens == BareParens::node_list && holds_only_words(i)) {
                    for (std::size_t k = i + 1; k < match_[i]; ++k) {
                        Item& node = out.emplace_back();
                        node.loc = tokens_[k].loc;
                        node.value = value_of(k);
                    }
                } else if (parens == BareParens::node_list) {
                    diags_.error(t.loc, "unexpected '(' without a name before it: a parenthesised node list "
                                        "(PSpice's `(a b)`, which ngspice reads as the nodes a b) holds node names "
                                        "only, separated by spaces");
                } else {
                    diags_.error(t.loc, "unexpected '(' without a name before it");
                }
                i = match_[i] + 1;
                continue;
            case TokenKind::expression: {
                Item& item = out.emplace_back();
                item.loc = span_loc(i, i);
                item.value = value_of(i);
                ++i;
                continue;
            }
            case TokenKind::word:
                break;
        }
        const std::size_t start = i;
        Item item;
        item.loc = t.loc;
        if (std::size_t equals = assignment_equals(i); equals != npos) {
            item.kind = Item::Kind::assignment;
            item.name = std::string(t.text);
            item.name_loc = t.loc;
            if (equals != i + 1) {
                item.key_is_call = true;
                collect_args(i + 1, item);
            }
            i = parse_rhs(equals, rule, item);
        } else if (i + 1 < n && tokens_[i + 1].kind == TokenKind::lparen) {
            if (match_[i + 1] == npos) return;
            item.kind = Item::Kind::call;
            item.name = std::string(t.text);
            item.name_loc = t.loc;
            collect_args(i + 1, item);
            i = match_[i + 1] + 1;
        } else {
            item.value = value_of(i);
            ++i;
        }
        item.loc = span_loc(start, i - 1);
        out.push_back(std::move(item));
    }
}

}  // namespace gravelsim::netlist::detail
