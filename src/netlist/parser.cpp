#include "gravelsim/netlist/parser.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"
#include "parser_impl.hpp"
#include "expression_check.hpp"
#include "source_file.hpp"

namespace gravelsim::netlist {

namespace detail {

void Parser::parse_top(std::uint32_t file) {
    pass_ = Pass::validate;
    diags_ = &reported_;
    run_pass(file);
    if (reported_.has_errors()) return;

    Diagnostics repeated;
    pass_ = Pass::build;
    diags_ = &repeated;
    run_pass(file);
    diags_ = &reported_;
    // Both passes read the same texts by the same rules, so this pass cannot
    // find an error the first one missed; if it ever does, it is not lost.
    if (repeated.has_errors()) {
        for (const Diagnostic& d : repeated.entries()) {
            if (d.severity == Severity::error) reported_.error(d.loc, d.message);
            else if (d.severity == Severity::note) reported_.note(d.loc, d.message);
        }
    }
}

void Parser::run_pass(std::uint32_t file) {
    control_cards_.clear();
    saw_analysis_card_ = saw_print_card_ = false;
    includes_.push_back({file_identity(sources_.path(file)), sources_.path(file), std::nullopt});
    parse_body(file, true, std::nullopt);
    includes_.pop_back();
    finish_control_blocks();
}

std::vector<Item>& Parser::card_items(std::vector<Item>& kept) {
    if (building()) return kept;
    scratch_items_.clear();
    return scratch_items_;
}

void Parser::finish_items(std::vector<Item>& items) {
    // Building: the first pass has checked these already.
    if (!building()) check_expression_syntax(items, *diags_);
}

void Parser::parse_body(std::uint32_t file, bool top, std::optional<std::string> wanted_section, SourceLoc wanted_loc) {
    LineReader reader(sources_, file, limits_.max_line_length);
    ItemGrouper grouper(*diags_);
    FileContext ctx{file, top, open_.size(), reader, grouper, std::move(wanted_section), std::nullopt, {}, wanted_loc, false};

    if (top) {
        // The first line is the title whatever it says, as in every SPICE.
        PhysicalLine first;
        bool usable = false;
        netlist_.title_loc = SourceLoc{file, 1, 1, 1};
        if (!reader.read_first_line(first, usable, *diags_)) return;
        if (usable) {
            netlist_.title = sources_.text(file).substr(first.offset, first.length);
            netlist_.title_loc.length = static_cast<std::uint32_t>(std::max<std::size_t>(first.length, 1));
        }
    }

    Lexer lexer;
    LogicalLine line;
    std::vector<Token> tokens;
    while (reader.next(line, *diags_)) {
        if (diags_->saturated()) break;
        if (line.unusable) continue;
        bool lexed_ok = lexer.lex(line, tokens, *diags_);
        if (tokens.empty()) continue;  // an unterminated expression swallowed it all
        if (library_section_line(ctx, tokens)) continue;
        if (!reads_line(ctx)) continue;
        // Most of a large netlist is element cards of plain words; grouping
        // them could not report anything, so the first pass skips the work.
        if (!building() && lexed_ok && lexer.only_words() && tokens.front().text.front() != '.') continue;
        grouper.reset(line, tokens);
        if (card(ctx, tokens, lexed_ok) == Flow::stop) break;
    }
    if (ctx.section) diags_->error(ctx.section_loc, fmt::format("library section '{}' is never closed by '.endl'", *ctx.section));
    if (ctx.wanted_section && !ctx.section_found)
        diags_->error(ctx.wanted_loc, fmt::format("no library section '{}' in {}", *ctx.wanted_section, sources_.path(file)));
    report_unclosed(ctx.subckt_base);
}

bool Parser::library_section_line(FileContext& ctx, std::span<const Token> tokens) {
    const Token& first = tokens.front();
    if (first.kind != TokenKind::word) return false;
    if (iequals(first.text, ".endl")) {
        if (!ctx.section) diags_->error(first.loc, "'.endl' without a library section ('.lib NAME') to close");
        ctx.section.reset();
        return true;
    }
    // `.lib NAME` (one word) opens a section; `.lib FILE NAME` includes one.
    if (!iequals(first.text, ".lib") || tokens.size() != 2 || tokens[1].kind != TokenKind::word) return false;
    if (ctx.section) {
        diags_->error(first.loc, fmt::format("library section '{}' opens inside section '{}' (close it with '.endl' first)",
                                             tokens[1].text, *ctx.section));
        return true;
    }
    ctx.section = to_lower(tokens[1].text);
    ctx.section_loc = first.loc;
    if (ctx.section == ctx.wanted_section) ctx.section_found = true;
    return true;
}

Parser::Flow Parser::card(FileContext& ctx, std::span<const Token> tokens, bool lexed_ok) {
    const Token& first = tokens.front();
    if (first.kind != TokenKind::word) {
        diags_->error(ctx.grouper.span_loc(0, 0), "expected an element name or a dot command at the start of the card");
        return Flow::next;
    }
    if (first.text.front() == '.') return dot_card(ctx, first, lexed_ok);
    // A half-lexed card would only earn follow-on errors ("missing value").
    if (lexed_ok) element_card(ctx, first);
    return Flow::next;
}

void Parser::element_card(FileContext& ctx, const Token& first) {
    // ngspice's `E1 n+ n- TABLE {expr} = (x1, y1) ...` is not an item list:
    // its points are grouped as one TABLE item after the two nodes.
    const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(first.text.front())));
    const ItemGrouper& g = ctx.grouper;
    const bool table = (letter == 'E' || letter == 'G') && g.size() > 3 && g.token(1).kind == TokenKind::word &&
                       g.token(2).kind == TokenKind::word && g.token(3).kind == TokenKind::word &&
                       iequals(g.token(3).text, "table");
    ElementCard card;
    // Instance parameters of a subcircuit are .param-style: `X1 a b amp gain = 2 * g0`.
    bool instance = letter == 'X';
    // `body` is gravelsim's rigid body, not a B source.
    bool behavioural = letter == 'B' && !iequals(first.text, "body");
    std::vector<Item>& items = card_items(card.items);
    if (table) {
        for (std::size_t node = 1; node < 3; ++node) {
            Item& item = items.emplace_back();
            item.loc = g.token(node).loc;
            item.value = g.value_of(node);
        }
        ctx.grouper.group_table(3, items);
    } else {
        ctx.grouper.group(1, instance ? RhsRule::param : behavioural ? RhsRule::behavioural : RhsRule::adjacent, items,
                          BareParens::node_list);
    }
    finish_items(items);
    if (!building()) return;
    card.name = std::string(first.text);
    card.loc = first.loc;
    if (instance) {
        // ngspice accepts an optional `params:` before them, as on .subckt.
        std::erase_if(card.items, [](const Item& item) {
            return item.kind == Item::Kind::value && !item.value.braced && iequals(item.value.text, "params:");
        });
    }
    scope().statements.emplace_back(std::move(card));
}

