#include "ehm/coupling/seepage_force.hpp"

#include "ehm/core/types.hpp"

namespace ehm {

template <int Dim>
void kernel_average(const Particles<Dim> &p, const LinkList<Dim> &links, double w0,
                    std::span<const Vec<Dim>> value, std::span<Vec<Dim>> average) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        double weight = p.volume[i] * w0;
        Vec<Dim> sum = weight * value[i];
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const double w = p.volume[j] * links.w[k];
            weight += w;
            sum += w * value[j];
        }
        average[i] = sum / weight;
    }
}

template <int Dim>
void seepage_force(const Particles<Dim> &p, const LinkList<Dim> &links, double w0, double porosity,
                   std::span<const double> permeability, std::span<const Vec<Dim>> darcy,
                   std::span<const Vec<Dim>> skeleton, std::span<Vec<Dim>> force) {
    kernel_average(p, links, w0, darcy, force); // <v_w>, into the output
    std::vector<Vec<Dim>> solid;
    if (!skeleton.empty()) {
        solid.resize(static_cast<std::size_t>(p.owned));
        // The skeleton velocity of ghosts is not tracked: average over the real partners only.
        std::vector<Vec<Dim>> padded(static_cast<std::size_t>(p.size()), Vec<Dim>::Zero());
        std::copy(skeleton.begin(), skeleton.begin() + p.owned, padded.begin());
        for (Index g = 0; g < p.ghosts(); ++g)
            padded[p.owned + g] = skeleton[p.ghost[g].source];
        kernel_average(p, links, w0, std::span<const Vec<Dim>>(padded), std::span<Vec<Dim>>(solid));
    }
    const double n2 = porosity * porosity;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        const double kappa = permeability[i];
        const Vec<Dim> relative = skeleton.empty() ? force[i] : Vec<Dim>(force[i] - solid[i]);
        force[i] = kappa > 0 ? Vec<Dim>(n2 * water_unit_weight / kappa * relative)
                             : Vec<Dim>(Vec<Dim>::Zero());
    }
}

#define EHM_INSTANTIATE(D)                                                                         \
    template void kernel_average(const Particles<D> &, const LinkList<D> &, double,                \
                                 std::span<const Vec<D>>, std::span<Vec<D>>);                      \
    template void seepage_force(const Particles<D> &, const LinkList<D> &, double, double,         \
                                std::span<const double>, std::span<const Vec<D>>,                  \
                                std::span<const Vec<D>>, std::span<Vec<D>>);
EHM_INSTANTIATE(2)
EHM_INSTANTIATE(3)
#undef EHM_INSTANTIATE

} // namespace ehm
