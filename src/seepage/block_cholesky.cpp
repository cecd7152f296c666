#include "ehm/seepage/block_cholesky.hpp"

#include "ehm/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehm {

std::vector<std::int32_t> row_blocks(std::int32_t n, std::int32_t min_rows,
                                     std::int32_t max_blocks) {
    const std::int32_t count = std::clamp(n / std::max(min_rows, 1), 1, std::max(max_blocks, 1));
    std::vector<std::int32_t> blocks(count + 1);
    for (std::int32_t b = 0; b <= count; ++b)
        blocks[b] = static_cast<std::int32_t>(static_cast<std::int64_t>(n) * b / count);
    return blocks;
}

void BlockCholesky::analyse(const SparseMatrix &a, std::span<const std::int32_t> blocks,
                            double relaxation) {
    const std::int32_t n = static_cast<std::int32_t>(a.rows());
    if (a.cols() != n || blocks.size() < 2 || blocks.front() != 0 || blocks.back() != n)
        throw RunError("incomplete Cholesky: the blocks do not cover the square matrix's rows");
    relaxation_ = relaxation;
    blocks_.assign(blocks.begin(), blocks.end());
    const auto count = blocks_.size() - 1;
    const auto *outer = a.outerIndexPtr();
    const auto *inner = a.innerIndexPtr();
    std::vector<std::int32_t> block_of(n);
    for (std::size_t b = 0; b < count; ++b)
        std::fill(block_of.begin() + blocks_[b], block_of.begin() + blocks_[b + 1],
                  static_cast<std::int32_t>(b));
    // Of two rows in different blocks that share an entry (either way round), the one in the
    // earlier block is a separator row: a block's other rows then meet only their own block
    // and the separator.
    std::vector<std::uint8_t> separator(n, 0);
    for (std::int32_t i = 0; i < n; ++i)
        for (auto e = outer[i]; e < outer[i + 1]; ++e)
            if (const std::int32_t j = inner[e]; block_of[j] != block_of[i])
                separator[block_of[j] < block_of[i] ? j : i] = 1;
    order_.clear(), part_.clear();
    for (std::size_t b = 0; b < count; ++b) {
        part_.push_back(static_cast<std::int32_t>(order_.size()));
        for (std::int32_t i = blocks_[b]; i < blocks_[b + 1]; ++i)
            if (!separator[i])
                order_.push_back(i);
    }
    part_.push_back(static_cast<std::int32_t>(order_.size()));
    for (std::int32_t i = 0; i < n; ++i)
        if (separator[i])
            order_.push_back(i);
    std::vector<std::int32_t> position(n);
    for (std::int32_t r = 0; r < n; ++r)
        position[order_[r]] = r;
    // P A P^T, its columns sorted.
    start_.assign(n + 1, 0);
    diagonal_.assign(n, -1);
    col_.clear(), from_.clear();
    std::vector<std::pair<std::int32_t, std::int32_t>> row;
    for (std::int32_t r = 0; r < n; ++r) {
        const std::int32_t i = order_[r];
        row.clear();
        for (auto e = outer[i]; e < outer[i + 1]; ++e)
            row.emplace_back(position[inner[e]], static_cast<std::int32_t>(e));
        std::sort(row.begin(), row.end());
        for (const auto &[c, e] : row) {
            if (c == r)
                diagonal_[r] = static_cast<std::int32_t>(col_.size());
            col_.push_back(c), from_.push_back(e);
        }
        if (diagonal_[r] < 0)
            throw RunError("incomplete Cholesky: a row of the matrix has no stored diagonal entry");
        start_[r + 1] = static_cast<std::int32_t>(col_.size());
    }
    value_.assign(col_.size(), 0.0);
    // Markers: a block's columns are its own positions and the separator's; the separator's
    // columns are any.
    const std::int32_t separator_size = n - part_.back();
    mark_start_.assign(1, 0);
    for (std::size_t b = 0; b < count; ++b)
        mark_start_.push_back(mark_start_.back() + (part_[b + 1] - part_[b]) + separator_size);
    mark_start_.push_back(mark_start_.back() + n);
    mark_.assign(mark_start_.back(), -1);
    lower_start_.assign(n + 1, 0);
    for (std::int32_t r = 0; r < n; ++r)
        lower_start_[r + 1] = lower_start_[r] + (diagonal_[r] - start_[r]);
    lower_col_.resize(lower_start_[n]);
    for (std::int32_t r = 0; r < n; ++r)
        std::copy(col_.begin() + start_[r], col_.begin() + diagonal_[r],
                  lower_col_.begin() + lower_start_[r]);
    lower_value_.assign(lower_start_[n], 0.0);
    pivot_.assign(n, 0.0);
    work_.assign(n, 0.0);
}

