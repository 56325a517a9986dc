#pragma once
#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "gravelsim/circuit/circuit.hpp"

namespace gravelsim {

// The assembled linear network  G x + C x' = B(t).
// G and C share one fixed compressed-column pattern, so a Jacobian
// G + cj*C is refilled slot by slot without any sorting, for dense and
// sparse solvers alike.
class MnaSystem {
public:
    explicit MnaSystem(const Circuit& circuit);

    [[nodiscard]] const Circuit& circuit() const { return circuit_; }
    [[nodiscard]] std::size_t size() const { return size_; }

    // Compressed-column pattern of G ∪ C and the values of each on it.
    [[nodiscard]] const std::vector<int>& column_starts() const { return column_starts_; }
    [[nodiscard]] const std::vector<int>& row_indices() const { return row_indices_; }
    [[nodiscard]] const std::vector<double>& g_values() const { return g_values_; }
    [[nodiscard]] const std::vector<double>& c_values() const { return c_values_; }
    [[nodiscard]] std::size_t nonzeros() const { return row_indices_.size(); }

    // B(t), overwriting `b`.
    void sources(const SourceContext& ctx, std::span<double> b) const;
    // r = G x + C x' - B(t).
    void residual(const SourceContext& ctx, std::span<const double> x, std::span<const double> xdot,
                  std::span<double> r) const;
    // 1 where x_i' appears in the equations (a differential unknown), 0 where algebraic.
    [[nodiscard]] const std::vector<double>& differential() const { return differential_; }
    // Sorted, de-duplicated source breakpoints in (tstart, tstop).
    [[nodiscard]] std::vector<double> breakpoints(double tstart, double tstop) const;

    [[nodiscard]] Eigen::SparseMatrix<double> g_matrix() const;
    [[nodiscard]] Eigen::SparseMatrix<double> c_matrix() const;

private:
    const Circuit& circuit_;
    std::size_t size_;
    std::vector<int> column_starts_;
    std::vector<int> row_indices_;
    std::vector<double> g_values_;
    std::vector<double> c_values_;
    // The same pattern by rows (columns ascending in each), for the residual.
    std::vector<int> row_starts_;
    std::vector<int> row_columns_;
    std::vector<double> row_g_;
    std::vector<double> row_c_;
    std::vector<double> differential_;
    std::vector<const Element*> sourcing_;
};

}  // namespace gravelsim
