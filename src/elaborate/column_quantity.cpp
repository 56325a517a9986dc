#include "column_quantity.hpp"

#include <algorithm>
#include <string>

#include "gravelsim/util/suggest.hpp"

namespace gravelsim {

bool rotational_node(const Circuit& circuit, std::string_view name) {
    std::string lower = to_lower(name);
    std::replace(lower.begin(), lower.end(), ':', '.');
    if (!(lower.ends_with(".pitch") || lower.ends_with(".roll"))) return false;
    const auto node = circuit.find_node(lower);
    if (!node) return false;
    const auto& coordinates = circuit.notes.coordinate_nodes;
    return std::find(coordinates.begin(), coordinates.end(), *node) != coordinates.end();
}

Quantity call_quantity(const Circuit& circuit, std::string_view function, std::string_view node) {
    const std::string lower = to_lower(function);
    const bool reads_node = lower == "v" || lower == "x" || lower == "a";
    return probe_quantity(lower, reads_node && rotational_node(circuit, node));
}

Quantity expression_quantity(const Circuit& circuit, const expr::Node& tree) {
    using Kind = expr::Node::Kind;
    switch (tree.kind) {
    case Kind::call: {
        if (tree.children.empty()) return Quantity::unknown;
        const expr::Node& first = *tree.children.front();
        return call_quantity(circuit, tree.text, first.raw.empty() ? first.text : first.raw);
    }
    case Kind::unary:
        if (tree.text == "-" || tree.text == "+") return expression_quantity(circuit, *tree.children.front());
        return Quantity::unknown;
    case Kind::binary:
        if (tree.text == "-" || tree.text == "+") {
            const Quantity left = expression_quantity(circuit, *tree.children[0]);
            return left == expression_quantity(circuit, *tree.children[1]) ? left : Quantity::unknown;
        }
        return Quantity::unknown;
    default: return Quantity::unknown;
    }
}

}  // namespace gravelsim
