#pragma once
#include <span>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/netlist/ast.hpp"

namespace gravelsim::netlist::detail {

// Parses every {expression} among the items (values, call arguments,
// right-hand sides) and reports syntax errors where they are. The meaning of
// the names is the elaborator's business; what is checked here is only what
// no meaning can repair, so a broken text is refused before anything of it is
// built.
void check_expression_syntax(std::span<const Item> items, Diagnostics& diags);

}  // namespace gravelsim::netlist::detail
