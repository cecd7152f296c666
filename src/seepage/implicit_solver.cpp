#include "ehm/seepage/implicit_solver.hpp"

#include "ehm/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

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
            const Vec<Dim> c = 0.5 * (kappa[i] + kappa[j]) * p.volume[j] * L.grad(i, k);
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
        const Vec<Dim> g = p.volume[j] * L.grad(i, k);
        a += g;
        const Source s = source_of(p, j);
        add_velocity(s.col, -s.sign * reflect<Dim>(g, s.flip));
    }
    add_velocity(i, a);
}

// The terms of one free row of the Brookshaw Laplacian, scaled by inv_s = 1/S_i, in link
// order: term(k, c, source) adds c to the diagonal, -c sign to the source's column and
// -c offset to the constant part. Assembly and refresh both go through here, so they sum the
// same numbers in the same order.
template <int Dim, class Term>
void brookshaw_terms(const SeepageModel<Dim> &m, Index i, double inv_s, Term &&term) {
    const auto &L = m.links();
    const auto &kappa = m.permeability();
    for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
        const Index j = L.partner[k];
        term(k, inv_s * 0.5 * (kappa[i] + kappa[j]) * m.laplacian_weight()[k],
             source_of(m.particles(), j));
    }
}

// One free row of the Brookshaw Laplacian: its entries go to acc, its constant part (the
// ghosts' offsets) to shift.
template <int Dim>
void add_brookshaw_row(const SeepageModel<Dim> &m, Index i, double inv_s, RowAccumulator &acc,
                       double &shift) {
    brookshaw_terms(m, i, inv_s, [&](LinkIndex, double c, const Source &s) {
        acc.add(i, c);
        acc.add(s.col, -c * s.sign);
        shift -= c * s.offset;
    });
}

// The entry of each link's partner column in its row of the Brookshaw operator; -1 for the
// links of held rows, which add nothing.
template <int Dim>
std::vector<std::int32_t> link_entries(const SeepageModel<Dim> &m, const SparseMatrix &A) {
    const auto &p = m.particles();
    const auto &L = m.links();
    std::vector<std::int32_t> entry(L.size(), -1);
    const auto *start = A.outerIndexPtr();
    const auto *col = A.innerIndexPtr();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        if (m.fixed()[i])
            continue;
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const auto c = static_cast<std::int32_t>(source_of(p, L.partner[k]).col);
            entry[k] = static_cast<std::int32_t>(
                std::lower_bound(col + start[i], col + start[i + 1], c) - col);
        }
    }
    return entry;
}

