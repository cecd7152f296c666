#include "ehm/mechanics/stabilisation.hpp"

#include <Eigen/LU>

namespace ehm {

template <int Dim>
void add_artificial_viscosity(const Particles<Dim>& p, const LinkList<Dim>& links, std::span<const Vec<Dim>> gradient,
                              std::span<const Vec<Dim>> reverse_gradient, std::span<const Mat<Dim>> cofactor,
                              std::span<const Vec<Dim>> x,
                              std::span<const Vec<Dim>> v, const ViscosityParameters& vp, std::span<Vec<Dim>> force) {
    const double h = vp.smoothing;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned || links.factor[k] == 0.0) continue;
            const Vec<Dim> xij = x[i] - x[j]; // Monaghan's convention: i minus j
            const double approach = (v[i] - v[j]).dot(xij);
            if (approach >= 0.0) continue;
            const double mu = h * approach / (xij.squaredNorm() + vp.epsilon * h * h);
            const double q = vp.density * (-vp.alpha * vp.sound_speed * mu + vp.beta * mu * mu);
            f -= links.factor[k] * p.volume[j] * q * 0.5 *
                 (cofactor[i] * gradient[k] - cofactor[j] * reverse_gradient[k]);
        }
        force[i] += f;
    }
}

template <int Dim>
void hourglass_weights(const Particles<Dim>& p, const LinkList<Dim>& links, double coefficient, double young,
                       double w0, std::span<double> weight) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            weight[k] = j >= p.owned ? 0.0
                                     : 0.5 * coefficient * links.factor[k] * p.volume[j] * (links.w[k] / w0) * young /
                                           links.r0[k].squaredNorm();
        }
}

template <int Dim>
void add_hourglass_control(const Particles<Dim>& p, const LinkList<Dim>& links, std::span<const Mat<Dim>> deformation,
                           std::span<const Vec<Dim>> x, std::span<const double> weight, std::span<Vec<Dim>> force) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            if (weight[k] == 0.0) continue;
            const Index j = links.partner[k];
            const Vec<Dim> xij = x[j] - x[i];
            const double inv_len = 1.0 / xij.norm();
            const double deviation = ((deformation[i] + deformation[j]) * links.r0[k] - 2.0 * xij).dot(xij) * inv_len;
            f -= weight[k] * deviation * inv_len * xij;
        }
        force[i] += f;
    }
}

#define EHM_INSTANTIATE(D)                                                                                     \
    template void add_artificial_viscosity(const Particles<D>&, const LinkList<D>&, std::span<const Vec<D>>,   \
                                           std::span<const Vec<D>>, std::span<const Mat<D>>,                   \
                                           std::span<const Vec<D>>,                                            \
                                           std::span<const Vec<D>>, const ViscosityParameters&,                \
                                           std::span<Vec<D>>);                                                 \
    template void hourglass_weights(const Particles<D>&, const LinkList<D>&, double, double, double,           \
                                    std::span<double>);                                                        \
    template void add_hourglass_control(const Particles<D>&, const LinkList<D>&, std::span<const Mat<D>>,      \
                                        std::span<const Vec<D>>, std::span<const double>, std::span<Vec<D>>);
EHM_INSTANTIATE(2)
EHM_INSTANTIATE(3)
#undef EHM_INSTANTIATE

} // namespace ehm
