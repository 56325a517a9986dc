#pragma once
#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/mna/linear_dae.hpp"

namespace gravelsim {

// The assembled linear network  G x + C x' = B(t): the elements' stamps as
// a LinearDae, and the elements that add source terms B(t).
class MnaSystem {
public:
    explicit MnaSystem(const Circuit& circuit);

    [[nodiscard]] const Circuit& circuit() const { return circuit_; }
    [[nodiscard]] const LinearDae& dae() const { return dae_; }
    [[nodiscard]] std::size_t size() const { return dae_.size(); }

    // Compressed-column pattern of G ∪ C and the values of each on it.
    [[nodiscard]] const std::vector<int>& column_starts() const { return dae_.column_starts(); }
    [[nodiscard]] const std::vector<int>& row_indices() const { return dae_.row_indices(); }
    [[nodiscard]] const std::vector<double>& g_values() const { return dae_.g_values(); }
    [[nodiscard]] const std::vector<double>& c_values() const { return dae_.c_values(); }
    [[nodiscard]] std::size_t nonzeros() const { return dae_.nonzeros(); }

    // B(t), or its time derivative of order ctx.derivative, overwriting `b`.
    void sources(const SourceContext& ctx, std::span<double> b) const;
    // r = G x + C x' - B(t).
    void residual(const SourceContext& ctx, std::span<const double> x, std::span<const double> xdot,
                  std::span<double> r) const;
    // 1 where x_i' appears in the equations (a differential unknown), 0 where algebraic.
    [[nodiscard]] const std::vector<double>& differential() const { return dae_.differential(); }
    // Sorted, de-duplicated source breakpoints in (tstart, tstop).
    [[nodiscard]] std::vector<double> breakpoints(double tstart, double tstop) const;

    // The elements with a nonlinear part, which the analyses evaluate at
    // every Newton iteration; empty for a linear network (the fast path).
    [[nodiscard]] const std::vector<const Element*>& nonlinear_elements() const { return nonlinear_; }
    [[nodiscard]] bool is_nonlinear() const { return !nonlinear_.empty(); }

    [[nodiscard]] Eigen::SparseMatrix<double> g_matrix() const { return dae_.g_matrix(); }
    [[nodiscard]] Eigen::SparseMatrix<double> c_matrix() const { return dae_.c_matrix(); }

private:
    const Circuit& circuit_;
    std::vector<const Element*> sourcing_;  // filled while dae_ is stamped, so declared first
    std::vector<const Element*> nonlinear_;
    LinearDae dae_;
};

}  // namespace gravelsim
