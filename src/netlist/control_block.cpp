// ngspice's .control blocks. gravelsim has no interpreter, but a deck whose
// only analysis is a command of its .control block (`tran 1u 1m`, then
// `plot v(out)`) is common in course material: such commands are read as the
// dot cards they stand for (`.tran 1u 1m`, `.print tran v(out)`), used only
// when the netlist has no analysis card of its own, and every command that
// is not used is warned about where it stands.
#include <algorithm>

#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"
#include "parser_impl.hpp"

namespace gravelsim::netlist::detail {

namespace {

// The analysis commands of the interpreter that have a dot card.
bool is_control_analysis(std::string_view word) {
    return word == "tran" || word == "ac" || word == "op" || word == "dc";
}

// The first word of a control line and where it is.
struct Command {
    std::string word;  // lower-case
    SourceLoc loc;
};

Command first_word(const LogicalLine& line) {
    std::string_view text = line.text(0);
    std::size_t begin = line.parts[0].content;
    while (begin < text.size() && is_blank(text[begin])) ++begin;
    std::size_t end = begin;
    while (end < text.size() && !is_blank(text[end]) && text[end] != ';') ++end;
    return Command{to_lower(text.substr(begin, end - begin)), line.loc(0, begin, std::max<std::size_t>(end - begin, 1))};
}

}  // namespace

bool is_analysis_command(std::string_view command) {
    return command == "tran" || command == "ac" || command == "op" || command == "dc" || command == "psd" ||
           command == "modes";
}

void Parser::control_block(FileContext& ctx, const Token& first) {
    Lexer lexer;
    LogicalLine line;
    std::vector<Token> tokens;
    std::string last_analysis;  // the analysis a print or plot refers to
    while (ctx.reader.next(line, *diags_)) {
        if (line.unusable) continue;
        const Command command = first_word(line);
        if (command.word == ".endc") return;
        const bool analysis = is_control_analysis(command.word);
        const bool print = command.word == "print" || command.word == "plot";
        if (!analysis && !print) {
            // `run` runs the dot cards' analyses, which gravelsim runs anyway.
            if (command.word == "run") last_analysis = "run";
            else diags_->warning(command.loc, fmt::format("'{}' in a .control block is not run by gravelsim; ignored",
                                                          command.word));
            continue;
        }
        // A command gravelsim cannot read is one it ignores: ngspice's
        // interpreter has its own syntax, which is no error of the netlist.
        Diagnostics scratch;
        std::vector<Item> items;
        if (lexer.lex(line, tokens, scratch)) {
            ItemGrouper grouper(scratch);
            grouper.reset(line, tokens);
            grouper.group(1, RhsRule::adjacent, items);
        }
        if (scratch.has_errors()) {
            diags_->warning(command.loc, fmt::format("this '{}' command of a .control block cannot be read as a "
                                                     "netlist card; ignored",
                                                     command.word));
            continue;
        }
        if (analysis) {
            last_analysis = command.word;
            control_cards_.push_back(DotCard{command.word, command.loc, std::move(items)});
            continue;
        }
        if (last_analysis != "tran" && last_analysis != "ac" && last_analysis != "run") {
            diags_->warning(command.loc, fmt::format("'{}' in a .control block after no tran, ac or run command: "
                                                     "gravelsim prints only transient and ac vectors; ignored",
                                                     command.word));
            continue;
        }
        // The vectors: probes such as v(out) and i(v1), or `all`; plot's
        // options (xlimit, title, ...) have no meaning here.
        DotCard card{"print", command.loc, {}};
        Item& kind = card.items.emplace_back();
        kind.loc = command.loc;
        kind.value = Value{last_analysis == "run" ? std::string() : last_analysis, command.loc, false};
        std::vector<std::string> ignored;
        SourceLoc ignored_loc;
        for (Item& item : items) {
            const bool all = item.kind == Item::Kind::value && !item.value.braced && iequals(item.value.text, "all");
            if (item.kind == Item::Kind::call || all) {
                card.items.push_back(std::move(item));
                continue;
            }
            if (ignored.empty()) ignored_loc = item.loc;
            ignored.push_back(item.kind == Item::Kind::value ? item.value.text : item.name);
        }
        if (!ignored.empty()) {
            // Joined by hand: fmt::join's range formatting needs libfmt, and
            // the FMU runtime links fmt header-only.
            std::string words;
            for (const auto& word : ignored) words += (words.empty() ? "" : " ") + word;
            diags_->warning(ignored_loc, fmt::format("'{}' of this '{}' command {} not a vector gravelsim prints; "
                                                     "ignored",
                                                     words, command.word, ignored.size() == 1 ? "is" : "are"));
        }
        if (card.items.size() > 1) control_cards_.push_back(std::move(card));
    }
    diags_->error(first.loc, "'.control' is never closed by '.endc'");
}

void Parser::finish_control_blocks() {
    for (const DotCard& card : control_cards_) {
        if (card.command != "print" && saw_analysis_card_)
            diags_->warning(card.loc, fmt::format("'{}' in a .control block is not run: the netlist's own analysis "
                                                  "cards are (ngspice would run both)",
                                                  card.command));
        if (card.command == "print" && saw_print_card_)
            diags_->warning(card.loc, "the vectors of this .control command are not written: the netlist's own "
                                      ".print cards say what is");
    }
    if (!building()) return;
    // A `run` runs the netlist's analyses: its prints are the transient's
    // when there is one, else the ac's.
    std::string run_analysis;
    for (const Statement& statement : netlist_.top.statements) {
        const auto* dot = std::get_if<DotCard>(&statement);
        if (dot == nullptr) continue;
        if (dot->command == "tran") run_analysis = "tran";
        else if (dot->command == "ac" && run_analysis.empty()) run_analysis = "ac";
    }
    for (DotCard& card : control_cards_) {
        const bool print = card.command == "print";
        if (!print && saw_analysis_card_) continue;
        // The netlist's own .print cards say what to print.
        if (print && saw_print_card_) continue;
        if (print && card.items[0].value.text.empty()) {
            if (run_analysis.empty()) continue;
            card.items[0].value.text = run_analysis;
        }
        netlist_.top.statements.emplace_back(std::move(card));
    }
}

}  // namespace gravelsim::netlist::detail
