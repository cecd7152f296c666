#include "ehm/coupling/seepage_force.hpp"

#include "ehm/boundary/ghosts.hpp"
#include "ehm/core/types.hpp"
#include "ehm/parallel/halo.hpp"

namespace ehm {

template <int Dim>
void kernel_average(const Particles<Dim> &p, const LinkList<Dim> &links, double w0,
                    std::span<const Vec<Dim>> value, std::span<Vec<Dim>> average,
                    std::span<const Index> only) {
    const bool all = only.empty();
    const Index n = all ? p.owned : static_cast<Index>(only.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = all ? t : only[t];
        double weight = p.volume[i] * w0;
        Vec<Dim> sum = weight * value[i];
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const double w = p.volume[j] * links.kernel_value(p, i, k);
            weight += w;
            sum += w * value[j];
        }
        average[i] = sum / weight;
    }
}

template <int Dim>
void seepage_force(const Particles<Dim> &p, const LinkList<Dim> &links, double w0, double porosity,
                   std::span<const double> permeability, std::span<const double> head,
                   std::span<const Vec<Dim>> skeleton, std::span<Vec<Dim>> force,
                   Distribution *distribution) {
    // -grad H at every particle (ghosts: their sources' value, mirrored), from the corrected
    // gradient of the seepage (exact for a linear head, whatever the permeabilities).
    const std::span<const Index> only =
        distribution ? distribution->plan().mine() : std::span<const Index>();
    const bool every = only.empty();
    const Index n = every ? p.owned : static_cast<Index>(only.size());
    std::vector<Vec<Dim>> minus_grad(static_cast<std::size_t>(p.size()), Vec<Dim>::Zero());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = every ? t : only[t];
        Vec<Dim> g = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k)
            g += p.volume[links.partner[k]] * (head[i] - head[links.partner[k]]) * links.grad(i, k);
        minus_grad[i] = g;
    }
    if (distribution)
        distribution->exchange(std::span<double>(minus_grad.data()->data(), Dim * p.owned), Dim);
    update_ghost_vectors(p, std::span<Vec<Dim>>(minus_grad));
    kernel_average(p, links, w0, std::span<const Vec<Dim>>(minus_grad), force, only);
    const double n2 = porosity * porosity;
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = every ? t : only[t];
        if (!(permeability[i] > 0)) {
            force[i].setZero();
            continue;
        }
        Vec<Dim> relative = force[i]; // <v_w / kappa> = <-grad H>
        if (!skeleton.empty()) {
            // The skeleton exists only at real particles: its average skips the ghosts.
            double weight = p.volume[i] * w0;
            Vec<Dim> sum = weight * skeleton[i] / permeability[i];
            for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
                const Index j = links.partner[k];
                if (j >= p.owned || !(permeability[j] > 0))
                    continue;
                const double w = p.volume[j] * links.kernel_value(p, i, k);
                weight += w;
                sum += w * skeleton[j] / permeability[j];
            }
            relative -= sum / weight;
        }
        force[i] = n2 * water_unit_weight * relative;
    }
}

template <int Dim>
std::vector<Index> near_water(const Particles<Dim> &p, const LinkList<Dim> &links,
                              std::span<const std::uint8_t> water,
                              std::span<const std::uint8_t> excluded, double distance) {
    std::vector<Index> near;
    for (Index i = 0; i < p.owned; ++i) {
        if (excluded[i])
            continue;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j < p.owned && water[j] && reference_vector(p, links, i, k).norm() <= distance) {
                near.push_back(i);
                break;
            }
        }
    }
    return near;
}

template void kernel_average(const Particles<2> &, const LinkList<2> &, double,
                             std::span<const Vec<2>>, std::span<Vec<2>>, std::span<const Index>);
template void seepage_force(const Particles<2> &, const LinkList<2> &, double, double,
                            std::span<const double>, std::span<const double>,
                            std::span<const Vec<2>>, std::span<Vec<2>>, Distribution *);
template std::vector<Index> near_water(const Particles<2> &, const LinkList<2> &,
                                       std::span<const std::uint8_t>, std::span<const std::uint8_t>,
                                       double);
template void kernel_average(const Particles<3> &, const LinkList<3> &, double,
                             std::span<const Vec<3>>, std::span<Vec<3>>, std::span<const Index>);
template void seepage_force(const Particles<3> &, const LinkList<3> &, double, double,
                            std::span<const double>, std::span<const double>,
                            std::span<const Vec<3>>, std::span<Vec<3>>, Distribution *);
template std::vector<Index> near_water(const Particles<3> &, const LinkList<3> &,
                                       std::span<const std::uint8_t>, std::span<const std::uint8_t>,
                                       double);

} // namespace ehm
