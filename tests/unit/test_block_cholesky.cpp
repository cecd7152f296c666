// The implicit seepage's preconditioner and conjugate gradients (block_cholesky.hpp), against
// what incomplete Cholesky is by definition, computed here with dense matrices: IC(0)'s
// L D L^T equals A on A's pattern, MIC(0)'s keeps A's row sums as well; the separator order
// keeps every block apart from the others; the solve reaches the tolerance of a direct
// solution, bit for bit on one thread and on two.
#include "ehm/seepage/block_cholesky.hpp"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>

using namespace ehm;

namespace {

// A symmetric M-matrix of the seepage's kind: a nx x ny lattice, partners within `reach`
// cells, positive pair weights varying by a factor 100 (permeability), a I + c L with a > 0
// (backward Euler; a = 0 with held rows for the steady form).
SparseMatrix lattice_matrix(int nx, int ny, int reach, double a, unsigned seed) {
    const int n = nx * ny;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> decade(-1, 1);
    std::vector<double> kappa(n);
    for (auto &k : kappa)
        k = std::pow(10.0, decade(rng));
    std::vector<Eigen::Triplet<double>> t;
    std::vector<double> diagonal(n, a);
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= nx || yy >= ny ||
                        dx * dx + dy * dy > reach * reach)
                        continue;
                    const int i = y * nx + x, j = yy * nx + xx;
                    const double w = 0.5 * (kappa[i] + kappa[j]) / (dx * dx + dy * dy);
                    t.emplace_back(i, j, -w);
                    diagonal[i] += w;
                }
    for (int i = 0; i < n; ++i)
        t.emplace_back(i, i, diagonal[i]);
    SparseMatrix m(n, n);
    m.setFromTriplets(t.begin(), t.end());
    m.makeCompressed();
    return m;
}

// P A P^T and L D L^T of the factor, dense.
struct Dense {
    Eigen::MatrixXd permuted, product;
};
Dense dense_of(const SparseMatrix &a, const BlockCholesky &ic) {
    const auto n = static_cast<int>(a.rows());
    const auto order = ic.order();
    const Eigen::MatrixXd full = Eigen::MatrixXd(Eigen::SparseMatrix<double>(a));
    Dense d;
    d.permuted.resize(n, n);
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c)
            d.permuted(r, c) = full(order[r], order[c]);
    Eigen::MatrixXd l = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd pivot(n);
    for (int r = 0; r < n; ++r) {
        const auto cols = ic.lower_columns(r);
        const auto vals = ic.lower_values(r);
        for (std::size_t e = 0; e < cols.size(); ++e)
            l(r, cols[e]) = vals[e];
        pivot[r] = ic.pivot(r);
    }
    d.product = l * pivot.asDiagonal() * l.transpose();
    return d;
}

} // namespace

TEST(BlockCholesky, IcZeroReproducesTheMatrixOnItsPattern) {
    const auto a = lattice_matrix(13, 11, 2, 0.3, 1);
    for (int min_rows : {1000, 40}) { // one block; three, with their separators
        BlockCholesky ic;
        ic.analyse(a, row_blocks(static_cast<std::int32_t>(a.rows()), min_rows), 0.0);
        EXPECT_EQ(ic.factorize(a), 0.0);
        const auto d = dense_of(a, ic);
        double largest = 0.0, off_pattern = 0.0;
        for (int r = 0; r < a.rows(); ++r)
            for (int c = 0; c < a.cols(); ++c) {
                if (d.permuted(r, c) != 0.0)
                    largest = std::max(largest, std::abs(d.product(r, c) - d.permuted(r, c)));
                else
                    off_pattern = std::max(off_pattern, std::abs(d.product(r, c)));
            }
        EXPECT_LT(largest, 1e-12 * d.permuted.diagonal().maxCoeff()) << min_rows;
        EXPECT_GT(off_pattern, 1e-3) << "the dropped fill shows outside the pattern";
    }
}

TEST(BlockCholesky, MicZeroKeepsTheRowSums) {
    const auto a = lattice_matrix(13, 11, 2, 0.3, 2);
    for (int min_rows : {1000, 40}) {
        BlockCholesky ic;
        ic.analyse(a, row_blocks(static_cast<std::int32_t>(a.rows()), min_rows), 1.0);
        EXPECT_EQ(ic.factorize(a), 0.0);
        const auto d = dense_of(a, ic);
        const Eigen::VectorXd difference = d.product.rowwise().sum() - d.permuted.rowwise().sum();
        EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-12 * d.permuted.diagonal().maxCoeff());
        // Off the diagonal, on the pattern, it is A as IC(0) is.
        double largest = 0.0;
        for (int r = 0; r < a.rows(); ++r)
            for (int c = 0; c < a.cols(); ++c)
                if (r != c && d.permuted(r, c) != 0.0)
                    largest = std::max(largest, std::abs(d.product(r, c) - d.permuted(r, c)));
        EXPECT_LT(largest, 1e-12 * d.permuted.diagonal().maxCoeff());
    }
}

