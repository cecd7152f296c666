#pragma once
// The virtual links: every pair of particles closer than the horizon in the reference
// configuration, built once and never rebuilt (total Lagrangian). Stored as CSR over owned
// particles: links of i are [offset[i], offset[i+1]). Per link: the partner (owned or ghost),
// the reverse link j->i (or -1 for a ghost partner), the reference vector X_j - X_i, the
// kernel value and derivative, the corrected gradient B_i grad_i W_ij, and the interaction
// factor f_ij (1 intact, 0 cut or broken; paper Eq 27). Seepage, mechanics and damage share
// these arrays.
#include "ehm/geom/flaw.hpp"
#include "ehm/geom/particles.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace ehm {

using LinkIndex = std::int64_t;

template <int Dim> struct LinkList {
    std::vector<LinkIndex> offset; // size owned + 1
    std::vector<std::int32_t> partner;
    std::vector<LinkIndex> reverse; // -1 when the partner is a ghost
    std::vector<Vec<Dim>> r0;       // X_j - X_i
    std::vector<double> w;          // W(|r0|)
    std::vector<double> dwdr;       // W'(|r0|)
    std::vector<Vec<Dim>> grad;     // corrected reference gradient, seepage (all links)
    std::vector<double> factor;     // f_ij

    [[nodiscard]] LinkIndex size() const { return static_cast<LinkIndex>(partner.size()); }
};

// Finds the links with a cell list and fills kernel values. Links whose segment crosses a
// slot are cut (f_ij = 0), except links between two particles of the same water-filled slot;
// a link to a ghost is tested against the slots mirrored like the ghost.
template <int Dim>
LinkList<Dim> build_links(const Particles<Dim> &particles, double horizon_radius,
                          const std::vector<Slot<Dim>> &slots, const Box<Dim> &walls);

// Bonet-Lok correction: grad = B_i grad W with B_i = [sum_j V_j grad W_ij (x) (X_j - X_i)]^-1
// over all links, so that sum_j V_j (phi_j - phi_i) grad_ij is exact for linear phi, at free
// edges too. A particle with a near-singular matrix (fewer than Dim independent links) keeps
// the uncorrected gradient scaled by Dim / trace. Returns the number of such particles.
template <int Dim> Index correct_gradients(const Particles<Dim> &particles, LinkList<Dim> &links);

// D_i = 1 - sum_j f_ij V_j / sum_j V_j (guide, Eq 6): the volume-weighted broken fraction,
// over the links no longer than max_length (the mechanical links when they are limited to the
// nearest ring). With `body` (per particle), links between particles of different bodies (rock
// and a contact platen: not bonded, so not broken either) are not counted.
template <int Dim>
void link_damage(const Particles<Dim> &particles, const LinkList<Dim> &links,
                 std::span<double> damage,
                 double max_length = std::numeric_limits<double>::infinity(),
                 std::span<const std::uint8_t> body = {});

} // namespace ehm
