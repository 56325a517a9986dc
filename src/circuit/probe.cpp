#include "gravelsim/circuit/probe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

bool ExpressionProbe::add_reads(ReadSet& reads) const {
    return std::all_of(inputs_.begin(), inputs_.end(), [&](const ProbePtr& p) { return p->add_reads(reads); });
}

bool add_current_reads(const Element& element, ReadSet& reads) {
    if (auto linear = element.linear_current()) {
        for (const auto& [u, factor] : linear->terms)
            if (factor != 0.0) reads.value(u);
        return true;
    }
    // A generic state; an entry read is one whose NaN reaches the current
    // (arithmetic passes it on even where its coefficient is zero).
    const std::size_t n = reads.values.size();
    std::vector<double> x(n), xdot(n);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = 1.0 + 0.6180339887 * static_cast<double>(i % 97) / 97.0;
        xdot[i] = 1.0 + 0.4142135624 * static_cast<double>(i % 89) / 89.0;
    }
    const SourceContext ctx{0.0, nullptr};
    auto current = [&] { return element.current(SolutionView{0.0, x, xdot, {}}, ctx); };
    const std::optional<double> base = current();
    if (!base) return true;  // no current: nothing read
    auto moves = [&](std::vector<double>& v, std::size_t i) {
        const double kept = v[i];
        v[i] = std::numeric_limits<double>::quiet_NaN();
        const std::optional<double> moved = current();
        v[i] = kept;
        return !moved || std::isnan(*moved) || *moved != *base;
    };
    const bool rates = element.current_needs_rates();
    for (std::size_t i = 0; i < n; ++i) {
        if (moves(x, i)) reads.values[i] = 1;
        if (rates && moves(xdot, i)) reads.rates[i] = 1;
    }
    return true;
}

}  // namespace gravelsim
