#include "ehm/mechanics/stabilisation.hpp"

namespace ehm {

template <int Dim>
void hourglass_weights(const Particles<Dim> &p, const LinkList<Dim> &links, double coefficient,
                       double young, double w0, std::span<double> weight) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            weight[k] = j >= p.owned ? 0.0
                                     : 0.5 * coefficient * links.factor[k] * p.volume[j] *
                                           (links.w[k] / w0) * young / links.r0[k].squaredNorm();
        }
}

#define EHM_INSTANTIATE(D)                                                                         \
    template void hourglass_weights(const Particles<D> &, const LinkList<D> &, double, double,     \
                                    double, std::span<double>);
EHM_INSTANTIATE(2)
EHM_INSTANTIATE(3)
#undef EHM_INSTANTIATE

} // namespace ehm
