#pragma once
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "gravelsim/mna/linear_dae.hpp"
#include "gravelsim/circuit/delayed_signals.hpp"
#include "gravelsim/mna/mna_system.hpp"

namespace gravelsim {

// What the nonlinear equations cannot do: an element's value or derivative
// is not finite at the x asked for (a Newton iterate may recover from it),
// or the network holds what the nonlinear path does not support. The
// analyses turn it into their SimulationError.
class NonlinearNetworkError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The equations of a network with nonlinear elements,
//     G x + C x' + F_nl(x, t) = B(t),
// on one fixed compressed-column pattern: G ∪ C ∪ every entry a nonlinear
// element declared (kept as explicit zeros), so a Jacobian
// G + dF_nl/dx + c_j C is refilled slot by slot, and the sparse
// factorisation's symbolic analysis is done once per run.
// Holds the scratch of one evaluation: one instance per run, not shared.
class NonlinearDae {
public:
    explicit NonlinearDae(const MnaSystem& system);

    // The element whose root functions include root k (for messages).
    [[nodiscard]] const Element& root_owner(std::size_t k) const;
    // Each element's starting values for a DC Newton iteration from nothing (NonlinearLoad::initial_guess).
    void initial_guess(std::span<double> x) const;
    [[nodiscard]] const MnaSystem& system() const { return system_; }
    [[nodiscard]] std::size_t size() const { return pattern_.size(); }
    [[nodiscard]] const std::vector<int>& column_starts() const { return pattern_.column_starts(); }
    [[nodiscard]] const std::vector<int>& row_indices() const { return pattern_.row_indices(); }
    [[nodiscard]] std::size_t nonzeros() const { return pattern_.nonzeros(); }
    // 1 where x_i' appears in the equations: through C or a nonlinear charge.
    [[nodiscard]] const std::vector<double>& differential() const { return differential_; }
    // Whether a row of the equations holds a derivative (through C or a charge).
    [[nodiscard]] const std::vector<bool>& differential_rows() const { return differential_rows_; }

    // r = G x + C x' + F_nl(x, t) - scale * B(t); `scale` < 1 is DC source stepping.
    // With `with_jacobian`, the elements' derivatives at x are loaded too,
    // for jacobian(). Throws NonlinearNetworkError naming the element if its
    // F is not finite at x.
    void residual(const SourceContext& ctx, std::span<const double> x, std::span<const double> xdot,
                  std::span<double> r, double scale = 1.0, bool with_jacobian = true);
    // The values on the pattern of G + dF_nl/dx(x, t) + cj (C + dQ_nl/dx), after a
    // residual() with the Jacobian at the same (t, x, x') (whose dC/dx x'
    // terms the elements add to dF/dx).
    void jacobian(double cj, std::span<double> values) const;

    // The accepted past a delay line reads in a transient (outside the
    // operating point); the analysis that keeps it sets it.
    void set_history(const DelayedSignals* history) { history_ = history; }

    // dr/dt at fixed x and x': dF_nl/dt - B'(t), for the algebraic rates of a consistent start.
    void residual_rate(double t, std::span<const double> x, std::span<double> out);

    // State events: the elements' modes, their root functions and how a
    // crossing changes the modes.
    [[nodiscard]] std::size_t root_count() const { return first_root_.back(); }
    // Every unknown a root function reads, or nullopt where an element with
    // roots cannot say (NonlinearLoad::root_reads).
    [[nodiscard]] std::optional<std::vector<Unknown>> root_reads() const;
    void roots(double t, std::span<const double> x, std::span<double> g) const;
    // After IDAS reports roots (`found[k]` = +1 rising, -1 falling, 0 none): true if a mode changed
    // or a load without modes crossed a kink of its equations (either way the run restarts).
    // The crossing is at (t, x).
    bool cross_roots(std::span<const int> found, double t, std::span<const double> x);
    // Root k chatters at (t, x): its element's sliding mode (NonlinearLoad::slide); true if it entered one.
    bool slide(std::size_t k, double t, std::span<const double> x);
    // Every element's modes as its law gives them at x; true if one changed.
    bool settle_modes(double t, std::span<const double> x);
    // NonlinearLoad::hold_relations of every element at (t, x); true if a mode changed.
    bool hold_relations(double t, std::span<const double> x);
    [[nodiscard]] const std::vector<int>& modes() const { return modes_; }

