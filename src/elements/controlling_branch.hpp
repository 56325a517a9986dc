#pragma once
#include <optional>
#include <string>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/diag/diagnostics.hpp"

namespace gravelsim::elements {

// The branch current unknown of `controller` (a flattened element name), the
// control of F, H and W; found once every element exists, since the
// controlling source may stand further down the netlist. Reports an unknown
// name (with a suggestion among the elements that have a branch current) or
// an element without one, at `loc`, in the words of element `owner`.
std::optional<Unknown> controlling_branch(const Circuit& circuit, Diagnostics& diags, const std::string& owner,
                                          const std::string& controller, SourceLoc loc);

}  // namespace gravelsim::elements
