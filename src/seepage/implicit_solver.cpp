#include "ehm/seepage/implicit_solver.hpp"

#include "ehm/core/error.hpp"

#include <fmt/format.h>
#include <limits>

namespace ehm {
namespace {

// Accumulates one sparse row: values by column, with the list of touched columns.
struct RowAccumulator {
    std::vector<double> value;
    std::vector<unsigned char> used;
    std::vector<std::int64_t> touched;

    explicit RowAccumulator(Index n) : value(n, 0.0), used(n, 0) {}
    void add(Index col, double v) {
        if (!used[col])
            used[col] = 1, touched.push_back(col);
        value[col] += v;
    }
    template <class Emit> void flush(Emit &&emit) {
        std::sort(touched.begin(), touched.end());
        for (auto c : touched)
            emit(c, value[c]), value[c] = 0.0, used[c] = 0;
        touched.clear();
    }
};

// The owned column a partner's head stands on, with its sign and offset.
struct Source {
    Index col;
    double sign;
    double offset;
    std::uint8_t flip;
};
template <int Dim> Source source_of(const Particles<Dim> &p, Index j) {
    if (j < p.owned)
        return {j, 1.0, 0.0, 0};
    const auto &g = p.ghost[j - p.owned];
    return {g.source, g.sign, g.offset, g.flip};
}

// v_k as a linear function of owned heads: v_k = sum coef H_col + constant (paper pass 1).
template <int Dim> struct DarcyRows {
    std::vector<LinkIndex> offset;
    std::vector<Index> col;
    std::vector<Vec<Dim>> coef;
    std::vector<Vec<Dim>> constant;
};

template <int Dim> DarcyRows<Dim> darcy_rows(const SeepageModel<Dim> &m) {
    const auto &p = m.particles();
    const auto &L = m.links();
    const auto &kappa = m.permeability();
    DarcyRows<Dim> d;
    d.offset.assign(p.owned + 1, 0);
    for (Index i = 0; i < p.owned; ++i)
        d.offset[i + 1] = d.offset[i] + (L.offset[i + 1] - L.offset[i]) + 1;
    d.col.resize(d.offset[p.owned]);
    d.coef.resize(d.offset[p.owned]);
    d.constant.assign(p.owned, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        LinkIndex out = d.offset[i];
        Vec<Dim> self = Vec<Dim>::Zero();
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Index j = L.partner[k];
            const Vec<Dim> c = 0.5 * (kappa[i] + kappa[j]) * p.volume[j] * L.grad[k];
            const Source s = source_of(p, j);
            self += c;
            d.col[out] = s.col;
            d.coef[out++] = -s.sign * c;
            d.constant[i] -= s.offset * c;
        }
        d.col[out] = i;
        d.coef[out] = self;
    }
    return d;
}

template <int Dim> Vec<Dim> reflect(Vec<Dim> v, std::uint8_t flip) {
    for (int d = 0; d < Dim; ++d)
        if (flip & (1u << d))
            v[d] = -v[d];
    return v;
}

// One free row of the paper operator (two passes through the Darcy velocity), scaled by
// inv_s = 1/S_i: its entries go to acc, its constant part to shift.
template <int Dim>
void add_paper_row(const SeepageModel<Dim> &m, const DarcyRows<Dim> &darcy, Index i, double inv_s,
                   RowAccumulator &acc, double &shift) {
    const auto &p = m.particles();
    const auto &L = m.links();
    // rate_i = (1/S_i) [ a_i . v_i - sum_j V_j grad_ij . v_j ], v_ghost = s R v_source
    auto add_velocity = [&](Index k, const Vec<Dim> &w) {
        for (LinkIndex e = darcy.offset[k]; e < darcy.offset[k + 1]; ++e)
            acc.add(darcy.col[e], inv_s * w.dot(darcy.coef[e]));
        shift += inv_s * w.dot(darcy.constant[k]);
    };
    Vec<Dim> a = Vec<Dim>::Zero();
    for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
        const Index j = L.partner[k];
        const Vec<Dim> g = p.volume[j] * L.grad[k];
        a += g;
        const Source s = source_of(p, j);
        add_velocity(s.col, -s.sign * reflect<Dim>(g, s.flip));
    }
    add_velocity(i, a);
}

