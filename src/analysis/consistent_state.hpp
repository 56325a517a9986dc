#pragma once
// Internal to the transient analysis.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "source_terms.hpp"
#include "transient_form.hpp"

namespace gravelsim {

// Consistent states of a TransientForm, by direct linear solves (never a
// Newton line search):
// - project: the unknowns C does not see (V) are set so that every
//   algebraic equation W^T (G z - f) = 0 holds exactly, keeping C z (the
//   charges and fluxes). At output times this makes every algebraic
//   unknown satisfy the network, whatever the integrator's step.
// - project_rates: the same for z', from the differentiated equations
//   W^T G z' = W^T f'.
// - restart: the state just after t from the one just before (or from the
//   operating point or the UIC values at t = 0). Where a source forces a
//   state to jump (a capacitor across a voltage source that steps, UIC
//   values that contradict a constraint), the jump is the one an impulse
//   makes: E dz = -G m with m in the impulsive directions, so that flux and
//   charge are conserved around the loops and cutsets that do not take the
//   impulse (two inductors in parallel share a jump in the ratio of their
//   inverse inductances, as in the network). Then z' from C z' = f - G z and
//   the differentiated equations.
class ConsistentState {
public:
    ConsistentState(const MnaSystem& system, const TransientForm& form);
    ~ConsistentState();
    ConsistentState(const ConsistentState&) = delete;
    ConsistentState& operator=(const ConsistentState&) = delete;

    // The output projection as a linear map of the unknowns, x <- Pi x + (sources):
    // Pi = I - V M^{-1} W^T G. For each unknown j, the other unknowns i with
    // Pi_ij != 0 and |Pi_ij|; empty if there is nothing to project or Pi
    // would have more than max_entries entries.
    [[nodiscard]] std::vector<std::vector<std::pair<int, double>>> influence(std::size_t max_entries) const;
    // Nothing to project: every unknown has a derivative, C is regular.
    [[nodiscard]] bool trivial() const { return w_.empty(); }
    void project(double t, const DelayedSignals* history, std::span<double> z);
    // See SourceTerms::read_derivatives_at.
    void read_derivatives_at(std::optional<double> at) { sources_.read_derivatives_at(at); }
    void read_values_and_derivatives_at(std::optional<double> at) { sources_.read_values_and_derivatives_at(at); }
    void project_rates(double t, const DelayedSignals* history, std::span<double> zdot);
    // From the MNA unknowns before t, the form's z and z' consistent at t.
    // With `charges` (the rows of C x, under UIC) the state first takes
    // them on. Returns the rows of C x (charges, fluxes) that jumped.
    std::vector<int> restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                             std::span<double> z, std::span<double> zdot, std::span<const double> charges = {});
    // z'' of a consistent z': C z'' = f' - G z', its V-part from W^T G z'' =
    // W^T f''. False where a source cannot be differentiated that often (a
    // delay line's output twice).
    bool second_rates(double t, const DelayedSignals* history, std::span<const double> zdot, std::span<double> zddot);

private:
    struct Factorised;
    void apply_jump(double t, const DelayedSignals* history, std::span<double> x);
    // The original network's projection, on the pivot block of its M (which
    // is singular where the network was reduced): after a jump, the
    // directions C does not see take the values the original algebraic
    // equations give them, before the reduced form fixes its own unknowns.
    void project_original(double t, const DelayedSignals* history, std::span<double> x);
    // Adds V M^{-1} W^T (rhs - G values) to values.
    void correct(std::span<const double> rhs, std::span<double> values);

    const MnaSystem& system_;
    const TransientForm& form_;
    SourceTerms sources_;
    const std::vector<SparseVec>& w_;
    const std::vector<SparseVec>& v_;
    std::unique_ptr<Factorised> factorised_;
    std::vector<double> f_;
    Eigen::VectorXd b_;
    // The impulse responses of the original network: u_q (the change of the
    // state per unit impulse q), and S = H u, to solve for the impulses.
    std::vector<Eigen::VectorXd> impulse_response_;
    Eigen::FullPivLU<Eigen::MatrixXd> impulse_lu_;
};

}  // namespace gravelsim