Parser::Flow Parser::dot_card(FileContext& ctx, const Token& first, bool lexed_ok) {
    const std::string command = to_lower(first.text.substr(1));
    if (command.empty()) {
        diags_->error(first.loc, "expected a command name after '.'");
        return Flow::next;
    }
    if (command == "subckt") {
        open_subckt(ctx, lexed_ok);
    } else if (command == "ends") {
        close_subckt(ctx);
    } else if (command == "control") {
        control_block(ctx, first);
    } else if (command == "endc") {
        diags_->error(first.loc, "'.endc' without a matching '.control'");
    } else if (command == "end") {
        if (ctx.top) {
            netlist_.saw_end = true;
        } else {
            diags_->warning(first.loc, "'.end' in an included file ends only that file");
        }
        return Flow::stop;
    } else if (!lexed_ok) {
        // Dropped like a broken element card. The block structure above is
        // still followed, so one typo does not unbalance the whole file.
    } else if (command == "include" || command == "inc") {
        include(ctx);
    } else if (command == "lib") {
        include(ctx, true);
    } else {
        if (is_analysis_command(command)) saw_analysis_card_ = true;
        if (command == "print") saw_print_card_ = true;
        DotCard card;
        bool param_like = command == "param" || command == "func";
        std::vector<Item>& items = card_items(card.items);
        ctx.grouper.group(1, param_like ? RhsRule::param : RhsRule::adjacent, items);
        // Cards gravelsim only warns about keep no items: their contents (Xyce's
        // nested-brace expressions on .four) are never read, so never checked.
        if (is_unread_card(command)) items.clear();
        // A .print of another analysis is only warned about: its columns too.
        const bool other_print = command == "print" && !items.empty() && items[0].kind == Item::Kind::value &&
                                 !iequals(items[0].value.text, "tran") && !iequals(items[0].value.text, "ac") &&
                                 !iequals(items[0].value.text, "psd") && !iequals(items[0].value.text, "dc");
        if (other_print) items.resize(1);
        finish_items(items);
        if (!building()) return Flow::next;
        card.loc = first.loc;
        card.command = command;
        scope().statements.emplace_back(std::move(card));
    }
    return Flow::next;
}

}  // namespace detail

Netlist parse_text(const std::string& path_label, std::string text, SourceManager& sources, Diagnostics& diags,
                   const ParseLimits& limits) {
    Netlist netlist;
    std::uint32_t file = sources.add(path_label, std::move(text));
    detail::Parser(sources, diags, limits, netlist).parse_top(file);
    return netlist;
}

Netlist parse_file(const std::filesystem::path& path, SourceManager& sources, Diagnostics& diags,
                   const ParseLimits& limits) {
    std::string text;
    if (std::error_code ec = detail::read_whole_file(path, text)) {
        diags.error(SourceLoc{}, fmt::format("cannot open '{}': {}", path.string(), ec.message()));
        return {};
    }
    return parse_text(path.string(), std::move(text), sources, diags, limits);
}

bool is_unread_card(std::string_view command) {
    for (const char* c : {"save", "plot", "width", "probe", "global", "csparam", "title", "four", "disto", "noise",
                          "sens", "pz", "tf"})
        if (command == c) return true;
    return false;
}

}  // namespace gravelsim::netlist
