#include "source_terms.hpp"

#include <algorithm>
#include <cmath>

namespace gravelsim {

SourceTerms::SourceTerms(const MnaSystem& system, const TransientForm& form) : system_(system), form_(form) {}

void SourceTerms::mna(double t, const DelayedSignals* history, int order, std::span<double> out) const {
    SourceContext ctx{t, history};
    ctx.derivative = order;
    system_.sources(ctx, out);
}

// Values read after a corner: where a source jumps there, its value after
// the jump, taken back to the corner along its slope; where it is continuous,
// its value at the corner itself, exactly as without the shift (read at the
// shifted time a continuous source was off by slope * delta, which an
// inductor at rest beside it took for a real voltage, difftest
// corner_slope_rlc_at_rest; and the O(delta^3) left by the slope correction
// of a SIN starting at its delay was taken for a jump of the charge beside it).
void SourceTerms::read_order(double t, const DelayedSignals* history, int order, std::span<double> out) {
    const double at = reading_time(t, order);
    mna(at, history, order, out);
    if (order != 0 || at == t) return;
    slope_.resize(out.size());
    at_corner_.resize(out.size());
    mna(at, history, 1, slope_);
    mna(t, history, 0, at_corner_);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double back = (at - t) * slope_[i];
        const double after = out[i] - back;
        const double scale = std::abs(at_corner_[i]) + std::abs(out[i]) + std::abs(back);
        const bool jumps = std::isfinite(back) && std::abs(after - at_corner_[i]) > 1e-6 * scale;
        out[i] = jumps ? after : at_corner_[i];
    }
}

std::span<const double> SourceTerms::at_order(double t, const DelayedSignals* history, int order) {
    const auto index = static_cast<std::size_t>(order);
    if (by_order_.size() <= index) {
        by_order_.resize(index + 1);
        filled_.resize(index + 1, false);
    }
    if (t != filled_t_ || history != filled_history_) {
        std::fill(filled_.begin(), filled_.end(), false);
        filled_t_ = t;
        filled_history_ = history;
    }
    if (!filled_[index]) {
        by_order_[index].resize(system_.size());
        read_order(t, history, order, by_order_[index]);
        filled_[index] = true;
    }
    return by_order_[index];
}

double SourceTerms::combine(const std::vector<RhsTerm>& terms, double t, const DelayedSignals* history, int order) {
    double sum = 0.0;
    for (const RhsTerm& term : terms)
        sum += term.coefficient * at_order(t, history, term.order + order)[static_cast<std::size_t>(term.row)];
    return sum;
}

void SourceTerms::read_derivatives_at(std::optional<double> at) {
    derivatives_at_ = at;
    values_too_ = false;
    std::fill(filled_.begin(), filled_.end(), false);
}

void SourceTerms::read_values_and_derivatives_at(std::optional<double> at) {
    derivatives_at_ = at;
    values_too_ = at.has_value();
    std::fill(filled_.begin(), filled_.end(), false);
}

void SourceTerms::evaluate(double t, const DelayedSignals* history, int order, std::span<double> out) {
    const std::size_t n0 = system_.size();
    if (!form_.reduced() && !form_.transformed()) {
        read_order(t, history, order, out);
        return;
    }
    // The history may change between calls at the same t (a sample replaced
    // after a restart), so cached vectors live for one evaluation only.
    std::fill(filled_.begin(), filled_.end(), false);
    filled_history_ = history;
    filled_t_ = t;
    auto own = at_order(t, history, order);
    std::copy(own.begin(), own.end(), out.begin());
    const auto& derived = form_.derived_rows();
    for (std::size_t q = 0; q < derived.size(); ++q) out[n0 + q] = combine(derived[q], t, history, order);
    if (!form_.transformed()) return;
    for (std::size_t i = 0; i < out.size(); ++i)
        if (const std::vector<RhsTerm>* terms = form_.summed_rhs(i)) out[i] = combine(*terms, t, history, order);
}

}  // namespace gravelsim
