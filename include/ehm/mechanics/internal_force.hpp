#pragma once
// Internal force of total-Lagrangian SPH (paper Eqs 18 and 27), per unit reference volume:
//     f_i = sum_j f_ij V_j (P_i g_ij - P_j g_ji),       rho0 dv_i/dt = f_i + ...
// with g the mechanical corrected gradients and g_ji the reverse link's, gathered per link
// into `reverse_gradient` (so that the loop streams it instead of jumping around). With
// uncorrected gradients g_ji = -g_ij and this is the paper's sum_j V_j (P_i + P_j) grad W_ij;
// the form above keeps the pair forces equal and opposite (momentum is conserved exactly)
// when corrections differ between i and j (free surfaces, broken links).
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/mechanics/stabilisation.hpp"

#include <span>

namespace ehm {

// Everything the link pass reads, as views (per particle unless marked per link).
template <int Dim> struct LinkForceInputs {
    std::span<const Vec<Dim>> gradient;         // per link, g_ij
    std::span<const Vec<Dim>> reverse_gradient; // per link, g_ji
    std::span<const Mat<Dim>> piola;            // P
    // Artificial viscosity (null = off): needs cofactor J F^-T, positions and velocities.
    const ViscosityParameters *viscosity = nullptr;
    std::span<const Mat<Dim>> cofactor;
    std::span<const Vec<Dim>> position, velocity;
    // Hourglass control (empty weights = off): needs F and positions.
    std::span<const double> hourglass_weight; // per link
    std::span<const Mat<Dim>> deformation;
};

// force_i = internal force + artificial viscosity + hourglass control, in one pass over the
// links (the three terms share every load; see stabilisation.hpp for the last two).
template <int Dim>
void link_forces(const Particles<Dim> &particles, const LinkList<Dim> &links,
                 const LinkForceInputs<Dim> &in, std::span<Vec<Dim>> force);

template <int Dim>
void internal_force(const Particles<Dim> &particles, const LinkList<Dim> &links,
                    std::span<const Vec<Dim>> gradient, std::span<const Vec<Dim>> reverse_gradient,
                    std::span<const Mat<Dim>> piola, std::span<Vec<Dim>> force);

// reverse_gradient[k] = gradient[reverse[k]] (zero for ghost partners).
template <int Dim>
void gather_reverse_gradients(const LinkList<Dim> &links, std::span<const Vec<Dim>> gradient,
                              std::span<Vec<Dim>> reverse_gradient);

} // namespace ehm
