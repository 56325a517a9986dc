#pragma once
// Internal to the transient analysis: the equations the one IDA driver
// (ida_driver.hpp) integrates, whatever the network. A linear network and a
// nonlinear one are two problems of this interface (linear_problem.hpp,
// nonlinear_problem.hpp); the driver never asks which.
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "evaluation_error.hpp"
#include "gravelsim/circuit/delayed_signals.hpp"
#include "transient_form.hpp"
#include "transient_support.hpp"

namespace gravelsim {


// F(t, z, z') = 0 over the form's unknowns z (transient_form.hpp: the MNA
// unknowns, index-reduced and made explicit where the network needs it),
// on one Jacobian pattern fixed for the run. Every method is called by the
// driver only; "the sources" are the network's independent sources and the
// delay lines' past, which the driver keeps and passes in as `history`.
class TransientProblem {
public:
    virtual ~TransientProblem() = default;

    [[nodiscard]] virtual const TransientForm& form() const = 0;
    [[nodiscard]] std::size_t size() const { return form().size(); }
    [[nodiscard]] std::size_t original_size() const { return form().original_size(); }
    // The Jacobian's compressed-column pattern (explicit zeros kept).
    [[nodiscard]] virtual const std::vector<int>& column_starts() const = 0;
    [[nodiscard]] virtual const std::vector<int>& row_indices() const = 0;
    [[nodiscard]] std::size_t nonzeros() const { return row_indices().size(); }
    // 1 where z_i' appears in the equations, 0 where z_i is algebraic.
    [[nodiscard]] virtual const std::vector<double>& differential() const = 0;
    // A linear network's Jacobian is G + cj C for constant G and C: IDAS
    // then need not refresh it for a change of the state, only of cj.
    [[nodiscard]] virtual bool constant_jacobian() const = 0;

    // r = F(t, z, z'), called at every Newton iterate of every step.
    // Throws RecoverableEvaluationError where an element cannot be evaluated.
    virtual void residual(double t, const DelayedSignals* history, std::span<const double> z,
                          std::span<const double> zdot, std::span<double> r) = 0;
    // dF/dz + cj dF/dz' at (t, z, z') on the pattern. Throws as residual().
    virtual void jacobian(double t, double cj, std::span<const double> z, std::span<const double> zdot,
                          std::span<double> values) = 0;

    // Until cleared (nullopt), the sources' slopes (and with the second, their
    // values) are read at `at` instead of the time asked for: a step ending
    // on a source corner reads the slopes from before it, a restart there
    // those from after it (transient_support.hpp).
    virtual void read_derivatives_at(std::optional<double> at) = 0;
    virtual void read_values_and_derivatives_at(std::optional<double> at) = 0;

    // The state just after t from the MNA unknowns just before it (or the
    // operating point or UIC values at t = 0, with `charges` the rows of
    // C x the start must have under UIC): z and z' consistent with the
    // equations at t. Returns the rows of C x (charges, fluxes) that jumped.
    virtual std::vector<int> restart(double t, const DelayedSignals* history, std::span<const double> x_before,
                                     std::span<double> z, std::span<double> zdot,
                                     std::span<const double> charges = {}) = 0;
    // z's algebraic part made to satisfy the algebraic equations at t, its
    // charges and fluxes kept: every output row and root is read from it.
    // `zdot`: the states' rates there (the integrator's), which a nonlinear
    // network's algebraic equations can read (a junction's charge beside a
    // capacitor, where the combination of rows without a derivative holds
    // for the linearisation's capacitances only); empty: at rest.
    // False where it cannot be done (Newton on a nonlinear network's
    // algebraic equations did not converge).
    virtual bool project(double t, const DelayedSignals* history, std::span<double> z,
                         std::span<const double> zdot) = 0;
    // z''s algebraic part from the differentiated algebraic equations.
    virtual void project_rates(double t, const DelayedSignals* history, std::span<const double> z,
                               std::span<double> zdot) = 0;
    // z'' of a consistent start, to size the first step; false where it
    // cannot be had (a source that cannot be differentiated that often).
    virtual bool second_rates(double t, const DelayedSignals* history, std::span<const double> z,
                              std::span<const double> zdot, std::span<double> zddot) = 0;
    // The unknowns a nonlinear element's law reads (1; else 0): an algebraic
    // one among them must be solved as accurately as a state, since its
    // error passes through the law into what it drives; the others' errors
    // pass on only linearly. None in a linear network.
    [[nodiscard]] virtual std::vector<bool> read_by_laws() const { return std::vector<bool>(size(), false); }
    // A Newton update z_old -> z_new of the integrator's corrector, pulled
    // back where an element's law would overshoot (a junction's pnjlim);
    // true if it was. A linear network's updates are exact and left alone.
    virtual bool limit_update(std::span<const double> /*z_old*/, std::span<double> /*z_new*/) { return false; }
    // The absolute accuracy, per unknown, to which the problem's own Newton
    // iterations (a nonlinear network's projections) solve; a linear
    // problem's solves are direct.
    virtual void set_newton_floor(std::span<const double> /*floor*/) {}
    // For each unknown j, the algebraic unknowns i the projection derives
    // from it and |dz_i/dz_j| (ConsistentState::influence).
    [[nodiscard]] virtual std::vector<std::vector<std::pair<int, double>>> influence(std::size_t max_entries) const = 0;

    // State events: root functions of the network's switching elements,
    // evaluated at a projected state; after IDAS finds roots (`found[k]` =
    // +1 rising, -1 falling, 0 none), cross_roots changes the elements'
    // modes and returns whether the run must restart.
    [[nodiscard]] virtual std::size_t root_count() const { return 0; }
    virtual void roots(double /*t*/, std::span<const double> /*z*/, std::span<double> /*g*/) {}
    // Whether the root functions may read an unknown that project() moves:
    // only then are they evaluated at a projected state, which otherwise
    // gives the integrator's own values of what they read.
    [[nodiscard]] virtual bool roots_read_projected() const { return true; }
    // The crossing is at (t, z).
    virtual bool cross_roots(std::span<const int> /*found*/, double /*t*/, std::span<const double> /*z*/) {
        return false;
    }
    // Root k chatters at (t, z) (its crossings alternate within a tiny
    // interval): true if its element entered a sliding mode there
    // (NonlinearLoad::slide), after which the run restarts.
    virtual bool slide(std::size_t /*k*/, double /*t*/, std::span<const double> /*z*/) { return false; }
    [[nodiscard]] virtual std::string root_owner_name(std::size_t /*k*/) const { return {}; }

    // Lines for --stats on how the equations were formed.
    [[nodiscard]] virtual std::vector<std::string> notes() const { return form().notes(); }
};

}  // namespace gravelsim
