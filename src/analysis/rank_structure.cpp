#include "rank_structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <fmt/format.h>

namespace gravelsim {
namespace {

constexpr Eigen::Index dense_block_limit = 400;
constexpr Eigen::Index largest_singular_block = 3000;

class Components {
public:
    explicit Components(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
    std::size_t find(std::size_t i) {
        while (parent_[i] != i) {
            parent_[i] = parent_[parent_[i]];
            i = parent_[i];
        }
        return i;
    }
    void unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent_[a] = b;
    }

private:
    std::vector<std::size_t> parent_;
};

struct Block {
    std::vector<int> rows, cols;
};

// Entries of a null vector within 1e-13 of its largest are rounding: zero
// them so that sparsity (and exact zeros on unrelated unknowns) survive.
SparseVec cleaned(const std::vector<int>& index, const Eigen::VectorXd& v) {
    const double largest = v.cwiseAbs().maxCoeff();
    SparseVec out;
    if (largest == 0.0) return out;
    for (Eigen::Index i = 0; i < v.size(); ++i)
        if (std::abs(v[i]) > 1e-13 * largest) out.emplace_back(index[static_cast<std::size_t>(i)], v[i] / largest);
    std::sort(out.begin(), out.end());
    return out;
}

// Null vectors of network matrices are mostly exact small combinations (a
// cutset's node equations, the nodes a floating group moves together),
// which the equilibrated LU finds only to the relative accuracy its scales
// allow: beside a pivot 6e5 times smaller an entry of 1 came out 1 + 6e-11
// (difftest seed 91108: 40 uF and 70 pF in a loop with a source), and the
// coupling that left in the combined equations hid an index-2 constraint.
// An entry (of the vector scaled to largest 1) within 1e-8 of a multiple of
// 1/64 is put on it, where the vector stays as much a null vector of `m`
// (m v = 0) as computed.
Eigen::VectorXd snapped(const Eigen::MatrixXd& m, const Eigen::VectorXd& computed) {
    const double largest = computed.cwiseAbs().maxCoeff();
    if (!(largest > 0.0)) return computed;
    const Eigen::VectorXd v = computed / largest;
    Eigen::VectorXd s = v;
    bool moved = false;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        const double on_grid = std::round(v[i] * 64.0) / 64.0;
        if (on_grid != v[i] && std::abs(on_grid - v[i]) <= 1e-8) {
            s[i] = on_grid;
            moved = true;
        }
    }
    if (!moved) return v;
    const double magnitude = (m.cwiseAbs() * s.cwiseAbs()).maxCoeff();
    const double rounding = 64.0 * std::numeric_limits<double>::epsilon() * static_cast<double>(m.cols()) * magnitude;
    const double before = (m * v).cwiseAbs().maxCoeff();
    return (m * s).cwiseAbs().maxCoeff() <= std::max(before, rounding) ? s : v;
}

void analyse_dense(const Eigen::MatrixXd& block, const Block& where, RankStructure& out) {
    const Eigen::Index r = block.rows(), c = block.cols();
    Eigen::VectorXd row_scale(r), col_scale(c);
    Eigen::MatrixXd scaled = block;
    for (Eigen::Index i = 0; i < r; ++i) {
        double m = scaled.row(i).cwiseAbs().maxCoeff();
        row_scale[i] = m > 0 ? 1.0 / m : 1.0;
        scaled.row(i) *= row_scale[i];
    }
    for (Eigen::Index j = 0; j < c; ++j) {
        double m = scaled.col(j).cwiseAbs().maxCoeff();
        col_scale[j] = m > 0 ? 1.0 / m : 1.0;
        scaled.col(j) *= col_scale[j];
    }
    const double threshold = 64.0 * std::numeric_limits<double>::epsilon() * static_cast<double>(std::max(r, c));
    Eigen::FullPivLU<Eigen::MatrixXd> lu(scaled);
    lu.setThreshold(threshold);
    Eigen::FullPivLU<Eigen::MatrixXd> lu_t(scaled.transpose());
    lu_t.setThreshold(threshold);
    const Eigen::Index rank = lu.rank();
    if (lu_t.rank() != rank)
        throw RankError(fmt::format("the rank of a {}x{} block is numerically ambiguous", r, c));
    // P B Q = L U: row i of B lands at position P(i), column Q(k) of B at position k.
    const auto& p = lu.permutationP().indices();
    const auto& q = lu.permutationQ().indices();
    std::vector<int> row_at(static_cast<std::size_t>(r));
    for (Eigen::Index i = 0; i < r; ++i) row_at[static_cast<std::size_t>(p[i])] = static_cast<int>(i);
    for (Eigen::Index k = 0; k < rank; ++k) {
        out.pivot_rows.push_back(where.rows[static_cast<std::size_t>(row_at[static_cast<std::size_t>(k)])]);
        out.pivot_cols.push_back(where.cols[static_cast<std::size_t>(q[k])]);
    }
    if (rank < c) {
        Eigen::MatrixXd kernel = lu.kernel();
        for (Eigen::Index k = 0; k < kernel.cols(); ++k)
            out.right_null.push_back(cleaned(where.cols, snapped(block, col_scale.cwiseProduct(kernel.col(k)))));
    }
    if (rank < r) {
        Eigen::MatrixXd kernel = lu_t.kernel();
        for (Eigen::Index k = 0; k < kernel.cols(); ++k)
            out.left_null.push_back(
                cleaned(where.rows, snapped(block.transpose(), row_scale.cwiseProduct(kernel.col(k)))));
    }
}

// A large square block: a sparse LU that succeeds and does not amplify a
// unit right-hand side beyond 1e12 (after equilibration) is nonsingular.
bool sparse_nonsingular(const Eigen::SparseMatrix<double>& block) {
    Eigen::SparseMatrix<double> scaled = block;
    Eigen::VectorXd row_max = Eigen::VectorXd::Zero(scaled.rows());
    for (Eigen::Index k = 0; k < scaled.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(scaled, k); it; ++it)
            row_max[it.row()] = std::max(row_max[it.row()], std::abs(it.value()));
    for (Eigen::Index k = 0; k < scaled.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(scaled, k); it; ++it) it.valueRef() /= row_max[it.row()];
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(scaled);
    if (lu.info() != Eigen::Success) return false;
    Eigen::VectorXd ones = Eigen::VectorXd::Ones(scaled.rows());
    Eigen::VectorXd x = lu.solve(ones);
    if (lu.info() != Eigen::Success || !x.allFinite()) return false;
    if (x.cwiseAbs().maxCoeff() > 1e12) return false;
    return (scaled * x - ones).cwiseAbs().maxCoeff() < 1e-8;
}

}  // namespace