    // The nonlinear elements alone at (t, x, x'), for an analysis that adds
    // them to a linear part of its own (the transient's linearised network):
    // F_nl into element_f(), dQ_nl/dx into charge_values(), and with
    // `with_jacobian` dF_nl/dx (with the charges' dC/dx x') into
    // entry_values(), one value per entries()/charge_entries() entry, in
    // MNA rows and columns (-1 for ground). `x'` empty: at rest. Throws
    // NonlinearNetworkError as residual() does.
    void load_elements(double t, std::span<const double> x, std::span<const double> xdot, bool with_jacobian) {
        load(t, x, xdot, false, with_jacobian);
    }
    [[nodiscard]] std::span<const double> element_f() const { return f_; }
    [[nodiscard]] const std::vector<std::pair<int, int>>& entries() const { return entry_; }
    [[nodiscard]] std::span<const double> entry_values() const { return jacobian_; }
    [[nodiscard]] const std::vector<std::pair<int, int>>& charge_entries() const { return charge_entry_; }
    [[nodiscard]] std::span<const double> charge_values() const { return charge_jacobian_; }
    // dF_nl/dt at fixed x (an element whose law reads the time itself).
    void element_rate(double t, std::span<const double> x, std::span<double> out);
    // Whether any element's law reads the time itself (else element_rate is 0).
    [[nodiscard]] bool reads_time() const { return reads_time_; }
    // Every element's step limiting (a junction's pnjlim) on a Newton update x_old -> x_new.
    void limit_update(std::span<const double> x_old, std::span<double> x_new) const;

    // The small-signal equations at x (an operating point): G + dF_nl/dx
    // and C as a linear DAE, what AC analysis and .modes solve.
    [[nodiscard]] LinearDae linearised(double t, std::span<const double> x);

private:
    // The elements at (t, x, x'), with their Jacobians where asked, and
    // dF/dt into `f_rate` where it is not empty.
    void load(double t, std::span<const double> x, std::span<const double> xdot, bool operating_point,
              bool with_jacobian, std::span<double> f_rate = {});

    void group_batches();
    // jacobian() without the delay lines' DC entries.
    void jacobian_values(double cj, std::span<double> values) const;

    const MnaSystem& system_;
    LinearDae pattern_;
    std::vector<const NonlinearLoad*> loads_;
    std::vector<std::size_t> first_entry_;  // per load, its first entry in entry_slot_ / jacobian_
    std::vector<int> entry_slot_;           // per declared entry, its slot on the pattern (-1: ground)
    std::vector<std::pair<int, int>> entry_;  // per declared entry, (row, col), -1 for ground
    std::vector<double> f_;
    std::vector<double> jacobian_;
    // The same for the charges' Jacobian dQ_nl/dx.
    std::vector<std::size_t> first_charge_;
    std::vector<int> charge_slot_;
    std::vector<std::pair<int, int>> charge_entry_;  // (row, col), -1 for ground
    std::vector<double> charge_jacobian_;
    bool has_charges_ = false;
    bool reads_time_ = false;
    std::vector<double> differential_;
    std::vector<bool> differential_rows_;
    std::vector<int> modes_;
    std::vector<std::size_t> first_mode_, first_root_;
    // Loads evaluated together in F-only residuals (NonlinearLoad::batch_signature),
    // and the indices of those that are not.
    struct AtRest {
        int row, col;
        double value;
        int slot;
    };
    std::vector<AtRest> at_rest_;
    bool loaded_at_rest_ = false;  // the last residual was an operating point's
    const DelayedSignals* history_ = nullptr;
    std::vector<std::unique_ptr<LoadBatch>> batches_;
    std::vector<std::size_t> unbatched_;
    using ModeUpdate = bool (NonlinearLoad::*)(const LoadPoint&, std::span<int>) const;
    bool update_modes(double t, std::span<const double> x, ModeUpdate update);
    [[nodiscard]] std::span<const int> modes_of(std::size_t i) const {
        return {modes_.data() + first_mode_[i], first_mode_[i + 1] - first_mode_[i]};
    }
};

}  // namespace gravelsim
