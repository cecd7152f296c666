#include "ehm/mechanics/kinematics.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace ehm {

template <int Dim>
bool mechanical_gradient_of(const Particles<Dim> &p, const LinkList<Dim> &links, Index i,
                            std::span<Vec<Dim>> gradient) {
    Mat<Dim> m = Mat<Dim>::Zero();
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        const Index j = links.partner[k];
        if (j >= p.owned || links.factor[k] == 0.0)
            continue;
        const Vec<Dim> r0 = reference_vector(p, links, i, k);
        const Vec<Dim> g = -links.kernel_slope(r0.norm()) / r0.norm() * r0; // grad_i W
        m += links.factor[k] * p.volume[j] * g * r0.transpose();
    }
    // Guard: a particle left with links on one side only (a fragment, a particle that lost
    // most links) has a nearly singular matrix whose inverse would give huge gradients.
    const auto sv = Eigen::JacobiSVD<Mat<Dim>>(m).singularValues();
    const bool regular = sv[0] > 0 && sv[Dim - 1] > regular_ratio * sv[0];
    const Mat<Dim> b = regular ? Mat<Dim>(m.inverse()) : Mat<Dim>(Mat<Dim>::Zero());
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        const Index j = links.partner[k];
        const bool active = j < p.owned && links.factor[k] != 0.0;
        const Vec<Dim> r0 = reference_vector(p, links, i, k);
        gradient[k] = active ? Vec<Dim>(b * (-links.kernel_slope(r0.norm()) / r0.norm() * r0))
                             : Vec<Dim>(Vec<Dim>::Zero());
    }
    return regular;
}

template <int Dim>
Index mechanical_gradients(const Particles<Dim> &p, const LinkList<Dim> &links,
                           std::span<Vec<Dim>> gradient) {
    Index singular = 0;
#pragma omp parallel for schedule(static) reduction(+ : singular)
    for (Index i = 0; i < p.owned; ++i)
        singular += !mechanical_gradient_of(p, links, i, gradient);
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

template bool mechanical_gradient_of(const Particles<2> &, const LinkList<2> &, Index,
                                     std::span<Vec<2>>);
template Index mechanical_gradients(const Particles<2> &, const LinkList<2> &, std::span<Vec<2>>);
template void deformation_gradient(const Particles<2> &, const LinkList<2> &,
                                   std::span<const Vec<2>>, std::span<const Vec<2>>,
                                   std::span<Mat<2>>);
template bool mechanical_gradient_of(const Particles<3> &, const LinkList<3> &, Index,
                                     std::span<Vec<3>>);
template Index mechanical_gradients(const Particles<3> &, const LinkList<3> &, std::span<Vec<3>>);
template void deformation_gradient(const Particles<3> &, const LinkList<3> &,
                                   std::span<const Vec<3>>, std::span<const Vec<3>>,
                                   std::span<Mat<3>>);

} // namespace ehm