// One free row of the Brookshaw Laplacian, scaled by inv_s = 1/S_i: its entries go to acc,
// its constant part (the ghosts' offsets) to shift.
template <int Dim>
void add_brookshaw_row(const SeepageModel<Dim> &m, Index i, double inv_s, RowAccumulator &acc,
                       double &shift) {
    const auto &p = m.particles();
    const auto &L = m.links();
    const auto &kappa = m.permeability();
    for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
        const Index j = L.partner[k];
        const double c = inv_s * 0.5 * (kappa[i] + kappa[j]) * m.laplacian_weight()[k];
        const Source s = source_of(p, j);
        acc.add(i, c);
        acc.add(s.col, -c * s.sign);
        shift -= c * s.offset;
    }
}

// The operator row by row, before it is packed into one CSR matrix.
struct OperatorRows {
    std::vector<std::vector<std::int32_t>> cols;
    std::vector<std::vector<double>> vals;
    std::vector<double> shift;
};

// Every owned row with sorted columns and the diagonal always in the pattern; reservoir
// (fixed) rows stay empty but for that diagonal.
template <int Dim> OperatorRows assemble_rows(const SeepageModel<Dim> &m) {
    const Index n = m.particles().owned;
    OperatorRows rows;
    rows.cols.resize(n);
    rows.vals.resize(n);
    rows.shift.assign(n, 0.0);
    DarcyRows<Dim> darcy;
    if (m.scheme() == SeepageScheme::Paper)
        darcy = darcy_rows(m);

#pragma omp parallel
    {
        RowAccumulator acc(n); // one per thread; each row is written by one thread only
#pragma omp for schedule(dynamic, 64)
        for (Index i = 0; i < n; ++i) {
            acc.add(i, 0.0); // keep the diagonal in the pattern
            if (!m.fixed()[i]) {
                const double inv_s = 1.0 / m.storage()[i];
                if (m.scheme() == SeepageScheme::Paper)
                    add_paper_row(m, darcy, i, inv_s, acc, rows.shift[i]);
                else
                    add_brookshaw_row(m, i, inv_s, acc, rows.shift[i]);
            }
            acc.flush([&](std::int64_t c, double v) {
                rows.cols[i].push_back(static_cast<std::int32_t>(c)), rows.vals[i].push_back(v);
            });
        }
    }
    return rows;
}

// Packs the rows into the operator's row-major matrix with 32-bit indices.
template <int Dim> AffineOperator<Dim> pack_operator(Index n, OperatorRows &rows) {
    AffineOperator<Dim> op;
    if (n >= std::numeric_limits<std::int32_t>::max())
        throw RunError("seepage: too many particles for one implicit matrix");
    std::vector<std::int32_t> row_start(n + 1, 0);
    std::int64_t total = 0;
    for (Index i = 0; i < n; ++i)
        total += static_cast<std::int64_t>(rows.cols[i].size());
    if (total >= std::numeric_limits<std::int32_t>::max())
        throw RunError("seepage: the implicit matrix has more than 2^31 entries; use more ranks or "
                       "explicit steps");
    for (Index i = 0; i < n; ++i)
        row_start[i + 1] = row_start[i] + static_cast<std::int32_t>(rows.cols[i].size());
    op.shift = Eigen::Map<Eigen::VectorXd>(rows.shift.data(), n);
    std::vector<std::int32_t> cols(row_start[n]);
    std::vector<double> vals(row_start[n]);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        std::copy(rows.cols[i].begin(), rows.cols[i].end(), cols.begin() + row_start[i]);
        std::copy(rows.vals[i].begin(), rows.vals[i].end(), vals.begin() + row_start[i]);
    }
    op.matrix.resize(n, n);
    op.matrix.resizeNonZeros(static_cast<Eigen::Index>(vals.size()));
    std::copy(row_start.begin(), row_start.end(), op.matrix.outerIndexPtr());
    std::copy(cols.begin(), cols.end(), op.matrix.innerIndexPtr());
    std::copy(vals.begin(), vals.end(), op.matrix.valuePtr());
    return op;
}

} // namespace

