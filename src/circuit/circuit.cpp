#include "gravelsim/circuit/circuit.hpp"

#include <algorithm>

namespace gravelsim {

bool Circuit::is_ground_name(std::string_view lower_name) { return lower_name == "0" || lower_name == "gnd"; }

Unknown Circuit::node(std::string_view lower_name) {
    if (is_ground_name(lower_name)) return ground;
    auto node_name = [this](std::uint32_t u) { return node_name_of(u); };
    if (auto found = nodes_.find(lower_name, node_name)) return static_cast<Unknown>(*found);
    const auto u = static_cast<std::uint32_t>(unknown_names_.size());
    std::string label = "v(";
    label += lower_name;
    label += ')';
    unknown_names_.push_back(std::move(label));
    is_node_.push_back(true);
    nodes_.insert(lower_name, u, node_name);
    return static_cast<Unknown>(u);
}

std::optional<Unknown> Circuit::find_node(std::string_view lower_name) const {
    if (is_ground_name(lower_name)) return ground;
    auto found = nodes_.find(lower_name, [this](std::uint32_t u) { return node_name_of(u); });
    if (!found) return std::nullopt;
    return static_cast<Unknown>(*found);
}

Unknown Circuit::add_branch(std::string label) {
    unknown_names_.push_back(std::move(label));
    is_node_.push_back(false);
    return static_cast<Unknown>(unknown_names_.size() - 1);
}

std::vector<std::string> Circuit::node_names() const {
    std::vector<std::string> names;
    names.reserve(nodes_.size());
    for (std::uint32_t u = 0; u < unknown_names_.size(); ++u) {
        if (is_node_[u]) names.emplace_back(node_name_of(u));
    }
    return names;
}

bool Circuit::add_element(std::unique_ptr<Element> element) {
    const auto index = static_cast<std::uint32_t>(elements_.size());
    elements_.push_back(std::move(element));
    const bool inserted =
        element_index_.insert(elements_.back()->name(), index, [this](std::uint32_t i) { return element_name_of(i); })
            .second;
    if (!inserted) elements_.pop_back();
    return inserted;
}

const Element* Circuit::find_element(std::string_view lower_name) const {
    auto found = element_index_.find(lower_name, [this](std::uint32_t i) { return element_name_of(i); });
    return found ? elements_[*found].get() : nullptr;
}

std::vector<std::string> Circuit::element_names() const {
    std::vector<std::string> names;
    names.reserve(elements_.size());
    for (const auto& e : elements_) names.push_back(e->name());
    return names;
}

void Circuit::add_every_signal_output() { add_every_signal_column(outputs); }

void Circuit::add_every_signal_column(std::vector<OutputColumn>& into) const {
    for (std::size_t u = 0; u < unknown_count(); ++u) {
        auto unknown = static_cast<Unknown>(u);
        if (!is_node(unknown)) continue;
        const auto& coordinates = notes.coordinate_nodes;
        const bool rotation = std::find(coordinates.begin(), coordinates.end(), unknown) != coordinates.end() &&
                              !unknown_name(unknown).ends_with(".heave)");
        into.push_back({unknown_name(unknown), std::make_unique<VoltageProbe>(unknown, ground), {},
                        rotation ? Quantity::angular_velocity : Quantity::velocity});
    }
    for (const auto& e : elements_) {
        if (e->branch()) into.push_back({"i(" + e->name() + ")", std::make_unique<CurrentProbe>(*e), {}, Quantity::force});
    }
}

}  // namespace gravelsim
