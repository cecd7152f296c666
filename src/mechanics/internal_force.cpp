#include "ehm/mechanics/internal_force.hpp"

#include <Eigen/LU>

namespace ehm {

namespace {

// M g with the sum over k taken in order, as the runs take it. Eigen sums a 2 x 2 product in
// that order; its 3 x 3 product sums the last row the other way round, so in 3D it is spelt out.
template <int Dim, class V> Vec<Dim> times(const Mat<Dim> &m, const V &g) {
    if constexpr (Dim == 2) {
        return m * g;
    } else {
        Vec<Dim> r;
        for (int c = 0; c < Dim; ++c) {
            double sum = m(c, 0) * g[0];
            for (int k = 1; k < Dim; ++k)
                sum += m(c, k) * g[k];
            r[c] = sum;
        }
        return r;
    }
}

// Four particles a block (eight measured the same: with 128-bit vectors the block's state is
// already more than the registers hold).
constexpr Index solid_block = 4;
using Block = Eigen::Array<double, solid_block, 1>;

// Where each field sits in SolidRuns::fields: P, J F^-T and F (Dim^2 components each,
// column-major like Mat), then x and v; component m of particle i at [m * owned + i].
template <int Dim> struct FieldLayout {
    static constexpr int dd = Dim * Dim;
    static constexpr int piola = 0, cofactor = dd, deformation = 2 * dd, x = 3 * dd,
                         v = 3 * dd + Dim, size = 3 * dd + 2 * Dim;
};

// The runs of link_forces: each block of particles sums, link by link of the stencil, the
// same terms in the same order as `one` does for a particle (the same bits). The masked
// terms (receding pairs, detached particles) add an exact zero.
template <int Dim, class OneFn>
void sweep_runs(const Particles<Dim> &p, const LinkForceInputs<Dim> &in, std::span<Vec<Dim>> force,
                const OneFn &one) {
    using L = FieldLayout<Dim>;
    const SolidRuns<Dim> &R = *in.runs;
    const LinkStencil<Dim> &st = R.stencil;
    const Index n = p.owned;
    const auto *av = in.viscosity;
    const bool hourglass = in.hourglass;
    R.fields.resize(static_cast<std::size_t>(L::size * n));
    R.attached.resize(static_cast<std::size_t>(n));
    double *fields = R.fields.data();
    double *attached = R.attached.data();
    const bool all = in.reads.empty();
    const Index packed = all ? n : static_cast<Index>(in.reads.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < packed; ++t) {
        const Index i = all ? t : in.reads[t];
        for (int m = 0; m < L::dd; ++m) {
            fields[(L::piola + m) * n + i] = in.piola[i](m);
            if (av)
                fields[(L::cofactor + m) * n + i] = in.cofactor[i](m);
            if (hourglass)
                fields[(L::deformation + m) * n + i] = in.deformation[i](m);
        }
        for (int c = 0; c < Dim; ++c) {
            if (av || hourglass)
                fields[(L::x + c) * n + i] = in.position[i][c];
            if (av)
                fields[(L::v + c) * n + i] = in.velocity[i][c];
        }
        attached[i] = hourglass && in.deformation[i].determinant() > 0.0 ? 1.0 : 0.0;
    }
    const auto at = [&](int m, Index i) { return Block::Map(fields + m * n + i); };
    const double *X = R.reference.data();
    const double V = st.volume;
    const double h = av ? av->smoothing : 0.0;
    // (M_i g - M_j r)_c for the matrix field at `m0`, summed as `times` sums; inlined, as a
    // call would return its Block through memory.
    const auto pair = [&](const Block *mi, int m0, Index j, const auto &g, const auto &r, int c)
        __attribute__((always_inline)) {
        Block left = mi[c] * g[0], right = at(m0 + c, j) * r[0];
        for (int k = 1; k < Dim; ++k) {
            left += mi[k * Dim + c] * g[k];
            right += at(m0 + k * Dim + c, j) * r[k];
        }
        return Block(left - right);
    };
    const auto block = [&](Index a) {
        Block pi[L::dd], ci[L::dd], fi[L::dd], xi[Dim], vi[Dim], ref_i[Dim], f[Dim];
        for (int m = 0; m < L::dd; ++m) {
            pi[m] = at(L::piola + m, a);
            if (av)
                ci[m] = at(L::cofactor + m, a);
            if (hourglass)
                fi[m] = at(L::deformation + m, a);
        }
        for (int c = 0; c < Dim; ++c) {
            f[c].setZero();
            if (av || hourglass)
                xi[c] = at(L::x + c, a);
            if (av)
                vi[c] = at(L::v + c, a);
            if (hourglass)
                ref_i[c] = Block::Map(X + c * n + a);
        }
        const Block attached_i = Block::Map(attached + a);
        for (Index s = 0; s < st.size(); ++s) {
            const Index j = a + st.delta[s];
            const auto &g = R.row[s].gradient;
            const auto &r = R.row[R.back[s]].gradient;
            for (int c = 0; c < Dim; ++c) // Eq 18/27
                f[c] += V * pair(pi, L::piola, j, g, r, c);
            if (av) { // Eq 19 (x_ij = x_i - x_j)
                Block xij[Dim];
                for (int c = 0; c < Dim; ++c)
                    xij[c] = xi[c] - at(L::x + c, j);
                Block approach = (vi[0] - at(L::v, j)) * xij[0];
                Block length2 = xij[0] * xij[0];
                for (int c = 1; c < Dim; ++c) {
                    approach += (vi[c] - at(L::v + c, j)) * xij[c];
                    length2 += xij[c] * xij[c];
                }
                const Block mu = h * approach / (length2 + av->epsilon * h * h);
                const Block q =
                    av->density * (-av->alpha * av->sound_speed * mu + av->beta * mu * mu);
                const Block scale = V * q * 0.5;
                for (int c = 0; c < Dim; ++c)
                    f[c] -= (approach < 0.0)
                                .select(scale * pair(ci, L::cofactor, j, g, r, c), Block::Zero());
            }
            if (hourglass) { // Ganzenmueller 2015 (x_ij = x_j - x_i)
                Block xij[Dim], ref[Dim];
                for (int c = 0; c < Dim; ++c) {
                    xij[c] = at(L::x + c, j) - xi[c];
                    ref[c] = Block::Map(X + c * n + j) - ref_i[c];
                }
                Block dot, length2;
                for (int c = 0; c < Dim; ++c) {
                    Block predicted = (fi[c] + at(L::deformation + c, j)) * ref[0];
                    for (int k = 1; k < Dim; ++k)
                        predicted +=
                            (fi[k * Dim + c] + at(L::deformation + k * Dim + c, j)) * ref[k];
                    const Block t = predicted - 2.0 * xij[c];
                    dot = c == 0 ? Block(t * xij[c]) : Block(dot + t * xij[c]);
                    length2 = c == 0 ? Block(xij[c] * xij[c]) : Block(length2 + xij[c] * xij[c]);
                }
                const Block deviation = dot / length2;
                const Block w = R.row[s].hourglass * deviation;
                const Eigen::Array<bool, solid_block, 1> both =
                    attached_i * Block::Map(attached + j) > 0.5;
                for (int c = 0; c < Dim; ++c)
                    f[c] -= both.select(w * xij[c], Block::Zero());
            }
        }
        for (Index b = 0; b < solid_block; ++b)
            for (int c = 0; c < Dim; ++c)
                force[a + b][c] = f[c][b];
    };
    sweep_stencil<Dim, decltype(block), OneFn, solid_block>(st, block, one);
}

} // namespace

template <int Dim>
SolidRuns<Dim> solid_runs(const Particles<Dim> &p, const LinkList<Dim> &links,
                          const MechanicalRows<Dim> &rows) {
    SolidRuns<Dim> R;
    R.stencil = find_stencil(links, p.owned, std::span<const double>(p.volume),
                             std::span<const LinkIndex>(rows.shift), true);
    if (R.stencil.runs.empty())
        return R;
    const Index model = R.stencil.model;
    for (LinkIndex k = links.offset[model]; k < links.offset[model + 1]; ++k)
        R.row.push_back(rows(model, k));
    const Index m = R.stencil.size();
    R.back.assign(static_cast<std::size_t>(m), -1);
    for (Index s = 0; s < m; ++s)
        for (Index t = 0; t < m; ++t)
            if (R.stencil.delta[t] == -R.stencil.delta[s])
                R.back[s] = t;
    R.reference.resize(static_cast<std::size_t>(Dim * p.owned));
    for (Index i = 0; i < p.owned; ++i)
        for (int c = 0; c < Dim; ++c)
            R.reference[c * p.owned + i] = p.position[i][c];
    return R;
}

template <int Dim>
void link_forces(const Particles<Dim> &p, const LinkList<Dim> &links,
                 const LinkForceInputs<Dim> &in, std::span<Vec<Dim>> force) {
    // Local copies: the compiler keeps the base pointers in registers (force may alias nothing).
    const auto *av = in.viscosity;
    const bool hourglass = in.hourglass;
    const double h = av ? av->smoothing : 0.0;
    const MechanicalRows<Dim> &rows = *in.rows;
    const Mat<Dim> *piola = in.piola.data();
    const Mat<Dim> *cofactor = in.cofactor.data();
    const Mat<Dim> *deformation = in.deformation.data();
    const Vec<Dim> *x = in.position.data();
    const Vec<Dim> *v = in.velocity.data();
    const Vec<Dim> *X = p.position.data(); // reference positions
    const auto one = [&](Index i) {
        const MechanicalLink<Dim> *row = rows.row(i);
        Vec<Dim> f = Vec<Dim>::Zero();
        // A detached particle (zero gradients, F = 0; kinematics.hpp) predicts no motion: the
        // hourglass term would read its F = 0 as a link to be pulled shut. Skip it on both sides.
        const bool attached_i = hourglass && deformation[i].determinant() > 0.0;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const double fij = links.factor[k];
            if (j >= p.owned || fij == 0.0)
                continue;
            const double vj = fij * p.volume[j];
            const auto &gradient = row[k].gradient;
            const auto &reverse_gradient = rows.row(j)[links.reverse[k]].gradient;
            // Eq 18/27: f_ij V_j (P_i g_ij - P_j g_ji)
            f += vj * (times(piola[i], gradient) - times(piola[j], reverse_gradient));
            if (av) { // Eq 19, approaching pairs only (Monaghan's x_ij = x_i - x_j)
                const Vec<Dim> xij = x[i] - x[j];
                const double approach = (v[i] - v[j]).dot(xij);
                if (approach < 0.0) {
                    const double mu = h * approach / (xij.squaredNorm() + av->epsilon * h * h);
                    const double q =
                        av->density * (-av->alpha * av->sound_speed * mu + av->beta * mu * mu);
                    f -= vj * q * 0.5 *
                         (times(cofactor[i], gradient) - times(cofactor[j], reverse_gradient));
                }
            }
            if (attached_i && deformation[j].determinant() > 0.0) {
                // Ganzenmueller 2015: the link's deviation from the predicted motion,
                // delta_ij / |x_ij| x_ij = (((F_i + F_j) X_ij - 2 x_ij) . x_ij / |x_ij|^2) x_ij
                // (no square root).
                const Vec<Dim> xij = x[j] - x[i];
                const Vec<Dim> predicted = times<Dim>(deformation[i] + deformation[j], X[j] - X[i]);
                const double deviation = (predicted - 2.0 * xij).dot(xij) / xij.squaredNorm();
                f -= row[k].hourglass * deviation * xij;
            }
        }
        force[i] = f;
    };
    if (!in.runs || in.runs->empty()) {
        const bool all = in.own.empty();
        const Index n = all ? p.owned : static_cast<Index>(in.own.size());
#pragma omp parallel for schedule(static)
        for (Index t = 0; t < n; ++t)
            one(all ? t : in.own[t]);
        return;
    }
    sweep_runs(p, in, force, one);
}

