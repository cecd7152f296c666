#include "ehm/mechanics/internal_force.hpp"

#include <Eigen/LU>

namespace ehm {

template <int Dim>
void link_forces(const Particles<Dim> &p, const LinkList<Dim> &links,
                 const LinkForceInputs<Dim> &in, std::span<Vec<Dim>> force) {
    // Local copies: the compiler keeps the base pointers in registers (force may alias nothing).
    const auto *av = in.viscosity;
    const bool hourglass = !in.hourglass_weight.empty();
    const double h = av ? av->smoothing : 0.0;
    const Vec<Dim> *gradient = in.gradient.data();
    const Vec<Dim> *reverse_gradient = in.reverse_gradient.data();
    const Mat<Dim> *piola = in.piola.data();
    const Mat<Dim> *cofactor = in.cofactor.data();
    const Mat<Dim> *deformation = in.deformation.data();
    const Vec<Dim> *x = in.position.data();
    const Vec<Dim> *v = in.velocity.data();
    const double *weight = in.hourglass_weight.data();
    const Vec<Dim> *X = p.position.data(); // reference positions
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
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
            // Eq 18/27: f_ij V_j (P_i g_ij - P_j g_ji)
            f += vj * (piola[i] * gradient[k] - piola[j] * reverse_gradient[k]);
            if (av) { // Eq 19, approaching pairs only (Monaghan's x_ij = x_i - x_j)
                const Vec<Dim> xij = x[i] - x[j];
                const double approach = (v[i] - v[j]).dot(xij);
                if (approach < 0.0) {
                    const double mu = h * approach / (xij.squaredNorm() + av->epsilon * h * h);
                    const double q =
                        av->density * (-av->alpha * av->sound_speed * mu + av->beta * mu * mu);
                    f -= vj * q * 0.5 *
                         (cofactor[i] * gradient[k] - cofactor[j] * reverse_gradient[k]);
                }
            }
            if (attached_i && deformation[j].determinant() > 0.0) {
                // Ganzenmueller 2015: the link's deviation from the predicted motion
                const Vec<Dim> xij = x[j] - x[i];
                const double inv_len = 1.0 / xij.norm();
                const double deviation =
                    ((deformation[i] + deformation[j]) * (X[j] - X[i]) - 2.0 * xij).dot(xij) *
                    inv_len;
                f -= weight[k] * deviation * inv_len * xij;
            }
        }
        force[i] = f;
    }
}

template <int Dim>
void internal_force(const Particles<Dim> &p, const LinkList<Dim> &links,
                    std::span<const Vec<Dim>> gradient, std::span<const Vec<Dim>> reverse_gradient,
                    std::span<const Mat<Dim>> piola, std::span<Vec<Dim>> force) {
    LinkForceInputs<Dim> in;
    in.gradient = gradient;
    in.reverse_gradient = reverse_gradient;
    in.piola = piola;
    link_forces(p, links, in, force);
}

template <int Dim>
void gather_reverse_gradients(const LinkList<Dim> &links, std::span<const Vec<Dim>> gradient,
                              std::span<Vec<Dim>> reverse_gradient) {
    const auto n = static_cast<Index>(links.offset.size()) - 1;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k)
            reverse_gradient[k] =
                links.reverse[k] >= 0 ? gradient[links.reverse[k]] : Vec<Dim>(Vec<Dim>::Zero());
}

template void internal_force(const Particles<2> &, const LinkList<2> &, std::span<const Vec<2>>,
                             std::span<const Vec<2>>, std::span<const Mat<2>>, std::span<Vec<2>>);
template void gather_reverse_gradients(const LinkList<2> &, std::span<const Vec<2>>,
                                       std::span<Vec<2>>);
template void link_forces(const Particles<2> &, const LinkList<2> &, const LinkForceInputs<2> &,
                          std::span<Vec<2>>);
template void internal_force(const Particles<3> &, const LinkList<3> &, std::span<const Vec<3>>,
                             std::span<const Vec<3>>, std::span<const Mat<3>>, std::span<Vec<3>>);
template void gather_reverse_gradients(const LinkList<3> &, std::span<const Vec<3>>,
                                       std::span<Vec<3>>);
template void link_forces(const Particles<3> &, const LinkList<3> &, const LinkForceInputs<3> &,
                          std::span<Vec<3>>);

} // namespace ehm
