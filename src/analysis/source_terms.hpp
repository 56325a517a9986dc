#pragma once
// Internal to the transient analysis.
#include <optional>
#include <span>
#include <vector>

#include "gravelsim/mna/mna_system.hpp"
#include "transient_form.hpp"

namespace gravelsim {

// The right-hand side f(t) of a TransientForm and its time derivatives:
// B(t) on the MNA rows, and on each differentiated constraint the
// combination of source derivatives it carries. Holds its own workspace,
// so each run (thread) needs its own.
class SourceTerms {
public:
    SourceTerms(const MnaSystem& system, const TransientForm& form);
    // d^order f / dt^order at t into out (form.size() entries).
    void evaluate(double t, const DelayedSignals* history, int order, std::span<double> out);
    // d^order B / dt^order of the MNA rows only.
    void mna(double t, const DelayedSignals* history, int order, std::span<double> out) const;
    [[nodiscard]] double combine(const std::vector<RhsTerm>& terms, double t, const DelayedSignals* history, int order);
    // Until cleared, terms of derivative order 1 and up are read at `at`
    // instead of the time asked for: a row at a source corner takes the
    // sources' slopes from before it (transient_support.hpp), their values
    // (continuous) at the corner itself.
    void read_derivatives_at(std::optional<double> at);
    // The same for the values too: a restart at a corner where a source
    // jumps (a PWL step, a TRRANDOM draw) starts from the value after it.
    void read_values_and_derivatives_at(std::optional<double> at);

private:
    std::span<const double> at_order(double t, const DelayedSignals* history, int order);
    void read_order(double t, const DelayedSignals* history, int order, std::span<double> out);
    std::vector<double> slope_, at_corner_;
    const MnaSystem& system_;
    const TransientForm& form_;
    std::vector<std::vector<double>> by_order_;
    std::vector<bool> filled_;
    double filled_t_ = 0;
    std::optional<double> derivatives_at_;
    bool values_too_ = false;
    [[nodiscard]] double reading_time(double t, int order) const {
        return derivatives_at_ && (order > 0 || values_too_) ? *derivatives_at_ : t;
    }
    const DelayedSignals* filled_history_ = nullptr;
};

}  // namespace gravelsim
