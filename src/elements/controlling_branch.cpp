#include "controlling_branch.hpp"

#include <vector>

#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {

std::optional<Unknown> controlling_branch(const Circuit& circuit, Diagnostics& diags, const std::string& owner,
                                          const std::string& controller, SourceLoc loc) {
    const Element* e = circuit.find_element(controller);
    if (e == nullptr) {
        // Suggest only elements that could control (the owner itself cannot).
        std::vector<std::string> candidates;
        for (const auto& other : circuit.elements())
            if (other->branch()) candidates.push_back(other->name());
        diags.error(loc, fmt::format("{}: unknown controlling source '{}'{}", owner, controller,
                                     did_you_mean(controller, candidates)));
        return std::nullopt;
    }
    if (!e->branch()) {
        diags.error(loc, fmt::format("{}: '{}' is a {}, which has no branch current; the controlling element must "
                                     "be a V source (or L, E, H)",
                                     owner, controller, e->kind()));
        return std::nullopt;
    }
    return *e->branch();
}

}  // namespace gravelsim::elements
