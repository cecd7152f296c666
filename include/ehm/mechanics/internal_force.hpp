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

#include <span>

namespace ehm {

template <int Dim>
void internal_force(const Particles<Dim>& particles, const LinkList<Dim>& links,
                    std::span<const Vec<Dim>> gradient, std::span<const Vec<Dim>> reverse_gradient,
                    std::span<const Mat<Dim>> piola,
                    std::span<Vec<Dim>> force);

// reverse_gradient[k] = gradient[reverse[k]] (zero for ghost partners).
template <int Dim>
void gather_reverse_gradients(const LinkList<Dim>& links, std::span<const Vec<Dim>> gradient,
                              std::span<Vec<Dim>> reverse_gradient);

} // namespace ehm
