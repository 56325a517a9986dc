// ngspice's POLY(n) form of E, F, G and H: the output is a polynomial in n
// controlling voltages (E, G: n node pairs) or currents (F, H: n voltage
// sources), built as the expression tree of a behavioural source, so that it
// has the B source's exact Jacobian and each probe points at its own item.
#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "builders.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

using expr::Node;
using expr::NodePtr;

NodePtr number(double value, SourceLoc loc) {
    return std::make_shared<Node>(Node{Node::Kind::number, loc, value, "", "", {}});
}

NodePtr binary(const char* op, NodePtr a, NodePtr b, SourceLoc loc) {
    return std::make_shared<Node>(Node{Node::Kind::binary, loc, 0, op, "", {std::move(a), std::move(b)}});
}

NodePtr name_node(const netlist::Value& written) {
    return std::make_shared<Node>(Node{Node::Kind::identifier, written.loc, 0, written.text, written.text, {}});
}

NodePtr probe(const char* function, std::vector<NodePtr> args, SourceLoc loc) {
    return std::make_shared<Node>(Node{Node::Kind::call, loc, 0, function, "", std::move(args)});
}

// SPICE's order of the terms: the constant, the n linear terms, then each
// degree's products x_i x_j ... with i <= j <= ..., in lexicographic order.
// `next` advances one degree's index tuple; false past the last.
bool next_tuple(std::vector<std::size_t>& t, std::size_t n) {
    std::size_t k = t.size();
    while (k > 0 && t[k - 1] == n - 1) --k;
    if (k == 0) return false;
    ++t[k - 1];
    for (std::size_t m = k; m < t.size(); ++m) t[m] = t[k - 1];
    return true;
}

}  // namespace

bool has_polynomial_form(const CardReader& reader) {
    const netlist::Item* next = reader.peek();
    return next != nullptr && next->kind == netlist::Item::Kind::call && iequals(next->name, "poly");
}

std::unique_ptr<Element> build_polynomial_source(CardReader& reader, Unknown a, Unknown b) {
    const netlist::Item& poly = *reader.next();
    const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(reader.name()[0])));
    const bool voltage_controlled = letter == 'E' || letter == 'G';
    const bool voltage_output = letter == 'E' || letter == 'H';
    std::optional<double> n;
    if (poly.args.size() == 1) n = reader.context().evaluate(poly.args[0]);
    if (!n || *n < 1 || *n != std::floor(*n) || *n > 20) {
        reader.error(poly.loc, fmt::format("{}: POLY(n) takes the number of controlling {} as a whole number from 1 "
                                           "to 20",
                                           reader.name(), voltage_controlled ? "node pairs" : "sources"));
        return nullptr;
    }
    const auto dims = static_cast<std::size_t>(*n);
    std::vector<NodePtr> controls;
    for (std::size_t d = 0; d < dims; ++d) {
        if (voltage_controlled) {
            const netlist::Value* plus = reader.next_value("positive controlling node of POLY");
            const netlist::Value* minus = reader.next_value("negative controlling node of POLY");
            if (plus == nullptr || minus == nullptr) return nullptr;
            controls.push_back(probe("v", {name_node(*plus), name_node(*minus)}, plus->loc));
        } else {
            const netlist::Value* source = reader.next_value("controlling source of POLY");
            if (source == nullptr) return nullptr;
            controls.push_back(probe("i", {name_node(*source)}, source->loc));
        }
    }
    std::vector<std::pair<double, SourceLoc>> coefficients;
    while (const netlist::Item* item = reader.peek()) {
        if (item->kind != netlist::Item::Kind::value) break;
        const SourceLoc loc = item->loc;
        auto c = reader.next_number("POLY coefficient");
        if (!c) return nullptr;
        coefficients.emplace_back(*c, loc);
    }
    if (!reader.finish()) return nullptr;
    if (coefficients.empty()) {
        reader.error(poly.loc, fmt::format("{}: POLY needs at least one coefficient", reader.name()));
        return nullptr;
    }
    // A single coefficient is the constant p0, as ngspice 39 reads it (SPICE2
    // took the one coefficient of POLY(1) as the gain p1).

    NodePtr law = number(coefficients[0].first, coefficients[0].second);
    std::size_t k = 1;
    for (std::size_t degree = 1; k < coefficients.size(); ++degree) {
        std::vector<std::size_t> tuple(degree, 0);
        do {
            if (k == coefficients.size()) break;
            const auto& [c, loc] = coefficients[k++];
            if (c == 0.0) continue;
            NodePtr term = number(c, loc);
            for (std::size_t i : tuple) term = binary("*", term, controls[i], loc);
            law = binary("+", law, term, loc);
        } while (next_tuple(tuple, dims));
    }
    return make_law_source(reader, a, b, *law, voltage_output,
                           voltage_output ? "voltage source (POLY)" : "current source (POLY)");
}

}  // namespace gravelsim::elements