bool BlockCholesky::factor_rows(std::int32_t first, std::int32_t last, std::int32_t *mark,
                                std::int32_t base, std::int32_t split, std::int32_t offset,
                                double shift) {
    auto slot = [&](std::int32_t c) -> std::int32_t & {
        return c < split ? mark[c - base] : mark[offset + (c - split)];
    };
    // Row by row (the IKJ order of incomplete LU): row r takes away l_rk times row k for each
    // k < r of its pattern in increasing order, l_rk = a_rk / d_k. An update that falls outside
    // the pattern is dropped and, times the relaxation, taken from the diagonal instead (MIC:
    // L D L^T keeps A's row sums). For a symmetric A the lower part is L (the upper part,
    // D L^T, is used only while factoring).
    for (std::int32_t r = first; r < last; ++r) {
        const std::int32_t diagonal = diagonal_[r];
        for (auto e = start_[r]; e < start_[r + 1]; ++e)
            slot(col_[e]) = e;
        value_[diagonal] += shift;
        for (auto e = start_[r]; e < diagonal; ++e) {
            const std::int32_t k = col_[e];
            const double l = value_[e] / value_[diagonal_[k]];
            value_[e] = l;
            for (auto f = diagonal_[k] + 1; f < start_[k + 1]; ++f) {
                if (const std::int32_t m = slot(col_[f]); m >= 0)
                    value_[m] -= l * value_[f];
                else
                    value_[diagonal] -= relaxation_ * l * value_[f];
            }
        }
        for (auto e = start_[r]; e < start_[r + 1]; ++e)
            slot(col_[e]) = -1;
        if (!(value_[diagonal] > 0.0))
            return false;
    }
    return true;
}

bool BlockCholesky::factor_part(std::size_t part, double shift) {
    const auto n = static_cast<std::int32_t>(order_.size());
    std::int32_t *mark = mark_.data() + mark_start_[part];
    const bool separator = part + 1 == part_.size();
    const std::int32_t first = part_[part], last = separator ? n : part_[part + 1];
    const bool ok = separator
                        ? factor_rows(first, last, mark, 0, n, 0, shift)
                        : factor_rows(first, last, mark, first, part_.back(), last - first, shift);
    if (ok)
        for (std::int32_t r = first; r < last; ++r) {
            std::copy(value_.begin() + start_[r], value_.begin() + diagonal_[r],
                      lower_value_.begin() + lower_start_[r]);
            pivot_[r] = value_[diagonal_[r]];
        }
    return ok;
}

void BlockCholesky::load_part(std::size_t part, const double *values) {
    const std::int32_t last =
        part + 1 == part_.size() ? static_cast<std::int32_t>(order_.size()) : part_[part + 1];
    for (auto e = start_[part_[part]]; e < start_[last]; ++e)
        value_[e] = values[from_[e]];
}

double BlockCholesky::factorize(const SparseMatrix &a) {
    const double *values = a.valuePtr();
    const auto parts = static_cast<std::int32_t>(part_.size());
    std::vector<double> shifts(parts, 0.0);
    // The blocks at once, then the separator, which reads their rows. A shift of the diagonal
    // that doubles until the pivots stay positive where the matrix is not an M-matrix.
    auto factor = [&](std::int32_t part) {
        load_part(part, values);
        const std::int32_t first = part_[part];
        const std::int32_t last =
            part + 1 == parts ? static_cast<std::int32_t>(order_.size()) : part_[part + 1];
        double largest = 0.0;
        for (std::int32_t r = first; r < last; ++r)
            largest = std::max(largest, std::abs(value_[diagonal_[r]]));
        for (double fraction = 0.0; !factor_part(part, fraction * largest);
             fraction = fraction == 0.0 ? 1e-3 : 2.0 * fraction) {
            if (fraction > 1e6 || !(largest > 0.0)) {
                shifts[part] = std::numeric_limits<double>::infinity();
                break;
            }
            load_part(part, values);
            shifts[part] = fraction == 0.0 ? 1e-3 : 2.0 * fraction;
        }
    };
#pragma omp parallel for schedule(static)
    for (std::int32_t part = 0; part < parts - 1; ++part)
        factor(part);
    factor(parts - 1);
    const double shift = *std::max_element(shifts.begin(), shifts.end());
    if (!std::isfinite(shift))
        throw RunError("seepage: the incomplete Cholesky factorisation failed (a diagonal entry "
                       "that is not positive)");
    return shift;
}

void BlockCholesky::forward(std::int32_t first, std::int32_t last, double *y) const {
    for (std::int32_t r = first; r < last; ++r) { // L y = P r, L unit lower
        double s = y[r];
        for (auto e = lower_start_[r]; e < lower_start_[r + 1]; ++e)
            s -= lower_value_[e] * y[lower_col_[e]];
        y[r] = s;
    }
}

void BlockCholesky::backward(std::int32_t first, std::int32_t last, double *y) const {
    for (std::int32_t r = last - 1; r >= first; --r) { // L^T x = w, by columns of L
        const double x = y[r];
        for (auto e = lower_start_[r]; e < lower_start_[r + 1]; ++e)
            y[lower_col_[e]] -= lower_value_[e] * x;
    }
}

