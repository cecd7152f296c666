#include "ehm/mechanics/kinematics.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace ehm {

template <int Dim>
Index mechanical_gradients(const Particles<Dim> &p, const LinkList<Dim> &links,
                           std::span<Vec<Dim>> gradient) {
    Index singular = 0;
#pragma omp parallel for schedule(static) reduction(+ : singular)
    for (Index i = 0; i < p.owned; ++i) {
        Mat<Dim> m = Mat<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned || links.factor[k] == 0.0)
                continue;
            const Vec<Dim> g = -links.dwdr[k] / links.r0[k].norm() * links.r0[k]; // grad_i W
            m += links.factor[k] * p.volume[j] * g * links.r0[k].transpose();
        }
        const auto sv = Eigen::JacobiSVD<Mat<Dim>>(m).singularValues();
        const bool regular = sv[0] > 0 && sv[Dim - 1] > 1e-6 * sv[0];
        if (!regular)
            ++singular;
        const Mat<Dim> b = regular ? Mat<Dim>(m.inverse()) : Mat<Dim>(Mat<Dim>::Zero());
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const bool active = j < p.owned && links.factor[k] != 0.0;
            gradient[k] = active ? Vec<Dim>(b * (-links.dwdr[k] / links.r0[k].norm() * links.r0[k]))
                                 : Vec<Dim>(Vec<Dim>::Zero());
        }
    }
    return singular;
}

template <int Dim>
void deformation_gradient(const Particles<Dim> &p, const LinkList<Dim> &links,
                          std::span<const Vec<Dim>> gradient, std::span<const Vec<Dim>> x,
                          std::span<Mat<Dim>> deformation) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        Mat<Dim> f = Mat<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned)
                continue;
            f += links.factor[k] * p.volume[j] * (x[j] - x[i]) * gradient[k].transpose();
        }
        deformation[i] = f;
    }
}

#define EHM_INSTANTIATE(D)                                                                         \
    template Index mechanical_gradients(const Particles<D> &, const LinkList<D> &,                 \
                                        std::span<Vec<D>>);                                        \
    template void deformation_gradient(const Particles<D> &, const LinkList<D> &,                  \
                                       std::span<const Vec<D>>, std::span<const Vec<D>>,           \
                                       std::span<Mat<D>>);
EHM_INSTANTIATE(2)
EHM_INSTANTIATE(3)
#undef EHM_INSTANTIATE

} // namespace ehm
