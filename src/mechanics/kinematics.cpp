#include "ehm/mechanics/kinematics.hpp"

#include "ehm/links/kernel.hpp"
#include "ehm/links/link_rows.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace ehm {

template <int Dim>
bool mechanical_row(const Particles<Dim> &p, const LinkList<Dim> &links,
                    const MechanicalRowInputs &in, Index i, MechanicalLink<Dim> *out) {
    const LinkIndex k0 = links.offset[i], k1 = links.offset[i + 1];
    const auto active = [&](LinkIndex k) {
        return links.partner[k] < p.owned && links.factor[k] != 0.0;
    };
    Mat<Dim> m = Mat<Dim>::Zero();
    for (LinkIndex k = k0; k < k1; ++k) {
        if (!active(k))
            continue;
        const Vec<Dim> r0 = gradient_offset(p, links, in.spacing, i, k);
        const Vec<Dim> g = -links.kernel_slope(r0.norm()) / r0.norm() * r0; // grad_i W
        m += links.factor[k] * p.volume[links.partner[k]] * g * r0.transpose();
    }
    // Guard: a particle left with links on one side only (a fragment, a particle that lost
    // most links) has a nearly singular matrix whose inverse would give huge gradients.
    const auto sv = Eigen::JacobiSVD<Mat<Dim>>(m).singularValues();
    const bool regular = sv[0] > 0 && sv[Dim - 1] > regular_ratio * sv[0];
    const Mat<Dim> b = regular ? Mat<Dim>(m.inverse()) : Mat<Dim>(Mat<Dim>::Zero());
    const CubicSpline<Dim> kernel(links.radius);
    for (LinkIndex k = k0; k < k1; ++k) {
        MechanicalLink<Dim> &link = out[k - k0];
        if (!active(k)) {
            link = MechanicalLink<Dim>{};
            continue;
        }
        const Vec<Dim> r0 = gradient_offset(p, links, in.spacing, i, k);
        const double r = r0.norm();
        link.gradient = b * (-links.kernel_slope(r) / r * r0);
        link.hourglass = in.hourglass.coefficient == 0.0
                             ? 0.0
                             : in.hourglass(links.factor[k], p.volume[links.partner[k]],
                                            kernel.value(r), r0.squaredNorm());
    }
    return regular;
}

template <int Dim>
Index mechanical_rows(const Particles<Dim> &p, const LinkList<Dim> &links,
                      const MechanicalRowInputs &in, MechanicalRows<Dim> &rows) {
    return share_rows(
        links, p.owned,
        [&](Index i, MechanicalLink<Dim> *out) { return mechanical_row(p, links, in, i, out); },
        rows);
}

template <int Dim>
Index renew_mechanical_rows(const Particles<Dim> &p, const LinkList<Dim> &links,
                            const MechanicalRowInputs &in, std::span<const Index> touched,
                            MechanicalRows<Dim> &rows, std::vector<std::uint8_t> &alone) {
    return renew_rows(
        links, touched,
        [&](Index i, MechanicalLink<Dim> *out) { return mechanical_row(p, links, in, i, out); },
        rows, alone);
}

template <int Dim>
void deformation_gradient(const Particles<Dim> &p, const LinkList<Dim> &links,
                          const MechanicalRows<Dim> &rows, std::span<const Vec<Dim>> x,
                          std::span<Mat<Dim>> deformation, std::span<const Index> only) {
    const bool all = only.empty();
    const Index n = all ? p.owned : static_cast<Index>(only.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = all ? t : only[t];
        const MechanicalLink<Dim> *row = rows.row(i);
        Mat<Dim> f = Mat<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned)
                continue;
            f += links.factor[k] * p.volume[j] * (x[j] - x[i]) * row[k].gradient.transpose();
        }
        deformation[i] = f;
    }
}

template bool mechanical_row(const Particles<2> &, const LinkList<2> &, const MechanicalRowInputs &,
                             Index, MechanicalLink<2> *);
template Index mechanical_rows(const Particles<2> &, const LinkList<2> &,
                               const MechanicalRowInputs &, MechanicalRows<2> &);
template Index renew_mechanical_rows(const Particles<2> &, const LinkList<2> &,
                                     const MechanicalRowInputs &, std::span<const Index>,
                                     MechanicalRows<2> &, std::vector<std::uint8_t> &);
template void deformation_gradient(const Particles<2> &, const LinkList<2> &,
                                   const MechanicalRows<2> &, std::span<const Vec<2>>,
                                   std::span<Mat<2>>, std::span<const Index>);
template bool mechanical_row(const Particles<3> &, const LinkList<3> &, const MechanicalRowInputs &,
                             Index, MechanicalLink<3> *);
template Index mechanical_rows(const Particles<3> &, const LinkList<3> &,
                               const MechanicalRowInputs &, MechanicalRows<3> &);
template Index renew_mechanical_rows(const Particles<3> &, const LinkList<3> &,
                                     const MechanicalRowInputs &, std::span<const Index>,
                                     MechanicalRows<3> &, std::vector<std::uint8_t> &);
template void deformation_gradient(const Particles<3> &, const LinkList<3> &,
                                   const MechanicalRows<3> &, std::span<const Vec<3>>,
                                   std::span<Mat<3>>, std::span<const Index>);

} // namespace ehm