void BlockCholesky::solve(std::span<const double> r, std::span<double> z) const {
    const auto n = static_cast<std::int32_t>(order_.size());
    const auto blocks = static_cast<std::int32_t>(part_.size()) - 1;
    const std::int32_t separator = part_.back();
    double *y = work_.data();
    // The blocks at once, then the separator; backwards, the separator first.
#pragma omp parallel for schedule(static)
    for (std::int32_t b = 0; b < blocks; ++b) {
        for (std::int32_t p = part_[b]; p < part_[b + 1]; ++p)
            y[p] = r[order_[p]];
        forward(part_[b], part_[b + 1], y);
    }
    for (std::int32_t p = separator; p < n; ++p)
        y[p] = r[order_[p]];
    forward(separator, n, y);
    for (std::int32_t p = 0; p < n; ++p)
        y[p] /= pivot_[p];
    backward(separator, n, y);
#pragma omp parallel for schedule(static)
    for (std::int32_t b = 0; b < blocks; ++b) {
        backward(part_[b], part_[b + 1], y);
        for (std::int32_t p = part_[b]; p < part_[b + 1]; ++p)
            z[order_[p]] = y[p];
    }
    for (std::int32_t p = separator; p < n; ++p)
        z[order_[p]] = y[p];
}

namespace {

// f(first, last) of each block at once, summed in block order: the same on any number of
// threads.
template <class F>
double block_sum(std::span<const std::int32_t> blocks, std::vector<double> &partial, F &&f) {
    const auto count = static_cast<std::int32_t>(blocks.size()) - 1;
#pragma omp parallel for schedule(static)
    for (std::int32_t k = 0; k < count; ++k)
        partial[k] = f(blocks[k], blocks[k + 1]);
    double sum = 0.0;
    for (std::int32_t k = 0; k < count; ++k)
        sum += partial[k];
    return sum;
}

} // namespace

CgReport block_conjugate_gradient(const SparseMatrix &a, const BlockCholesky &m,
                                  std::span<const double> b, std::span<double> x, double tolerance,
                                  int max_iterations) {
    const auto blocks = m.blocks();
    const auto n = static_cast<std::size_t>(a.rows());
    if (b.size() != n || x.size() != n || blocks.back() != a.rows())
        throw RunError("conjugate gradients: the vectors and the preconditioner do not match "
                       "the matrix");
    const auto *outer = a.outerIndexPtr();
    const auto *inner = a.innerIndexPtr();
    const double *value = a.valuePtr();
    std::vector<double> r(n), z(n), p(n), q(n), partial(blocks.size() - 1);
    auto times = [&](std::int32_t i, std::span<const double> v) { // (A v)_i
        double s = 0.0;
        for (auto e = outer[i]; e < outer[i + 1]; ++e)
            s += value[e] * v[inner[e]];
        return s;
    };
    const double bb = block_sum(blocks, partial, [&](std::int32_t first, std::int32_t last) {
        double s = 0.0;
        for (std::int32_t i = first; i < last; ++i)
            s += b[i] * b[i];
        return s;
    });
    if (bb == 0.0) {
        std::fill(x.begin(), x.end(), 0.0);
        return {0, 0.0, true};
    }
    const double threshold =
        std::max(tolerance * tolerance * bb, std::numeric_limits<double>::min());
    double rr = block_sum(blocks, partial, [&](std::int32_t first, std::int32_t last) {
        double s = 0.0; // r = b - A x
        for (std::int32_t i = first; i < last; ++i)
            r[i] = b[i] - times(i, x), s += r[i] * r[i];
        return s;
    });
    auto precondition = [&] { // z = M^-1 r, and r . z
        m.solve(r, z);
        return block_sum(blocks, partial, [&](std::int32_t first, std::int32_t last) {
            double s = 0.0;
            for (std::int32_t i = first; i < last; ++i)
                s += r[i] * z[i];
            return s;
        });
    };
    int iterations = 0;
    double rz = rr >= threshold ? precondition() : 0.0;
    p = z;
    while (rr >= threshold && iterations < max_iterations) {
        ++iterations;
        const double pq = block_sum(blocks, partial, [&](std::int32_t first, std::int32_t last) {
            double s = 0.0; // q = A p
            for (std::int32_t i = first; i < last; ++i)
                q[i] = times(i, p), s += p[i] * q[i];
            return s;
        });
        const double alpha = rz / pq;
        rr = block_sum(blocks, partial, [&](std::int32_t first, std::int32_t last) {
            double s = 0.0;
            for (std::int32_t i = first; i < last; ++i)
                x[i] += alpha * p[i], r[i] -= alpha * q[i], s += r[i] * r[i];
            return s;
        });
        if (rr < threshold)
            break;
        const double rz_before = rz;
        rz = precondition();
        const double beta = rz / rz_before;
        block_sum(blocks, partial, [&](std::int32_t first, std::int32_t last) {
            for (std::int32_t i = first; i < last; ++i)
                p[i] = z[i] + beta * p[i];
            return 0.0;
        });
    }
    return {iterations, std::sqrt(rr / bb), rr < threshold};
}

} // namespace ehm
