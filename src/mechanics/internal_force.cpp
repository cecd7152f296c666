#include "ehm/mechanics/internal_force.hpp"

namespace ehm {

template <int Dim>
void internal_force(const Particles<Dim>& p, const LinkList<Dim>& links, std::span<const Vec<Dim>> gradient,
                    std::span<const Vec<Dim>> reverse_gradient, std::span<const Mat<Dim>> piola,
                    std::span<Vec<Dim>> force) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned || links.factor[k] == 0.0) continue;
            f += links.factor[k] * p.volume[j] * (piola[i] * gradient[k] - piola[j] * reverse_gradient[k]);
        }
        force[i] = f;
    }
}

template <int Dim>
void gather_reverse_gradients(const LinkList<Dim>& links, std::span<const Vec<Dim>> gradient,
                              std::span<Vec<Dim>> reverse_gradient) {
    const auto n = static_cast<Index>(links.offset.size()) - 1;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k)
            reverse_gradient[k] = links.reverse[k] >= 0 ? gradient[links.reverse[k]] : Vec<Dim>(Vec<Dim>::Zero());
}

#define EHM_INSTANTIATE(D)                                                                                      \
    template void internal_force(const Particles<D>&, const LinkList<D>&, std::span<const Vec<D>>,              \
                                 std::span<const Vec<D>>, std::span<const Mat<D>>, std::span<Vec<D>>);          \
    template void gather_reverse_gradients(const LinkList<D>&, std::span<const Vec<D>>, std::span<Vec<D>>);
EHM_INSTANTIATE(2)
EHM_INSTANTIATE(3)
#undef EHM_INSTANTIATE

} // namespace ehm
