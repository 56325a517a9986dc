#pragma once
// What a .print tran column measures (its Quantity), for an FMU's units:
// a probe's by its function, an expression's when it is one quantity's.
#include <string_view>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/circuit/quantity.hpp"
#include "gravelsim/expr/expr.hpp"

namespace gravelsim {

// A plane body's pitch or roll coordinate node (NAME.pitch, NAME.roll): its
// v(), x() and a() are angular.
bool rotational_node(const Circuit& circuit, std::string_view name);

// v(n), i(e), ... with `node` its first argument as written.
Quantity call_quantity(const Circuit& circuit, std::string_view function, std::string_view node);

// A probe call, its negation, or sums and differences of terms of one
// quantity; unknown otherwise (a product, a scale factor, a function).
Quantity expression_quantity(const Circuit& circuit, const expr::Node& tree);

}  // namespace gravelsim
