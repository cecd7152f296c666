#pragma once
// Incomplete Cholesky on a fixed pattern, ordered by blocks with a separator so that it is
// factored and applied in parallel, and the conjugate gradients it preconditions: the implicit
// seepage's symmetric form (Brookshaw's scheme, implicit_solver.hpp).
//  - The rows are cut into a fixed number of contiguous blocks (strips of the lattice), chosen
//    from the row count alone. A row with a partner in a later block is a separator row. The
//    factor is that of the matrix reordered as the blocks' other rows, block by block, then the
//    separator rows: a block's rows meet no other block's, so the blocks are factored and solved
//    at once, the separator after them (before them in the backward solve). The factor is the
//    same on any number of threads, and every dot product of the conjugate gradients is summed
//    block by block in block order, so the iterates are too.
//  - Modified incomplete Cholesky with no fill (MIC(0)): L D L^T on the pattern of A, the
//    dropped fill (relaxed) taken from the diagonal so that A's row sums are nearly kept. On
//    the coupled 4.2 sample, in one block, its conjugate gradients took 7,980 products where
//    IC(0) took 11,800 and Eigen's IncompleteCholesky (a threshold factor of the same size)
//    10,100 (bench/README.md).
//  - The pattern is analysed once; a factorisation after the operator's values change copies
//    them through a fixed map and factors in place, allocating nothing. Eigen's
//    IncompleteCholesky rebuilds its copy of the matrix and a linked list per column on every
//    factorisation: on the coupled 4.2 sample, refactored after every seepage step with breaks,
//    that was half of the seepage's time (bench/README.md).
//  - For the symmetric M-matrices of the seepage (positive pair weights, positive row sums:
//    I - dt L) the pivots stay positive. A non-positive pivot (a matrix that is not one) is met
//    by factoring again with a diagonal shift that doubles until it succeeds, as Eigen's
//    IncompleteCholesky does.
#include <Eigen/Sparse>

#include <cstdint>
#include <span>
#include <vector>

namespace ehm {

// 32-bit column indices: the solve is bound by memory traffic, and a rank holds < 2^31 entries.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, std::int32_t>;

// The blocks of n rows: at least `min_rows` rows each, at most `max_blocks`, of equal size but
// for round-off; a function of n alone. Each block boundary adds a separator (a few lattice
// rows) and iterations: on the 4.2 sample (17,298 rows) MIC(0) took 7,980 iterations with one
// block, 10,017 with two, 11,490 with four (bench/README.md).
std::vector<std::int32_t> row_blocks(std::int32_t n, std::int32_t min_rows = 8192,
                                     std::int32_t max_blocks = 16);

class BlockCholesky {
public:
    // The pattern of A (square, row major, sorted columns, a stored diagonal) and the order of
    // the factor from the blocks. `relaxation` in [0, 1] is the fraction of the dropped fill
    // taken from the diagonal: 0 is IC(0), 1 MIC(0).
    void analyse(const SparseMatrix &a, std::span<const std::int32_t> blocks,
                 double relaxation = 1.0);
    // L D L^T ~ P A P^T on that pattern, from A's current values (same pattern as analysed).
    // Returns the diagonal shift that was needed, as a fraction of the largest diagonal entry
    // (0 for an M-matrix).
    double factorize(const SparseMatrix &a);
    // z = P^T (L D L^T)^-1 P r.
    void solve(std::span<const double> r, std::span<double> z) const;

    [[nodiscard]] std::span<const std::int32_t> blocks() const { return blocks_; }
    // The factor's order: the row of A at each position (tests).
    [[nodiscard]] std::span<const std::int32_t> order() const { return order_; }
    [[nodiscard]] std::int32_t separator_rows() const {
        return static_cast<std::int32_t>(order_.size()) - part_.back();
    }
    // Row r of L (in the factor's order): columns and values below the diagonal, and d_r (tests).
    [[nodiscard]] std::span<const std::int32_t> lower_columns(std::int32_t r) const {
        return {lower_col_.data() + lower_start_[r],
                static_cast<std::size_t>(lower_start_[r + 1] - lower_start_[r])};
    }
    [[nodiscard]] std::span<const double> lower_values(std::int32_t r) const {
        return {lower_value_.data() + lower_start_[r],
                static_cast<std::size_t>(lower_start_[r + 1] - lower_start_[r])};
    }
    [[nodiscard]] double pivot(std::int32_t r) const { return pivot_[r]; }

private:
    // Rows [first, last) of the factor's order, marking columns in mark[column - base]
    // (columns below `split`) or mark[offset + column - split] (from it on); false at a
    // non-positive pivot.
    bool factor_rows(std::int32_t first, std::int32_t last, std::int32_t *mark, std::int32_t base,
                     std::int32_t split, std::int32_t offset, double shift);
    bool factor_part(std::size_t part, double shift);
    void load_part(std::size_t part, const double *values);
    void forward(std::int32_t first, std::int32_t last, double *y) const;
    void backward(std::int32_t first, std::int32_t last, double *y) const;

    double relaxation_ = 1.0;
    std::vector<std::int32_t> blocks_; // rows of A [blocks_[b], blocks_[b + 1])
    std::vector<std::int32_t> order_;  // the row of A at each position of the factor
    std::vector<std::int32_t> part_;   // positions: block b's rows from part_[b], the separator
                                       // from part_.back()
    std::vector<std::int32_t> start_, col_, diagonal_; // P A P^T, CSR by rows
    std::vector<double> value_;      // while factoring: L below the diagonal, D on it, D L^T above
    std::vector<std::int32_t> from_; // the entry of A each entry starts from
    std::vector<std::int32_t> mark_; // per part: its entry in the row being factored, or -1
    std::vector<std::int32_t> mark_start_;
    std::vector<std::int32_t> lower_start_, lower_col_; // L alone, for the solves
    std::vector<double> lower_value_, pivot_;
    mutable std::vector<double> work_;
};

struct CgReport {
    int iterations = 0;
    double error = 0.0; // |r| / |b| at the end
    bool converged = false;
};

// Preconditioned conjugate gradients for A x = b from the guess in x, until |r| <= tolerance |b|
// (the stopping rule of Eigen's ConjugateGradient). A's products are row by row; the dot
// products are summed by the preconditioner's blocks in block order.
CgReport block_conjugate_gradient(const SparseMatrix &a, const BlockCholesky &m,
                                  std::span<const double> b, std::span<double> x, double tolerance,
                                  int max_iterations);

} // namespace ehm
