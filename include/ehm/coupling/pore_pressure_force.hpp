#pragma once
// The pore water's push on the skeleton (Biot, paper Eq 13), in effective-stress form.
//
// Eq 13 with the guide's sign: the total stress of the rock is sigma = sigma' - alpha p I,
// sigma' the elastic (effective) stress the skeleton computes; the water in a flaw carries
// -p_w I. The elastic part acts through the mechanical links (internal_force.hpp); the
// pressure part is discretised here, through the seepage links, in the pair form of the
// internal force:
//     f_i = - sum_j V_j [ alpha (p_i g_ij - p_j g_ji)   for a rock (or ghost) partner j
//                         p_j (g_ij - g_ji)             for a flaw-water partner j ],
// g_ij the corrected reference gradient of the seepage link, g_ji its reverse link's (for a
// ghost partner -g_ij: the ghosts complete the neighbourhood, so both correction matrices are
// close to the interior one).
//  - Inside the rock the first line is -alpha grad p, exact for a linear p. The seepage links
//    are never broken, so a crack is water at the pressure of its faces.
//  - At a rock face that borders flaw water the second line is the water's traction p_w on the
//    face: sum_j V_j (g_ij - g_ji) over a full neighbourhood vanishes, so over the water
//    partners it is minus the free-surface term of the rock partners, which adds up to the
//    face area (exactly, for a flat face along a lattice axis; tests/unit/test_coupling.cpp).
//    Why not -alpha grad p through the water too: the SPH gradient of the jump from p_w to
//    the rock's pressure spreads it over both sides of the face, and the water particles,
//    held in place, would keep half of it (a hole under pressure in impermeable rock opened
//    half as much as Lame's).
//  - The traction is spread over the first two rows (81 % and 19 % for a flat face): its
//    resultant acts 0.69 spacings inside the rock, a first-order error for curved faces
//    (docs/validation.md, Lame).
//  - Uniform p everywhere (rock and water): the face particles get (1 - alpha) p, the
//    effective-stress face condition sigma'.n = -(1 - alpha) p n.
//  - At the sample's walls the seepage has mirror ghosts, so the first line has no surface
//    term there: the pore pressure at an outer edge acts as if balanced by an equal confining
//    pressure (a jacketed sample); exact where the edges are drained (p = 0).
// Small strain: the pressure acts on the reference configuration (J F^-T = I).
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/mechanics/kinematics.hpp"

#include <cstdint>
#include <span>

namespace ehm {

// pressure: per particle (Pa), ghosts current; water: per particle, 1 for flaw water (ghosts
// as their sources). force: per owned particle (N/m^3); meaningless for the water itself.
template <int Dim>
void pore_pressure_force(const Particles<Dim> &particles, const LinkList<Dim> &links, double biot,
                         std::span<const double> pressure, std::span<const std::uint8_t> water,
                         std::span<Vec<Dim>> force, std::span<const Index> only = {});

// coupling.flaw_water = "pore_pressure", the paper's reading (Eqs 13, 14, 16 and 27 hold no
// face load): the pore pressure of the rock enters the total stress sigma' - alpha p I that the
// skeleton's intact links carry (Eq 27), and the flaw water acts through nothing else. In the
// pair form of the internal force, at small strain (J F^-T = I), over the mechanical links:
//     f_i = - sum_j f_ij V_j alpha (p_i g_ij - p_j g_ji),
// g_ij the skeleton's corrected gradients (kinematics.hpp), so a broken link carries no
// pressure either. Inside the rock it is -alpha grad p; at a free face, a flaw face or a
// crack face its surface term pulls the face outwards until sigma' = alpha p I: the faces are
// free of total traction (a free block at uniform p carries no total stress), and a
// water-filled flaw in dry, impermeable rock exerts nothing. Kept as a particle load (not in
// the stress) so that its work enters the energy balance like the other loads.
// pressure: per skeleton particle (Pa; platens 0). force: per skeleton particle (N/m^3).
// Both functions: for the particles `only` (ascending; empty: every owned particle).
template <int Dim>
void pore_pressure_link_force(const Particles<Dim> &particles, const LinkList<Dim> &links,
                              const MechanicalRows<Dim> &rows, double biot,
                              std::span<const double> pressure, std::span<Vec<Dim>> force,
                              std::span<const Index> only = {});

} // namespace ehm
