#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/netlist/ast.hpp"

namespace gravelsim::netlist {

struct ParseLimits {
    std::size_t max_include_depth = 64;
    std::size_t max_line_length = 1 << 20;  // bytes in one physical line
    // Nested .subckt definitions; deeper ones are reported, so a hostile file
    // cannot build an AST too deep to destroy without overflowing the stack.
    std::size_t max_subckt_depth = 256;
};

// Grouping decisions the AST comments leave open (see ast.hpp for the rest):
//  - `name (` is a call even with whitespace before the '(' (`SIN (0 1 50)`).
//  - Inside a call, an argument is a run of tokens glued without whitespace,
//    and a `k = v` pair stays one argument; such multi-token arguments are
//    Values with their raw source text (`IS=1e-14`, `g(1)`, `N = 1`).
//  - An unbraced right-hand side is the token after '=' plus whatever is
//    glued to it (`V=v(c)*2`), except on .param and .func cards, .subckt
//    parameters and X lines, where it runs to the next `name=` at paren depth
//    0 (or a top-level comma) and keeps its source text, spaces included.
//    Several tokens give braced = false and the text as written, delimiters
//    of any {..} inside included.
//  - `params:` on an X line is dropped; on .subckt it separates pins from defaults.
//  - A card with a lexer error (an unterminated {..}, a stray '}') is reported
//    and dropped, except .subckt/.ends/.control/.end, whose block structure
//    is still followed.
//  - A .subckt opened in a file must be closed in that same file.
//  - .end in an included file ends that file only (with a warning).
//  - An unreadable top-level file is an error without location in `diags`.
//  - Physical lines of a card are joined with one space wherever text spans
//    them (an expression closed on a continuation line, a .param value).
//
//  - Every {expression} is parsed for its syntax, wherever it is (also in a
//    subcircuit nobody instantiates); what its names mean is checked later.
//
// Reads a netlist file (and its .include files, relative to the including
// file) into the AST. Every problem goes to `diags` with its location. The
// tree is built only from a text without errors: the text is checked in a
// first pass that keeps nothing, so a broken file of any size is refused
// after one scan at the cost of its text. With errors, the returned Netlist
// holds only the title.
Netlist parse_file(const std::filesystem::path& path, SourceManager& sources, Diagnostics& diags,
                   const ParseLimits& limits = {});

// The ngspice cards gravelsim accepts with a warning and never reads
// (.save .four ...): the parser keeps none of their items, the elaborator
// warns about them. One list for both.
bool is_unread_card(std::string_view command);

// Parses text already in memory; `path_label` names it in messages and is the
// base for relative .include paths.
Netlist parse_text(const std::string& path_label, std::string text, SourceManager& sources, Diagnostics& diags,
                   const ParseLimits& limits = {});

}  // namespace gravelsim::netlist