TEST(BlockCholesky, BlocksMeetOnlyTheSeparator) {
    const auto a = lattice_matrix(20, 30, 3, 1.0, 3);
    const auto blocks = row_blocks(static_cast<std::int32_t>(a.rows()), 100); // 6 blocks
    ASSERT_EQ(blocks.size(), 7u);
    BlockCholesky ic;
    ic.analyse(a, blocks);
    const auto order = ic.order();
    const auto n = static_cast<std::int32_t>(a.rows());
    const std::int32_t separator = n - ic.separator_rows();
    // Each block boundary cuts the lattice between rows of 20 cells: the separator is the
    // 3 lattice rows of reach below each of the 5 boundaries.
    EXPECT_EQ(ic.separator_rows(), 5 * 3 * 20);
    std::vector<std::int32_t> block_at(n, -1); // the block of each position before the separator
    for (std::int32_t p = 0; p < separator; ++p)
        block_at[p] = static_cast<std::int32_t>(
            std::upper_bound(blocks.begin(), blocks.end(), order[p]) - blocks.begin() - 1);
    std::vector<std::int32_t> position(n);
    for (std::int32_t p = 0; p < n; ++p)
        position[order[p]] = p;
    for (std::int32_t p = 0; p < separator; ++p)
        for (SparseMatrix::InnerIterator e(a, order[p]); e; ++e) {
            const std::int32_t q = position[e.col()];
            EXPECT_TRUE(q >= separator || block_at[q] == block_at[p]) << p << " meets " << q;
        }
}

TEST(BlockCholesky, ConjugateGradientsReachTheDirectSolution) {
    const auto a = lattice_matrix(60, 50, 3, 1e-3, 4);
    const auto n = static_cast<std::int32_t>(a.rows());
    Eigen::VectorXd b(n);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto &v : b)
        v = u(rng);
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct{Eigen::SparseMatrix<double>(a)};
    const Eigen::VectorXd exact = direct.solve(b);
    std::vector<Eigen::VectorXd> solutions;
    std::vector<int> iterations;
    for (int min_rows : {100000, 1000}) { // one block; three
        BlockCholesky ic;
        ic.analyse(a, row_blocks(n, min_rows));
        ASSERT_EQ(ic.factorize(a), 0.0);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
        const auto report = block_conjugate_gradient(a, ic, std::span<const double>(b.data(), n),
                                                     std::span<double>(x.data(), n), 1e-10, 1000);
        ASSERT_TRUE(report.converged);
        EXPECT_LE(report.error, 1e-10);
        EXPECT_NEAR((b - a * x).norm() / b.norm(), report.error, 1e-12);
        EXPECT_LT((x - exact).norm(), 1e-7 * exact.norm()); // cond(A) ~ 1e3 here
        iterations.push_back(report.iterations);
    }
    // Far fewer than conjugate gradients with Jacobi's preconditioner (Eigen's) take.
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> jacobi;
    jacobi.setTolerance(1e-10);
    const Eigen::SparseMatrix<double> column_major(a); // the solver keeps a reference to it
    jacobi.compute(column_major);
    const Eigen::VectorXd y = jacobi.solve(b);
    ASSERT_EQ(jacobi.info(), Eigen::Success);
    EXPECT_LT(iterations[0], 0.4 * static_cast<double>(jacobi.iterations()));
    EXPECT_LT(iterations[1], 0.6 * static_cast<double>(jacobi.iterations()));
    RecordProperty("iterations", fmt::format("MIC(0) one block {}, three blocks {}, Jacobi {}",
                                             iterations[0], iterations[1], jacobi.iterations()));
}

TEST(BlockCholesky, TheIteratesAreTheSameOnOneThreadAndOnTwo) {
    const auto a = lattice_matrix(70, 60, 3, 0.01, 6);
    const auto n = static_cast<std::int32_t>(a.rows());
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    const int threads = omp_get_max_threads();
    std::vector<Eigen::VectorXd> x;
    for (int t : {1, 2}) {
        omp_set_num_threads(t);
        BlockCholesky ic;
        ic.analyse(a, row_blocks(n, 1000)); // four blocks
        ic.factorize(a);
        Eigen::VectorXd xt = Eigen::VectorXd::Constant(n, 0.5);
        block_conjugate_gradient(a, ic, std::span<const double>(b.data(), n),
                                 std::span<double>(xt.data(), n), 1e-12, 1000);
        x.push_back(xt);
    }
    omp_set_num_threads(threads);
    EXPECT_EQ((x[0] - x[1]).cwiseAbs().maxCoeff(), 0.0);
}

TEST(BlockCholesky, AMatrixThatIsNoMMatrixIsFactoredWithAShift) {
    // Kershaw's matrix (J. Comput. Phys. 26, 1978): symmetric positive definite, and IC(0) of
    // it meets a negative pivot (-5 at the last row). The shift lets it through, and the solve
    // still converges.
    const double k[4][4] = {{3, -2, 0, 2}, {-2, 3, -2, 0}, {0, -2, 3, -2}, {2, 0, -2, 3}};
    SparseMatrix a(4, 4);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (k[i][j] != 0.0)
                a.insert(i, j) = k[i][j];
    a.makeCompressed();
    const Eigen::MatrixXd dense = Eigen::MatrixXd(Eigen::SparseMatrix<double>(a));
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues()[0], 0.0);
    BlockCholesky ic;
    ic.analyse(a, row_blocks(4), 0.0);
    EXPECT_GT(ic.factorize(a), 0.0);
    for (int r = 0; r < 4; ++r)
        EXPECT_GT(ic.pivot(r), 0.0);
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(4, 1.0, 4.0), x = Eigen::VectorXd::Zero(4);
    const auto report = block_conjugate_gradient(a, ic, std::span<const double>(b.data(), 4),
                                                 std::span<double>(x.data(), 4), 1e-12, 100);
    EXPECT_TRUE(report.converged);
    EXPECT_LT((dense.llt().solve(b) - x).norm(), 1e-10 * x.norm());
}