RankStructure analyse_rank(const Eigen::SparseMatrix<double>& m) {
    const auto rows = static_cast<std::size_t>(m.rows());
    const auto cols = static_cast<std::size_t>(m.cols());
    Components components(rows + cols);
    std::vector<bool> row_used(rows, false), col_used(cols, false);
    for (Eigen::Index k = 0; k < m.outerSize(); ++k) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(m, k); it; ++it) {
            if (it.value() == 0.0) continue;
            const auto i = static_cast<std::size_t>(it.row());
            const auto j = static_cast<std::size_t>(it.col());
            row_used[i] = col_used[j] = true;
            components.unite(i, rows + j);
        }
    }
    RankStructure out;
    std::vector<int> block_of(rows + cols, -1);
    std::vector<Block> blocks;
    auto block_for = [&](std::size_t node) -> Block& {
        std::size_t root = components.find(node);
        if (block_of[root] < 0) {
            block_of[root] = static_cast<int>(blocks.size());
            blocks.emplace_back();
        }
        return blocks[static_cast<std::size_t>(block_of[root])];
    };
    for (std::size_t i = 0; i < rows; ++i) {
        if (row_used[i]) block_for(i).rows.push_back(static_cast<int>(i));
        else out.left_null.push_back({{static_cast<int>(i), 1.0}});
    }
    for (std::size_t j = 0; j < cols; ++j) {
        if (col_used[j]) block_for(rows + j).cols.push_back(static_cast<int>(j));
        else out.right_null.push_back({{static_cast<int>(j), 1.0}});
    }
    // Local indices of each row and column within its block.
    std::vector<int> local_row(rows, -1), local_col(cols, -1);
    for (const Block& b : blocks) {
        for (std::size_t k = 0; k < b.rows.size(); ++k) local_row[static_cast<std::size_t>(b.rows[k])] = static_cast<int>(k);
        for (std::size_t k = 0; k < b.cols.size(); ++k) local_col[static_cast<std::size_t>(b.cols[k])] = static_cast<int>(k);
    }
    std::vector<std::vector<Eigen::Triplet<double>>> entries(blocks.size());
    for (Eigen::Index k = 0; k < m.outerSize(); ++k) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(m, k); it; ++it) {
            if (it.value() == 0.0) continue;
            const auto i = static_cast<std::size_t>(it.row());
            auto& list = entries[static_cast<std::size_t>(block_of[components.find(i)])];
            list.emplace_back(local_row[i], local_col[static_cast<std::size_t>(it.col())], it.value());
        }
    }
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        const Block& block = blocks[b];
        const auto r = static_cast<Eigen::Index>(block.rows.size());
        const auto c = static_cast<Eigen::Index>(block.cols.size());
        if (r == 1 && c == 1) {
            out.pivot_rows.push_back(block.rows[0]);
            out.pivot_cols.push_back(block.cols[0]);
            continue;
        }
        if (std::max(r, c) > dense_block_limit) {
            Eigen::SparseMatrix<double> sparse(r, c);
            sparse.setFromTriplets(entries[b].begin(), entries[b].end());
            if (r == c && sparse_nonsingular(sparse)) {
                out.pivot_rows.insert(out.pivot_rows.end(), block.rows.begin(), block.rows.end());
                out.pivot_cols.insert(out.pivot_cols.end(), block.cols.begin(), block.cols.end());
                continue;
            }
            if (std::max(r, c) > largest_singular_block)
                throw RankError(fmt::format("a coupled block of {}x{} equations is singular or rectangular, and "
                                            "blocks above {} are not analysed",
                                            r, c, largest_singular_block));
        }
        Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(r, c);
        for (const auto& t : entries[b]) dense(t.row(), t.col()) += t.value();
        analyse_dense(dense, block, out);
    }
    for (auto& v : out.left_null) std::sort(v.begin(), v.end());
    for (auto& v : out.right_null) std::sort(v.begin(), v.end());
    return out;
}

}  // namespace gravelsim