template <int Dim>
void internal_force(const Particles<Dim> &p, const LinkList<Dim> &links,
                    const MechanicalRows<Dim> &rows, std::span<const Mat<Dim>> piola,
                    std::span<Vec<Dim>> force) {
    LinkForceInputs<Dim> in;
    in.rows = &rows;
    in.piola = piola;
    link_forces(p, links, in, force);
}

template void internal_force(const Particles<2> &, const LinkList<2> &, const MechanicalRows<2> &,
                             std::span<const Mat<2>>, std::span<Vec<2>>);
template void link_forces(const Particles<2> &, const LinkList<2> &, const LinkForceInputs<2> &,
                          std::span<Vec<2>>);
template SolidRuns<2> solid_runs(const Particles<2> &, const LinkList<2> &,
                                 const MechanicalRows<2> &);
template void internal_force(const Particles<3> &, const LinkList<3> &, const MechanicalRows<3> &,
                             std::span<const Mat<3>>, std::span<Vec<3>>);
template void link_forces(const Particles<3> &, const LinkList<3> &, const LinkForceInputs<3> &,
                          std::span<Vec<3>>);
template SolidRuns<3> solid_runs(const Particles<3> &, const LinkList<3> &,
                                 const MechanicalRows<3> &);

} // namespace ehm
