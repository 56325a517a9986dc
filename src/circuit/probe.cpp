#include "gravelsim/circuit/probe.hpp"

#include <algorithm>
#include <array>

namespace gravelsim {

double ExpressionProbe::value(const SolutionView& s, const SourceContext& ctx) const {
    // Output rows are evaluated often; avoid a heap allocation for the common small case.
    constexpr std::size_t inline_capacity = 16;
    if (inputs_.size() <= inline_capacity) {
        std::array<double, inline_capacity> values{};
        for (std::size_t i = 0; i < inputs_.size(); ++i) values[i] = inputs_[i]->value(s, ctx);
        return program_.evaluate(std::span<const double>(values.data(), inputs_.size()));
    }
    std::vector<double> values(inputs_.size());
    for (std::size_t i = 0; i < inputs_.size(); ++i) values[i] = inputs_[i]->value(s, ctx);
    return program_.evaluate(values);
}

bool ExpressionProbe::may_jump() const {
    return program_.may_jump() || std::any_of(inputs_.begin(), inputs_.end(), [](const ProbePtr& p) { return p->may_jump(); });
}

bool ExpressionProbe::needs_rates() const {
    return std::any_of(inputs_.begin(), inputs_.end(), [](const ProbePtr& p) { return p->needs_rates(); });
}

}  // namespace gravelsim
