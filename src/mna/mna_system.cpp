#include "gravelsim/mna/mna_system.hpp"

#include <algorithm>
#include <cmath>

namespace gravelsim {

MnaSystem::MnaSystem(const Circuit& circuit) : circuit_(circuit), size_(circuit.unknown_count()) {
    Stamper stamper;
    for (const auto& e : circuit.elements()) {
        e->stamp(stamper);
        if (e->has_sources()) sourcing_.push_back(e.get());
    }
    // Pattern: every (row, col) touched by G or C, sorted by column then row.
    std::vector<std::pair<int, int>> positions;
    positions.reserve(stamper.g_entries().size() + stamper.c_entries().size());
    for (const auto& m : stamper.g_entries()) positions.emplace_back(m.col, m.row);
    for (const auto& m : stamper.c_entries()) positions.emplace_back(m.col, m.row);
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
    for (const auto& m : stamper.g_entries()) g_values_[slot_of(m.row, m.col)] += m.value;
    for (const auto& m : stamper.c_entries()) c_values_[slot_of(m.row, m.col)] += m.value;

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

void MnaSystem::sources(const SourceContext& ctx, std::span<double> b) const {
    std::fill(b.begin(), b.end(), 0.0);
    SourceVector vector(b);
    for (const Element* e : sourcing_) e->add_sources(ctx, vector);
}

void MnaSystem::residual(const SourceContext& ctx, std::span<const double> x, std::span<const double> xdot,
                         std::span<double> r) const {
    sources(ctx, r);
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

std::vector<double> MnaSystem::breakpoints(double tstart, double tstop) const {
    std::vector<double> all;
    for (const auto& e : circuit_.elements()) e->add_breakpoints(tstart, tstop, all);
    std::sort(all.begin(), all.end());
    const double merge = 1e-12 * std::max(std::abs(tstop), 1e-300);
    std::vector<double> unique;
    for (double t : all) {
        if (t <= tstart + merge || t >= tstop - merge) continue;
        if (!unique.empty() && t - unique.back() <= merge) continue;
        unique.push_back(t);
    }
    return unique;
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

Eigen::SparseMatrix<double> MnaSystem::g_matrix() const { return on_pattern(size_, column_starts_, row_indices_, g_values_); }
Eigen::SparseMatrix<double> MnaSystem::c_matrix() const { return on_pattern(size_, column_starts_, row_indices_, c_values_); }

}  // namespace gravelsim
