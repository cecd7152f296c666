#include "ehm/coupling/pore_pressure_force.hpp"

namespace ehm {

template <int Dim>
void pore_pressure_force(const Particles<Dim> &p, const LinkList<Dim> &links, double biot,
                         std::span<const double> pressure, std::span<const std::uint8_t> water,
                         std::span<Vec<Dim>> force, std::span<const Index> only) {
    const bool all = only.empty();
    const Index n = all ? p.owned : static_cast<Index>(only.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = all ? t : only[t];
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const LinkIndex back = links.reverse[k];
            const Vec<Dim> &g_ij = links.grad(i, k);
            const Vec<Dim> g_ji = back >= 0 ? links.grad(j, back) : Vec<Dim>(-g_ij);
            if (water[j])
                f += p.volume[j] * pressure[j] * (g_ij - g_ji); // the water's traction
            else
                f += p.volume[j] * biot * (pressure[i] * g_ij - pressure[j] * g_ji);
        }
        force[i] = -f; // Eq 13: -div(alpha p I), and -p_w n on flaw faces
    }
}

template <int Dim>
void pore_pressure_link_force(const Particles<Dim> &p, const LinkList<Dim> &links,
                              const MechanicalRows<Dim> &rows, double biot,
                              std::span<const double> pressure, std::span<Vec<Dim>> force,
                              std::span<const Index> only) {
    const bool all = only.empty();
    const Index n = all ? p.owned : static_cast<Index>(only.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = all ? t : only[t];
        const MechanicalLink<Dim> *row = rows.row(i);
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned || links.factor[k] == 0.0)
                continue;
            f += links.factor[k] * p.volume[j] *
                 (pressure[i] * row[k].gradient -
                  pressure[j] * rows.row(j)[links.reverse[k]].gradient);
        }
        force[i] = -biot * f; // Eq 13 in Eq 27: the -alpha p I part of the total stress
    }
}

template void pore_pressure_link_force(const Particles<2> &, const LinkList<2> &,
                                       const MechanicalRows<2> &, double, std::span<const double>,
                                       std::span<Vec<2>>, std::span<const Index>);
template void pore_pressure_link_force(const Particles<3> &, const LinkList<3> &,
                                       const MechanicalRows<3> &, double, std::span<const double>,
                                       std::span<Vec<3>>, std::span<const Index>);
template void pore_pressure_force(const Particles<2> &, const LinkList<2> &, double,
                                  std::span<const double>, std::span<const std::uint8_t>,
                                  std::span<Vec<2>>, std::span<const Index>);
template void pore_pressure_force(const Particles<3> &, const LinkList<3> &, double,
                                  std::span<const double>, std::span<const std::uint8_t>,
                                  std::span<Vec<3>>, std::span<const Index>);

} // namespace ehm
