#pragma once
// Internal to the transient analysis.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "gravelsim/mna/mna_system.hpp"
#include "rank_structure.hpp"

namespace gravelsim {

// One source term of an equation's right-hand side: coefficient times the
// order-th time derivative of the MNA source vector's entry B_row.
struct RhsTerm {
    int row;
    int order;
    double coefficient;
};

// The structure of a linear DAE  G z + C z' = f(t)  that decides its index
// and its consistent states: W spans the left null space of C (the
// algebraic equations W^T G z = W^T f), V its right null space (the
// directions C does not see), M = W^T G V. The DAE has index <= 1 exactly
// when M is nonsingular: then W^T G z = W^T f fixes the V-part of z given
// C z (its charges and fluxes).
struct DaeStructure {
    RankStructure c;  // pivots of C; left_null is W, right_null is V
    Eigen::SparseMatrix<double> m;
    RankStructure m_rank;
    [[nodiscard]] const std::vector<SparseVec>& w() const { return c.left_null; }
    [[nodiscard]] const std::vector<SparseVec>& v() const { return c.right_null; }
};

DaeStructure analyse_dae(const LinearDae& dae);

// A combination of equations that involves no derivative and no unknown C
// does not see (H V = 0): it fixes a combination of states, H z = h(t) (a
// capacitor voltage held by voltage sources, an inductor current forced by
// current sources). Differentiating it gives the equation that determines
// what the network alone cannot.
struct HiddenConstraint {
    SparseVec row;               // H, over the unknowns
    std::vector<RhsTerm> rhs;    // h(t)
    std::vector<int> equations;  // the equations it combines (for messages)
};

// The form the transient integrates: the MNA equations themselves where
// they have index <= 1 (every network with a capacitor or inductor at each
// state, nothing that fixes a state), else their index reduction by dummy
// derivatives. Each hidden constraint H z = h is differentiated, H z' = h',
// and for one state per constraint (a column of H with a nonsingular pivot)
// the derivative z_j' becomes an unknown of its own, w_j, while z_j becomes
// algebraic. The reduced system has index 1, the same solution on the
// original unknowns, and w_j = z_j' exactly; its extra right-hand sides are
// derivatives of the sources (exact: waveforms differentiate themselves).
class TransientForm {
public:
    // Throws SimulationError naming the equations and unknowns where the
    // network has no solution or no index-1 form.
    explicit TransientForm(const MnaSystem& system);

    [[nodiscard]] const LinearDae& dae() const { return reduced_ ? *reduced_ : system_.dae(); }
    [[nodiscard]] bool reduced() const { return reduced_ != nullptr; }
    [[nodiscard]] std::size_t original_size() const { return system_.size(); }
    [[nodiscard]] std::size_t size() const { return dae().size(); }
    // Right-hand sides of the rows past the MNA ones.
    [[nodiscard]] const std::vector<std::vector<RhsTerm>>& derived_rows() const { return derived_rows_; }
    // The highest source derivative the right-hand side needs (0 without reduction).
    [[nodiscard]] int highest_order() const { return highest_order_; }
    // For each unknown of the reduced system, the unknown holding its
    // derivative (a dummy derivative), or -1.
    [[nodiscard]] const std::vector<int>& dummy_of() const { return dummy_of_; }
    // True when no unknown of the form has a derivative: nothing to integrate.
    [[nodiscard]] bool stateless() const;

    [[nodiscard]] const DaeStructure& structure() const { return reduced_ ? final_ : original_; }
    // The MNA system's own structure and hidden constraints (the first
    // round), from which a state that a source forces to jump is computed.
    [[nodiscard]] const DaeStructure& original_structure() const { return original_; }
    [[nodiscard]] const std::vector<HiddenConstraint>& hidden() const { return hidden_; }
    // One line per reduction round, for --stats.
    [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }

private:
    const MnaSystem& system_;
    std::unique_ptr<LinearDae> reduced_;
    std::vector<std::vector<RhsTerm>> derived_rows_;
    int highest_order_ = 0;
    std::vector<int> dummy_of_;
    DaeStructure original_;
    DaeStructure final_;
    std::vector<HiddenConstraint> hidden_;
    std::vector<std::string> notes_;
};

}  // namespace gravelsim
