#pragma once
#include <string_view>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/netlist/ast.hpp"

namespace gravelsim {

// The value of a `.options` assignment as ngspice 39 reads it: a number
// followed by text that is not ASCII (`TEMP = 27°C`, typed by a word
// processor or copied from a data sheet) is the number alone, and the rest is
// warned about at its place. Any other value is returned as written.
netlist::Value option_number_text(const netlist::Value& value, std::string_view option, Diagnostics& diags);

}  // namespace gravelsim
