#pragma once
// Internal to the transient analysis.
#include <memory>
#include <algorithm>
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

// What a nonlinear network adds to the linear equations of its form
// (nonlinear_increment.hpp): Delta(t, z, z') on the form's rows, beside
// G z + C z' = f, and its Jacobian as entries on the form's rows and
// columns. ConsistentState solves the sum by Newton where it is given one.
class EquationIncrement {
public:
    struct Entry {
        int row, col;
        bool rate;  // d/dz' (scaled by c_j in IDAS's Jacobian), else d/dz
    };
    virtual ~EquationIncrement() = default;
    // Delta at (t, z, z') into delta(), and with `with_jacobian` the
    // entries' values. Throws RecoverableEvaluationError where an element
    // cannot be evaluated.
    virtual void evaluate(double t, std::span<const double> z, std::span<const double> zdot, bool with_jacobian) = 0;
    [[nodiscard]] virtual std::span<const double> delta() const = 0;
    // Per row, the sum of the magnitudes of the terms delta() adds up: the
    // scale its rounding is relative to.
    [[nodiscard]] virtual std::span<const double> magnitude() const = 0;
    [[nodiscard]] virtual const std::vector<Entry>& entries() const = 0;
    [[nodiscard]] virtual std::span<const double> values() const = 0;
    // dDelta/dt at fixed z and z' (an element whose law reads the time); may
    // overwrite what evaluate() left.
    virtual void rate(double t, std::span<const double> z, std::span<double> out) = 0;
    // A Newton update z_old -> z_new pulled back where a device's law would
    // overshoot (a junction's pnjlim); true if it was.
    virtual bool limit(std::span<const double> z_old, std::span<double> z_new) = 0;
};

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
//
// With an EquationIncrement the algebraic equations are nonlinear: project
// is Newton's method on them (the Jacobian refactored at each iterate, the
// elements' step limiting applied), and the rates solve the equations
// linearised at z. A linear network's increment is none, and every solve
// is the direct one above.
class ConsistentState {
public:
    ConsistentState(const MnaSystem& system, const TransientForm& form, EquationIncrement* increment = nullptr);
    ~ConsistentState();
    ConsistentState(const ConsistentState&) = delete;
    ConsistentState& operator=(const ConsistentState&) = delete;

    // The output projection as a linear map of the unknowns, x <- Pi x + (sources):
    // Pi = I - V M^{-1} W^T G. For each unknown j, the other unknowns i with
    // Pi_ij != 0 and |Pi_ij|; empty if there is nothing to project or Pi
    // would have more than max_entries entries.
    [[nodiscard]] std::vector<std::vector<std::pair<int, double>>> influence(std::size_t max_entries) const;
    // The unknowns a projection may change (true): the algebraic ones it solves for.
    [[nodiscard]] std::vector<bool> projected_unknowns() const;
    // Nothing to project: every unknown has a derivative, C is regular.
    [[nodiscard]] bool trivial() const { return w_.empty(); }
    // False where Newton does not converge (a nonlinear network only, whose
    // algebraic equations read `zdot`, the states' rates, where given).
    bool project(double t, const DelayedSignals* history, std::span<double> z, std::span<const double> zdot = {});
    // The absolute accuracy, per unknown, below which a Newton update of a
    // nonlinear network's algebraic unknowns counts as converged.
    void set_newton_floor(std::span<const double> floor) { newton_floor_.assign(floor.begin(), floor.end()); }
    // See SourceTerms::read_derivatives_at.
    void read_derivatives_at(std::optional<double> at) { sources_.read_derivatives_at(at); }
    void read_values_and_derivatives_at(std::optional<double> at) { sources_.read_values_and_derivatives_at(at); }
    void project_rates(double t, const DelayedSignals* history, std::span<const double> z, std::span<double> zdot);
    // From the MNA unknowns before t, the form's z and z' consistent at t.
    // With `charges` (the rows of C x, under UIC) the state first takes
    // them on. Returns the rows of C x (charges, fluxes) that jumped.
    std::vector<int> restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                             std::span<double> z, std::span<double> zdot, std::span<const double> charges = {});
    // z'' of a consistent z': C z'' = f' - G z', its V-part from W^T G z'' =
    // W^T f''. False where a source cannot be differentiated that often (a
    // delay line's output twice).
    bool second_rates(double t, const DelayedSignals* history, std::span<const double> z, std::span<const double> zdot,
                      std::span<double> zddot);

private:
    struct Factorised;
    // Where the increment's Jacobian entries land in M and in C's pivot block.
    void map_increment();
    [[nodiscard]] static bool mna_moved(const std::vector<double>& before, std::span<const double> after) {
        return !std::equal(before.begin(), before.end(), after.begin());
    }
    void apply_jump(double t, const DelayedSignals* history, std::span<double> x);
    std::span<const double> law_residuals(double t, std::span<const double> x);
    // The original network's projection, on the pivot block of its M (which
    // is singular where the network was reduced): after a jump, the
    // directions C does not see take the values the original algebraic
    // equations give them, before the reduced form fixes its own unknowns.
    void project_original(double t, const DelayedSignals* history, std::span<double> x);
    // Adds V M^{-1} W^T (rhs - G values) to values; with the increment's
    // Jacobian loaded (`linearised`), G + dDelta/dz and the M it makes.
    void correct(std::span<const double> rhs, std::span<double> values, bool linearised = false);
    // The increment's Jacobian at the last evaluate() into M (and C's pivot block).
    void refactor_linearised();
    // rhs minus the increment's dDelta/dz times `values`.
    void subtract_increment_product(std::span<const double> values, std::span<double> rhs) const;
    bool newton_project(double t, std::span<double> z, std::span<const double> zdot);
    // z projected (its algebraic equations reading `rates_read`), then z' from
    // it; throws where the projection fails.
    void consistent_rates(double t, const DelayedSignals* history, std::span<double> z, std::span<double> zdot,
                          std::span<const double> rates_read);
    // Whether W^T (rhs - G z) = 0 holds to the rounding of its terms
    // (`magnitude`: that of rhs's own terms, row by row).
    [[nodiscard]] bool holds_to_rounding(std::span<const double> rhs, std::span<const double> magnitude,
                                         std::span<const double> z) const;

    const MnaSystem& system_;
    const TransientForm& form_;
    EquationIncrement* increment_;
    SourceTerms sources_;
    const std::vector<SparseVec>& w_;
    const std::vector<SparseVec>& v_;
    std::unique_ptr<Factorised> factorised_;
    struct Newton {
        std::vector<double> rhs, before, scale, at_rest;
    };
    std::unique_ptr<Newton> newton_;
    std::vector<double> f_;
    std::vector<double> newton_floor_;
    Eigen::VectorXd b_;
    // The impulse responses of the original network: u_q (the change of the
    // state per unit impulse q), and S = H u, to solve for the impulses.
    std::vector<Eigen::VectorXd> impulse_response_;
    Eigen::FullPivLU<Eigen::MatrixXd> impulse_lu_;
};

}  // namespace gravelsim
