#include "ehm/mechanics/stabilisation.hpp"

#include <cmath>

namespace ehm {

template <int Dim>
void hourglass_weights(const Particles<Dim> &p, const LinkList<Dim> &links, double coefficient,
                       double young, double w0, std::span<double> weight) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const double r2 = reference_vector(p, links, i, k).squaredNorm();
            weight[k] = j >= p.owned ? 0.0
                                     : 0.5 * coefficient * links.factor[k] * p.volume[j] *
                                           (links.kernel_value(p, i, k) / w0) * young / r2;
        }
}

template void hourglass_weights(const Particles<2> &, const LinkList<2> &, double, double, double,
                                std::span<double>);
template void hourglass_weights(const Particles<3> &, const LinkList<3> &, double, double, double,
                                std::span<double>);

} // namespace ehm
