#pragma once
// Internal to the transient analysis.
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

namespace gravelsim {

// A sparse vector: (index, value) pairs, indices ascending.
using SparseVec = std::vector<std::pair<int, double>>;

// The rank structure of a (rectangular) matrix M: a nonsingular square
// submatrix M[pivot_rows, pivot_cols] of the size of its rank, and bases of
// its left (w^T M = 0) and right (M v = 0) null spaces.
struct RankStructure {
    std::vector<int> pivot_rows, pivot_cols;
    std::vector<SparseVec> left_null;
    std::vector<SparseVec> right_null;
    [[nodiscard]] std::size_t rank() const { return pivot_rows.size(); }
};

// Thrown where a rank cannot be decided (a huge singular block, or two
// factorisations disagreeing); the message says which block.
class RankError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The matrix falls apart into independent blocks (the connected components
// of its rows and columns through its nonzeros): an empty row or column is
// a null vector by itself, a 1x1 block is a pivot, and every other block is
// equilibrated (rows, then columns, to a largest entry of 1) and factorised
// with full pivoting, densely where small. Networks keep these blocks small
// (a node's capacitors, a loop of sources), so the analysis costs about
// O(nonzeros) even for a chain of 10^5 masses. A rank decision treats a
// pivot below 64 eps max(rows, cols) of the largest as zero: the cancellations
// that make MNA matrices singular (the capacitances of a floating node
// summing to zero) are exact up to rounding.
RankStructure analyse_rank(const Eigen::SparseMatrix<double>& m);

}  // namespace gravelsim