template <int Dim> AffineOperator<Dim> assemble_operator(const SeepageModel<Dim> &m) {
    OperatorRows rows = assemble_rows(m);
    return pack_operator<Dim>(m.particles().owned, rows);
}

template <int Dim>
ImplicitSeepage<Dim>::ImplicitSeepage(const SeepageModel<Dim> &model, double tolerance)
    : model_(model), op_(assemble_operator(model)), tolerance_(tolerance), system_(op_.matrix) {}

template <int Dim>
SolveReport ImplicitSeepage<Dim>::solve(const Eigen::VectorXd &rhs, const Eigen::VectorXd &guess,
                                        std::span<double> head) {
    Eigen::BiCGSTAB<SparseMatrix, Eigen::DiagonalPreconditioner<double>> solver;
    solver.setTolerance(tolerance_);
    solver.setMaxIterations(20000);
    solver.compute(system_);
    const Index n = model_.particles().owned;
    Eigen::Map<Eigen::VectorXd> x(head.data(), n);
    const Eigen::VectorXd sol = solver.solveWithGuess(rhs, guess);
    if (solver.info() != Eigen::Success || !sol.allFinite())
        throw RunError(
            fmt::format("seepage: linear solve did not converge ({} iterations, residual {:.3g})",
                        solver.iterations(), solver.error()));
    x = sol;
    return {static_cast<int>(solver.iterations()), solver.error()};
}

template <int Dim>
SolveReport ImplicitSeepage<Dim>::step(std::span<double> head, double dt,
                                       std::span<const double> source) {
    const Index n = model_.particles().owned;
    const auto &fixed = model_.fixed();
    // system = I - dt L on free rows, identity on reservoir rows; same pattern as L.
    for (Index i = 0; i < n; ++i) {
        for (auto e = op_.matrix.outerIndexPtr()[i]; e < op_.matrix.outerIndexPtr()[i + 1]; ++e) {
            const auto c = op_.matrix.innerIndexPtr()[e];
            const double diag = c == i ? 1.0 : 0.0;
            system_.valuePtr()[e] = fixed[i] ? diag : diag - dt * op_.matrix.valuePtr()[e];
        }
    }
    Eigen::VectorXd rhs(n);
    for (Index i = 0; i < n; ++i)
        rhs[i] = fixed[i] ? model_.fixed_head()[i]
                          : head[i] + dt * (op_.shift[i] + (source.empty() ? 0.0 : source[i]));
    const Eigen::Map<const Eigen::VectorXd> now(head.data(), n);
    Eigen::VectorXd guess = now;
    if (previous_dt_ > 0)
        guess += (dt / previous_dt_) * (now - previous_);
    previous_ = now;
    previous_dt_ = dt;
    return solve(rhs, guess, head);
}

template <int Dim> SolveReport ImplicitSeepage<Dim>::steady(std::span<double> head) {
    const Index n = model_.particles().owned;
    const auto &fixed = model_.fixed();
    for (Index i = 0; i < n; ++i) {
        for (auto e = op_.matrix.outerIndexPtr()[i]; e < op_.matrix.outerIndexPtr()[i + 1]; ++e) {
            const auto c = op_.matrix.innerIndexPtr()[e];
            system_.valuePtr()[e] = fixed[i] ? (c == i ? 1.0 : 0.0) : -op_.matrix.valuePtr()[e];
        }
    }
    Eigen::VectorXd rhs(n);
    for (Index i = 0; i < n; ++i)
        rhs[i] = fixed[i] ? model_.fixed_head()[i] : op_.shift[i];
    const Eigen::VectorXd guess = Eigen::Map<const Eigen::VectorXd>(head.data(), n);
    return solve(rhs, guess, head);
}

template AffineOperator<2> assemble_operator(const SeepageModel<2> &);
template AffineOperator<3> assemble_operator(const SeepageModel<3> &);
template class ImplicitSeepage<2>;
template class ImplicitSeepage<3>;

} // namespace ehm
