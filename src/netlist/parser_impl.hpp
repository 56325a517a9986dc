#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/netlist/lexer.hpp"
#include "gravelsim/netlist/parser.hpp"
#include "item_grouper.hpp"

namespace gravelsim::netlist::detail {

// A dot card's command (lower-case, no dot) that runs an analysis.
[[nodiscard]] bool is_analysis_command(std::string_view command);

// Reads one netlist and the files it includes into a Netlist. Files are read
// line by line in a loop; only .include recurses, bounded by the limits.
class Parser {
public:
    Parser(SourceManager& sources, Diagnostics& diags, const ParseLimits& limits, Netlist& netlist)
        : sources_(sources), reported_(diags), diags_(&diags), limits_(limits), netlist_(netlist) {}

    // Two passes over the text. The first checks everything (cards, block
    // structure, includes, the syntax of every {expression}) and keeps nothing
    // but the diagnostics, so a broken file of any size costs one scan and no
    // tree. Only a text without errors is read again to build the tree.
    void parse_top(std::uint32_t file);

private:
    enum class Flow { next, stop };
    enum class Pass { validate, build };

    // What parsing one file needs besides the Parser itself.
    struct FileContext {
        std::uint32_t file;
        bool top;
        std::size_t subckt_base;  // open_ entries below this belong to including files
        LineReader& reader;
        ItemGrouper& grouper;
        // Read through `.lib FILE SECTION`: only that section's lines count.
        std::optional<std::string> wanted_section;
        // The library section (`.lib NAME` ... `.endl`) the reader is inside, if any.
        std::optional<std::string> section;
        SourceLoc section_loc;
        SourceLoc wanted_loc;        // where the .lib card names the wanted section
        bool section_found = false;  // the wanted section was seen
    };

    void run_pass(std::uint32_t file);
    // `lexed_ok` false: the lexer reported an error and may have swallowed
    // the rest of the card.
    Flow card(FileContext& ctx, std::span<const Token> tokens, bool lexed_ok);
    Flow dot_card(FileContext& ctx, const Token& first, bool lexed_ok);
    void element_card(FileContext& ctx, const Token& first);

    // A .control block, ngspice's interpreter, up to its .endc: its tran, ac,
    // op and dc commands and the vectors its print and plot commands name are
    // kept as the dot cards they stand for; every other command is warned
    // about at its place (control_block.cpp).
    void control_block(FileContext& ctx, const Token& first);
    // At the end of a pass: the kept cards join the netlist when it has no
    // analysis card of its own; else each kept analysis is warned about.
    void finish_control_blocks();

    void open_subckt(FileContext& ctx, bool lexed_ok);
    void close_subckt(FileContext& ctx);
    void report_unclosed(std::size_t base);
    // .include FILE, or with `library` .lib FILE SECTION.
    void include(FileContext& ctx, bool library = false);
    // A `.lib NAME` or `.endl` line: opens or closes a library section.
    // True if the line was one.
    bool library_section_line(FileContext& ctx, std::span<const Token> tokens);
    // Whether a line outside the section structure is read.
    [[nodiscard]] static bool reads_line(const FileContext& ctx) {
        return ctx.wanted_section ? ctx.section == ctx.wanted_section : !ctx.section;
    }
    void parse_body(std::uint32_t file, bool top, std::optional<std::string> wanted_section, SourceLoc wanted_loc = {});

    Scope& scope() { return open_.empty() ? netlist_.top : open_.back()->body; }
    [[nodiscard]] bool building() const { return pass_ == Pass::build; }
    // The items of a card: kept in the tree when building, else syntax-checked
    // in reusable scratch storage and dropped.
    std::vector<Item>& card_items(std::vector<Item>& kept);
    void finish_items(std::vector<Item>& items);

    SourceManager& sources_;
    Diagnostics& reported_;  // what the caller sees
    Diagnostics* diags_;     // this pass's: the build pass repeats the first one's warnings, so they go elsewhere
    Pass pass_ = Pass::validate;
    std::vector<Item> scratch_items_;
    const ParseLimits& limits_;
    Netlist& netlist_;
    // Subcircuits being defined, innermost last. Each is already linked into
    // its parent scope (unless reported as unusable), so an unclosed one still
    // shows up in the result.
    std::vector<std::shared_ptr<SubcktDef>> open_;
    struct IncludeEntry {
        std::filesystem::path identity;
        std::string label;
        std::optional<std::string> section;  // a .lib section of the file, or all of it
    };
    std::vector<IncludeEntry> includes_;  // the chain of files being read, top file first
    // What .control blocks stand for, in order, and what the netlist's own dot
    // cards already give (seen in this pass).
    std::vector<DotCard> control_cards_;
    bool saw_analysis_card_ = false;
    bool saw_print_card_ = false;
    // Files already read, by identity: the build pass reads exactly the text
    // the first pass checked, even if a file changes on disk meanwhile.
    std::map<std::filesystem::path, std::uint32_t> read_files_;
};

}  // namespace gravelsim::netlist::detail
