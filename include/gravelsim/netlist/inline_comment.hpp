#pragma once
// The comment that ends a card's line, as the lexer skips it: `;` anywhere,
// `$` after a blank (ngspice's rules), neither inside {...} or '...'.
#include <string>
#include <string_view>

namespace gravelsim::netlist {

// The comment's text without its marker and surrounding blanks; empty when
// the line has none.
std::string inline_comment(std::string_view line);

}  // namespace gravelsim::netlist
