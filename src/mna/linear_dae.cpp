#include "gravelsim/mna/linear_dae.hpp"

#include <algorithm>

namespace gravelsim {

LinearDae::LinearDae(std::size_t size, const std::vector<MatrixEntry>& g_entries,
                     const std::vector<MatrixEntry>& c_entries)
    : size_(size) {
    // Pattern: every (row, col) touched by G or C, sorted by column then row.
    std::vector<std::pair<int, int>> positions;
    positions.reserve(g_entries.size() + c_entries.size());
    for (const auto& m : g_entries) positions.emplace_back(m.col, m.row);
    for (const auto& m : c_entries) positions.emplace_back(m.col, m.row);
    std::sort(positions.begin(), positions.end());
    positions.erase(std::unique(positions.begin(), positions.end()), positions.end());

    column_starts_.assign(size_ + 1, 0);
    row_indices_.reserve(positions.size());
    for (const auto& [col, row] : positions) {
        ++column_starts_[static_cast<std::size_t>(col) + 1];
        row_indices_.push_back(row);
    }
    for (std::size_t j = 0; j < size_; ++j) column_starts_[j + 1] += column_starts_[j];

    auto slot_of = [&](int row, int col) {
        auto begin = row_indices_.begin() + column_starts_[static_cast<std::size_t>(col)];
        auto end = row_indices_.begin() + column_starts_[static_cast<std::size_t>(col) + 1];
        return static_cast<std::size_t>(std::lower_bound(begin, end, row) - row_indices_.begin());
    };
    g_values_.assign(row_indices_.size(), 0.0);
    c_values_.assign(row_indices_.size(), 0.0);
    for (const auto& m : g_entries) g_values_[slot_of(m.row, m.col)] += m.value;
    for (const auto& m : c_entries) c_values_[slot_of(m.row, m.col)] += m.value;

    // The residual runs by rows: each entry of r is written once, from
    // contiguous slots, instead of scattered updates column by column. The
    // columns of a row come in ascending order, the order in which the
    // column-wise loop added them, so r is the same to the last bit.
    row_starts_.assign(size_ + 1, 0);
    for (int row : row_indices_) ++row_starts_[static_cast<std::size_t>(row) + 1];
    for (std::size_t i = 0; i < size_; ++i) row_starts_[i + 1] += row_starts_[i];
    row_columns_.resize(row_indices_.size());
    row_g_.resize(row_indices_.size());
    row_c_.resize(row_indices_.size());
    std::vector<int> next(row_starts_.begin(), row_starts_.end() - 1);
    for (std::size_t j = 0; j < size_; ++j) {
        for (int s = column_starts_[j]; s < column_starts_[j + 1]; ++s) {
            const auto slot = static_cast<std::size_t>(s);
            const auto k = static_cast<std::size_t>(next[static_cast<std::size_t>(row_indices_[slot])]++);
            row_columns_[k] = static_cast<int>(j);
            row_g_[k] = g_values_[slot];
            row_c_[k] = c_values_[slot];
        }
    }

    differential_.assign(size_, 0.0);
    for (std::size_t j = 0; j < size_; ++j) {
        for (int s = column_starts_[j]; s < column_starts_[j + 1]; ++s) {
            if (c_values_[static_cast<std::size_t>(s)] != 0.0) differential_[j] = 1.0;
        }
    }
}

void LinearDae::residual_from(std::span<const double> x, std::span<const double> xdot, std::span<double> r) const {
    const int* columns = row_columns_.data();
    const double* g = row_g_.data();
    const double* c = row_c_.data();
    for (std::size_t i = 0; i < size_; ++i) {
        double v = -r[i];
        for (int k = row_starts_[i]; k < row_starts_[i + 1]; ++k) {
            const auto j = static_cast<std::size_t>(columns[k]);
            v += g[k] * x[j] + c[k] * xdot[j];
        }
        r[i] = v;
    }
}

namespace {
Eigen::SparseMatrix<double> on_pattern(std::size_t n, const std::vector<int>& starts, const std::vector<int>& rows,
                                       const std::vector<double>& values) {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(values.size());
    for (std::size_t j = 0; j < n; ++j) {
        for (int s = starts[j]; s < starts[j + 1]; ++s) {
            auto slot = static_cast<std::size_t>(s);
            if (values[slot] != 0.0) triplets.emplace_back(rows[slot], static_cast<int>(j), values[slot]);
        }
    }
    Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    m.setFromTriplets(triplets.begin(), triplets.end());
    return m;
}
}  // namespace

Eigen::SparseMatrix<double> LinearDae::g_matrix() const { return on_pattern(size_, column_starts_, row_indices_, g_values_); }
Eigen::SparseMatrix<double> LinearDae::c_matrix() const { return on_pattern(size_, column_starts_, row_indices_, c_values_); }

}  // namespace gravelsim
