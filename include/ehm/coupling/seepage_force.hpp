#pragma once
// The seepage ("osmotic") force of the pore water on the rock skeleton, paper Eq 16, and the
// stress-dependent permeability of Eq 20: the first pieces of the hydro-mechanical coupling.
//
// Eq 16, per unit volume (N/m^3), guide "Mechanics":
//     F_s = n^2 (rho_w g / kappa) (v_w - v_s),     F_w = -F_s,
// evaluated with Darcy's law in its continuum form, v_w / kappa = -grad H:
//     F_s,i = n^2 rho_w g ( <-grad H>_i - <v_s / kappa>_i ),
// <.>_i the kernel (Shepard) average sum_j V_j phi_j W_ij / sum_j V_j W_ij over i and its links
// (Eq 27's last term enters the body force kernel-averaged), grad H the corrected SPH gradient.
// Choice: the discrete Darcy velocity of Eq 4 carries the per-link permeability average of
// Eq 8, so beside a permeability jump (intact rock along a crack) v_i / kappa_i is far from
// -grad H_i (6.5 times too large beside a channel 100 times more permeable, measured); the
// head gradient is not. With uniform permeability the two agree; with a still skeleton
// F_s = -n^2 grad p.
//
// Eq 20 is written compression positive, kappa = kappa_0 exp(-a (sigma_m - alpha p) / H')
// (guide). With the tension-positive total stress sigma of this code, sigma_m = -tr(sigma)/3,
// and the same law reads
//     kappa = kappa_0 exp(a (tr(sigma)/3 + alpha p) / H'),
// the exponent being a times the tension-positive effective mean stress over H': a compressive
// effective mean stress lowers the permeability. a = 0 disables it.
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"

#include <cmath>
#include <span>

namespace ehm {

class Distribution;

// The kernel average of a per-particle vector over each owned particle and its links
// (ghost partners included: they carry their sources' values), self term included.
template <int Dim>
void kernel_average(const Particles<Dim> &particles, const LinkList<Dim> &links,
                    double kernel_at_zero, std::span<const Vec<Dim>> value,
                    std::span<Vec<Dim>> average, std::span<const Index> only = {});

// Eq 16 for every owned particle: F_s from the heads (per particle, ghosts current), the
// skeleton velocity (owned particles only; empty for a still skeleton), the porosity n and the
// permeabilities (m/s, ghosts included). Sealed particles (zero permeability) get no force.
// In a distributed run (halo.hpp), for this rank's particles, with their halo's heads
// current: the halo's head gradients arrive between the two passes.
template <int Dim>
void seepage_force(const Particles<Dim> &particles, const LinkList<Dim> &links,
                   double kernel_at_zero, double porosity, std::span<const double> permeability,
                   std::span<const double> head, std::span<const Vec<Dim>> skeleton_velocity,
                   std::span<Vec<Dim>> force, Distribution *distribution = nullptr);

// The owned particles next to flaw water, where the summary reads the peak seepage force:
// those not `excluded` with a link of at most `distance` to an owned `water` particle.
template <int Dim>
std::vector<Index> near_water(const Particles<Dim> &particles, const LinkList<Dim> &links,
                              std::span<const std::uint8_t> water,
                              std::span<const std::uint8_t> excluded, double distance);

// Eq 20, tension positive: kappa_0 exp(a (tr sigma / 3 + alpha p) / H').
inline double stress_permeability(double kappa0, double a, double modulus, double mean_stress,
                                  double biot, double pressure) {
    return a == 0.0 ? kappa0 : kappa0 * std::exp(a * (mean_stress + biot * pressure) / modulus);
}

} // namespace ehm
