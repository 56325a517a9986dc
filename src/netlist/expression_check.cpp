#include "expression_check.hpp"

#include "gravelsim/expr/expr.hpp"

namespace gravelsim::netlist::detail {

namespace {

void check(const Value& value, Diagnostics& diags) {
    if (value.braced) (void)expr::parse(value.text, value.loc, diags);
}

}  // namespace

void check_expression_syntax(std::span<const Item> items, Diagnostics& diags) {
    for (const Item& item : items) {
        if (item.kind != Item::Kind::call) check(item.value, diags);
        for (const Value& arg : item.args) check(arg, diags);
    }
}

}  // namespace gravelsim::netlist::detail