// The Brookshaw operator's values again on its pattern: the same terms in the same order as
// add_brookshaw_row (brookshaw_terms), so the same bits as assembling it anew.
template <int Dim>
void refresh_brookshaw(const SeepageModel<Dim> &m, const std::vector<std::int32_t> &entry,
                       AffineOperator<Dim> &op) {
    const auto *start = op.matrix.outerIndexPtr();
    const auto *col = op.matrix.innerIndexPtr();
    double *val = op.matrix.valuePtr();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < m.particles().owned; ++i) {
        std::fill(val + start[i], val + start[i + 1], 0.0);
        double shift = 0.0;
        if (!m.fixed()[i]) {
            const auto diag =
                std::lower_bound(col + start[i], col + start[i + 1], static_cast<std::int32_t>(i)) -
                col;
            brookshaw_terms(m, i, 1.0 / m.storage()[i],
                            [&](LinkIndex k, double c, const Source &s) {
                                val[diag] += c;
                                val[entry[k]] += -c * s.sign;
                                shift -= c * s.offset;
                            });
        }
        op.shift[i] = shift;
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

namespace {

// Whether scale_i L_ij = scale_j L_ji for every pair of free rows (entry and mirror both
// found, or both absent), within the round-off of summing a few link terms into one entry.
bool symmetric_when_scaled(const SparseMatrix &L, const std::vector<std::uint8_t> &fixed,
                           const Eigen::VectorXd &scale) {
    const auto *start = L.outerIndexPtr();
    const auto *col = L.innerIndexPtr();
    const auto *val = L.valuePtr();
    const Index n = L.rows();
    for (Index i = 0; i < n; ++i) {
        if (fixed[i])
            continue;
        for (auto e = start[i]; e < start[i + 1]; ++e) {
            const Index j = col[e];
            if (j == i || fixed[j])
                continue;
            const auto *mirror =
                std::lower_bound(col + start[j], col + start[j + 1], static_cast<std::int32_t>(i));
            const double there =
                mirror != col + start[j + 1] && *mirror == i ? scale[j] * val[mirror - col] : 0.0;
            const double here = scale[i] * val[e];
            if (std::abs(here - there) > 1e-10 * std::max(std::abs(here), std::abs(there)))
                return false;
        }
    }
    return true;
}

// The c the preconditioner is factored for: 2^(e + 1/2) for c in [2^e, 2^(e+1)), within a
// factor sqrt(2) of c. Steps of one dt (and those cut by the round-off of t + dt) share one
// factor, and steps that grow by dt_growth share one over several steps.
double factor_key(double c) {
    return c > 0.0 ? std::ldexp(std::numbers::sqrt2, std::ilogb(c)) : c;
}

// The fraction of the dropped fill that the modified incomplete Cholesky takes from the
// diagonal (block_cholesky.hpp). Measured on the coupled 4.2 sample (900 solves, two blocks):
// 10,017 iterations at 1, 9,167 at 0.95, 9,675 at 0.9; IC(0) in four blocks took 14,131
// (bench/README.md).
constexpr double mic_relaxation = 0.95;

} // namespace

template <int Dim>
ImplicitSeepage<Dim>::ImplicitSeepage(const SeepageModel<Dim> &model, double tolerance)
    : model_(model), op_(assemble_operator(model)), tolerance_(tolerance), system_(op_.matrix) {
    scale_rows();
    // Brookshaw's pair weight times the pair mean of the permeability: a permeability that
    // changes later keeps the symmetry checked here.
    symmetric_ = model.scheme() == SeepageScheme::Brookshaw &&
                 symmetric_when_scaled(op_.matrix, model.fixed(), row_scale_);
    if (model.scheme() == SeepageScheme::Brookshaw)
        link_entry_ = link_entries(model, op_.matrix);
}

template <int Dim> void ImplicitSeepage<Dim>::scale_rows() {
    const Index n = model_.particles().owned;
    row_scale_.resize(n);
    for (Index i = 0; i < n; ++i)
        row_scale_[i] = model_.particles().volume[i] * model_.storage()[i];
    row_scale_ /= row_scale_.maxCoeff();
}

template <int Dim> void ImplicitSeepage<Dim>::refresh() {
    const Eigen::VectorXd scale_before = row_scale_;
    scale_rows(); // V_i S_i L_ij is symmetric for any storage: follow it if it changed
    auto &before = values_before_;
    before.assign(op_.matrix.valuePtr(), op_.matrix.valuePtr() + op_.matrix.nonZeros());
    if (link_entry_.empty())
        op_ = assemble_operator(model_);
    else
        refresh_brookshaw(model_, link_entry_, op_);
    // Breaks below Eq 6's c1 leave the permeability, and so the operator, as it was: the
    // factor is kept (a function of the operator's values, so a resumed run keeps it too).
    const bool unchanged = scale_before == row_scale_ &&
                           std::ssize(before) == op_.matrix.nonZeros() &&
                           std::equal(before.begin(), before.end(), op_.matrix.valuePtr());
    factored_ = factored_ && unchanged;
}

template <int Dim>
void ImplicitSeepage<Dim>::assemble_system(double a, double c, Eigen::VectorXd &rhs) {
    const Index n = model_.particles().owned;
    const auto &fixed = model_.fixed();
    const auto *start = op_.matrix.outerIndexPtr();
    const auto *col = op_.matrix.innerIndexPtr();
    const auto *L = op_.matrix.valuePtr();
    double *out = system_.valuePtr();
    for (Index i = 0; i < n; ++i) {
        const double scale = symmetric_ && !fixed[i] ? row_scale_[i] : 1.0;
        for (auto e = start[i]; e < start[i + 1]; ++e) {
            const Index j = col[e];
            const double identity = j == i ? 1.0 : 0.0;
            double v = fixed[i] ? identity : a * identity - c * L[e];
            if (symmetric_ && !fixed[i] && j != i && fixed[j]) {
                rhs[i] -= v * model_.fixed_head()[j]; // a held head is known: moved right
                v = 0.0;
            }
            v *= scale;
            out[e] = v;
        }
        rhs[i] *= scale;
    }
}

template <int Dim>
void ImplicitSeepage<Dim>::use_petsc(PetscPreconditioner preconditioner,
                                     const Distribution *distribution) {
    petsc_ = true;
    petsc_preconditioner_ = preconditioner != PetscPreconditioner::Auto ? preconditioner
                            : symmetric_ ? PetscPreconditioner::BoomerAmg
                                         : PetscPreconditioner::Ilu;
    distribution_ = distribution;
    petsc_solver_.reset();
    factored_ = false;
}

template <int Dim> std::string ImplicitSeepage<Dim>::solver_name() const {
    if (petsc_solver_)
        return petsc_solver_->name();
    if (petsc_) // no solve yet (a run resumed at its end): the solver as it will be set up
        return planned_petsc_name(symmetric_, petsc_preconditioner_);
    return symmetric_ ? "builtin cg + block mic" : "builtin bicgstab + jacobi";
}

template <int Dim>
void ImplicitSeepage<Dim>::prepare_system(double a, double c, Eigen::VectorXd &rhs) {
    if ((symmetric_ || petsc_) &&
        !(factored_ && factored_a_ == a && factored_c_ == factor_key(c))) {
        // The preconditioner is that of a I - factor_key(c) L, a function of the operator and
        // the key alone (the same after a resume as in the run that wrote the checkpoint).
        Eigen::VectorXd scratch = rhs;
        assemble_system(a, factor_key(c), scratch);
        if (petsc_ && !petsc_solver_)
            petsc_solver_ = std::make_unique<PetscLinearSolver>(system_, distribution_, symmetric_,
                                                                petsc_preconditioner_, tolerance_);
        else if (petsc_)
            petsc_solver_->set_preconditioner_values(system_);
        else {
            if (!analysed_)
                preconditioner_.analyse(
                    system_, row_blocks(static_cast<std::int32_t>(system_.rows())), mic_relaxation),
                    analysed_ = true;
            preconditioner_.factorize(system_);
        }
        factored_ = true, factored_a_ = a, factored_c_ = factor_key(c), ++factorisations_;
    }
    assemble_system(a, c, rhs);
}

template <int Dim>
SolveReport ImplicitSeepage<Dim>::solve(const Eigen::VectorXd &rhs, const Eigen::VectorXd &guess,
                                        std::span<double> head) {
    const Index n = model_.particles().owned;
    Eigen::Map<Eigen::VectorXd> x(head.data(), n);
    Eigen::VectorXd sol;
    CgReport report;
    if (petsc_solver_ || symmetric_) {
        sol = guess;
        const std::span<const double> b(rhs.data(), n);
        const std::span<double> s(sol.data(), n);
        report = petsc_solver_
                     ? petsc_solver_->solve(system_, b, s)
                     : block_conjugate_gradient(system_, preconditioner_, b, s, tolerance_, 20000);
    } else {
        Eigen::BiCGSTAB<SparseMatrix, Eigen::DiagonalPreconditioner<double>> solver;
        solver.setTolerance(tolerance_);
        solver.setMaxIterations(20000);
        solver.compute(system_);
        sol = solver.solveWithGuess(rhs, guess);
        report = {static_cast<int>(solver.iterations()), solver.error(),
                  solver.info() == Eigen::Success};
    }
    if (!report.converged || !sol.allFinite())
        throw RunError(
            fmt::format("seepage: linear solve did not converge ({} iterations, residual {:.3g})",
                        report.iterations, report.error));
    x = sol;
    return {report.iterations, report.error};
}

template <int Dim>
SolveReport ImplicitSeepage<Dim>::step(std::span<double> head, double dt,
                                       std::span<const double> source) {
    const Index n = model_.particles().owned;
    const auto &fixed = model_.fixed();
    Eigen::VectorXd rhs(n);
    for (Index i = 0; i < n; ++i)
        rhs[i] = fixed[i] ? model_.fixed_head()[i]
                          : head[i] + dt * (op_.shift[i] + (source.empty() ? 0.0 : source[i]));
    prepare_system(1.0, dt, rhs); // I - dt L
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
    Eigen::VectorXd rhs(n);
    for (Index i = 0; i < n; ++i)
        rhs[i] = fixed[i] ? model_.fixed_head()[i] : op_.shift[i];
    prepare_system(0.0, 1.0, rhs); // -L
    const Eigen::VectorXd guess = Eigen::Map<const Eigen::VectorXd>(head.data(), n);
    return solve(rhs, guess, head);
}

template AffineOperator<2> assemble_operator(const SeepageModel<2> &);
template AffineOperator<3> assemble_operator(const SeepageModel<3> &);
template class ImplicitSeepage<2>;
template class ImplicitSeepage<3>;

} // namespace ehm
