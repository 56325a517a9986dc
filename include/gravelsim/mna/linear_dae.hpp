#pragma once
#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "gravelsim/circuit/stamp.hpp"

namespace gravelsim {

// A linear DAE  G z + C z' = b  with constant G and C on one fixed
// compressed-column pattern (G ∪ C), so a Jacobian G + cj*C is refilled
// slot by slot without any sorting, for dense and sparse solvers alike.
// The MNA equations of a network are one; the index-reduced form of a
// network that needs it (transient_form.hpp) is another.
class LinearDae {
public:
    LinearDae() = default;
    LinearDae(std::size_t size, const std::vector<MatrixEntry>& g_entries, const std::vector<MatrixEntry>& c_entries);

    [[nodiscard]] std::size_t size() const { return size_; }
    [[nodiscard]] const std::vector<int>& column_starts() const { return column_starts_; }
    [[nodiscard]] const std::vector<int>& row_indices() const { return row_indices_; }
    [[nodiscard]] const std::vector<double>& g_values() const { return g_values_; }
    [[nodiscard]] const std::vector<double>& c_values() const { return c_values_; }
    [[nodiscard]] std::size_t nonzeros() const { return row_indices_.size(); }
    // The same pattern by rows, columns ascending in each.
    [[nodiscard]] const std::vector<int>& row_starts() const { return row_starts_; }
    [[nodiscard]] const std::vector<int>& row_columns() const { return row_columns_; }
    [[nodiscard]] const std::vector<double>& row_g() const { return row_g_; }
    [[nodiscard]] const std::vector<double>& row_c() const { return row_c_; }

    // On entry r holds b; on return r = G z + C z' - b.
    void residual_from(std::span<const double> z, std::span<const double> zdot, std::span<double> r) const;
    // 1 where z_i' appears in the equations (a differential unknown), 0 where algebraic.
    [[nodiscard]] const std::vector<double>& differential() const { return differential_; }

    [[nodiscard]] Eigen::SparseMatrix<double> g_matrix() const;
    [[nodiscard]] Eigen::SparseMatrix<double> c_matrix() const;

private:
    std::size_t size_ = 0;
    std::vector<int> column_starts_{0};
    std::vector<int> row_indices_;
    std::vector<double> g_values_;
    std::vector<double> c_values_;
    std::vector<int> row_starts_{0};
    std::vector<int> row_columns_;
    std::vector<double> row_g_;
    std::vector<double> row_c_;
    std::vector<double> differential_;
};

}  // namespace gravelsim
