#include "ehm/mechanics/internal_force.hpp"

namespace ehm {

template <int Dim>
void internal_force(const Particles<Dim>& p, const LinkList<Dim>& links, std::span<const Vec<Dim>> gradient,
                    std::span<const Mat<Dim>> piola, std::span<Vec<Dim>> force) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned || links.factor[k] == 0.0) continue;
            const LinkIndex back = links.reverse[k];
            f += links.factor[k] * p.volume[j] * (piola[i] * gradient[k] - piola[j] * gradient[back]);
        }
        force[i] = f;
    }
}

template void internal_force(const Particles<2>&, const LinkList<2>&, std::span<const Vec<2>>,
                             std::span<const Mat<2>>, std::span<Vec<2>>);
template void internal_force(const Particles<3>&, const LinkList<3>&, std::span<const Vec<3>>,
                             std::span<const Mat<3>>, std::span<Vec<3>>);

} // namespace ehm
