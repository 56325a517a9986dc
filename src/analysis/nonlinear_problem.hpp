#pragma once
// Internal to the transient analysis: a network with nonlinear elements as
// a TransientProblem.
#include "consistent_problem.hpp"
#include "gravelsim/mna/nonlinear_dae.hpp"
#include "nonlinear_increment.hpp"

namespace gravelsim {

// G x + C x' + F_nl(x, t) + d/dt Q_nl(x) = B(t), integrated in the form of
// its linearisation at the start (nonlinear_increment.hpp): the same index
// reduction, explicit coordinates, consistent starts and projections as a
// linear network's, with Newton's method where the algebraic equations are
// nonlinear; the switching elements' roots and modes on top.
class NonlinearProblem final : public ConsistentProblem {
public:
    // `start` is the transient's start (the operating point, or the UIC
    // values); where elements have discrete modes they are settled there,
    // and an operating point solved again with them (start.x is updated).
    NonlinearProblem(const MnaSystem& system, const AnalysisSpec& spec, TransientStart& start);

    [[nodiscard]] const TransientForm& form() const override { return form_; }
    [[nodiscard]] const std::vector<int>& column_starts() const override { return pattern_.column_starts(); }
    [[nodiscard]] const std::vector<int>& row_indices() const override { return pattern_.row_indices(); }
    [[nodiscard]] const std::vector<double>& differential() const override { return form_.dae().differential(); }
    [[nodiscard]] bool constant_jacobian() const override { return false; }

    void residual(double t, const DelayedSignals* history, std::span<const double> z, std::span<const double> zdot,
                  std::span<double> r) override;
    void jacobian(double t, double cj, std::span<const double> z, std::span<const double> zdot,
                  std::span<double> values) override;


    std::vector<int> restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                             std::span<double> z, std::span<double> zdot, std::span<const double> charges) override;
    void set_newton_floor(std::span<const double> floor) override { consistent_.set_newton_floor(floor); }
    [[nodiscard]] std::vector<bool> read_by_laws() const override {
        std::vector<bool> read(size(), false);
        for (const auto& e : increment_.entries()) read[static_cast<std::size_t>(e.col)] = true;
        return read;
    }
    bool limit_update(std::span<const double> z_old, std::span<double> z_new) override {
        return increment_.limit(z_old, z_new);
    }

    [[nodiscard]] std::size_t root_count() const override { return dae_.root_count(); }
    void roots(double t, std::span<const double> z, std::span<double> g) override;
    [[nodiscard]] bool roots_read_projected() const override;
    bool cross_roots(std::span<const int> found, double t, std::span<const double> z) override;
    bool slide(std::size_t k, double t, std::span<const double> z) override;
    [[nodiscard]] std::string root_owner_name(std::size_t k) const override { return dae_.root_owner(k).name(); }

private:
    static LinearDae with_increment_pattern(const LinearDae& form, const NonlinearIncrement& increment);

    NonlinearDae dae_;
    Linearisation at_;
    TransientForm form_;
    NonlinearIncrement increment_;
    // The form's G and C on a pattern that also holds the increment's entries.
    LinearDae pattern_;
    std::vector<std::size_t> increment_slot_;
    SourceTerms sources_;
    ConsistentState consistent_;
    OriginalView view_;
    SourceTerms& sources() override { return sources_; }
    ConsistentState& consistent() override { return consistent_; }
    const ConsistentState& consistent() const override { return consistent_; }
};

}  // namespace gravelsim
