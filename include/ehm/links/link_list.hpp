#pragma once
// The virtual links: every pair of particles closer than the horizon in the reference
// configuration, built once and never rebuilt (total Lagrangian). Stored as CSR over owned
// particles: links of i are [offset[i], offset[i+1]). Per link: the partner (owned or ghost),
// the reverse link j->i (or -1 for a ghost partner), the interaction factor f_ij (1 intact, 0
// cut or broken; paper Eq 27), one byte; the corrected gradient B_i grad_i W_ij once
// `correct_gradients` made it (the seepage's links; the solid keeps rows of its own,
// kinematics.hpp), stored once for particles with equal rows (`LinkGradients`); and, when asked
// for (the kernel averages of a coupled run's every step), the kernel value: 9 bytes per link
// (17 with the value), and the gradients' rows. Not stored: the reference vector X_j - X_i,
// recomputed from the reference positions (`reference_vector`), and the kernel's slope, needed only
// where gradients are made (`kernel_slope`). Seepage, mechanics and damage share these arrays.
// Partner and reverse are 32-bit: a rank holds fewer than 2^31 links.
#include "ehm/geom/flaw.hpp"
#include "ehm/geom/particles.hpp"
#include "ehm/links/kernel.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace ehm {

using LinkIndex = std::int64_t;

// Per-link values stored once per distinct row: link k of particle i has pool[shift[i] + k].
// Particles with equal rows share one (the interior of a regular lattice, where one stencil
// serves every particle), so the interior costs a shift per particle instead of a value per
// link; particles near edges, flaws, breaks and ghosts keep rows of their own (link_rows.hpp
// builds them).
template <class T> struct LinkRows {
    std::vector<LinkIndex> shift; // per owned particle
    std::vector<T> pool;

    [[nodiscard]] bool empty() const { return shift.empty(); }
    [[nodiscard]] const T &operator()(Index i, LinkIndex k) const {
        return pool[static_cast<std::size_t>(shift[i] + k)];
    }
    // Particle i's row, indexed by the link index k: row(i)[k].
    [[nodiscard]] const T *row(Index i) const { return pool.data() + shift[i]; }
};

// The corrected gradients of the seepage's links.
template <int Dim> using LinkGradients = LinkRows<Vec<Dim>>;

template <int Dim> struct LinkList {
    std::vector<LinkIndex> offset; // size owned + 1
    std::vector<std::int32_t> partner;
    std::vector<std::int32_t> reverse; // -1 when the partner is a ghost
    std::vector<double> w;             // W(|X_j - X_i|), or empty (`kernel_value`)
    LinkGradients<Dim> grad;           // corrected reference gradients, or empty (seepage only)
    std::vector<std::uint8_t> factor;  // f_ij: 1 or 0
    double radius = 0.0;               // the kernel's support radius

    [[nodiscard]] LinkIndex size() const { return static_cast<LinkIndex>(partner.size()); }
    // W of link k of particle i: the stored value, or the kernel's (the same bits).
    [[nodiscard]] double kernel_value(const Particles<Dim> &p, Index i, LinkIndex k) const {
        return w.empty()
                   ? CubicSpline<Dim>(radius).value((p.position[partner[k]] - p.position[i]).norm())
                   : w[k];
    }
    // W'(r) of a link of length r.
    [[nodiscard]] double kernel_slope(double r) const {
        return CubicSpline<Dim>(radius).derivative(r);
    }
};

// X_j - X_i of link k of particle i, from the reference positions (total Lagrangian: they
// never move).
template <int Dim>
[[nodiscard]] inline Vec<Dim> reference_vector(const Particles<Dim> &p, const LinkList<Dim> &links,
                                               Index i, LinkIndex k) {
    return p.position[links.partner[k]] - p.position[i];
}

// X_j - X_i of link k for the gradients and weights made once: the lattice offset
// (c_j - c_i) dx for an owned partner when dx > 0, computed alike wherever the offset recurs
// (the positions' own difference varies in its last bits along the lattice, so rows made
// from it would not be equal and could not be shared); X_j - X_i otherwise (ghosts, dx = 0).
template <int Dim>
[[nodiscard]] inline Vec<Dim> gradient_offset(const Particles<Dim> &p, const LinkList<Dim> &links,
                                              double dx, Index i, LinkIndex k) {
    const Index j = links.partner[k];
    if (!(dx > 0.0) || j >= p.owned)
        return reference_vector(p, links, i, k);
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d)
        r[d] = static_cast<double>(p.cell[j][d] - p.cell[i][d]) * dx;
    return r;
}

// Finds the links with a cell list, and stores the kernel values if `kernel_values`. Links
// whose segment crosses a slot are cut (f_ij = 0), except links between two particles of the
// same water-filled slot; a link to a ghost is tested against the slots mirrored like the
// ghost.
template <int Dim>
LinkList<Dim> build_links(const Particles<Dim> &particles, double horizon_radius,
                          const std::vector<Slot<Dim>> &slots, const Box<Dim> &walls,
                          bool kernel_values = true);

// Bonet-Lok correction: grad = B_i grad W with B_i = [sum_j V_j grad W_ij (x) (X_j - X_i)]^-1
// over all links, so that sum_j V_j (phi_j - phi_i) grad_ij is exact for linear phi, at free
// edges too. A particle with a near-singular matrix (fewer than Dim independent links) keeps
// the uncorrected gradient scaled by Dim / trace. Returns the number of such particles.
// With the lattice `spacing` (> 0), the vector to an owned partner is the lattice offset
// (c_j - c_i) dx, computed alike wherever it recurs, so particles with the same neighbourhood
// get the same row bit for bit (X_j - X_i varies in its last bits along the lattice) and it is
// stored once; a row is a function of the particle's own neighbourhood alone, whichever other
// particles a rank or thread holds. 0: X_j - X_i for every link (rows shared only when equal).
template <int Dim>
Index correct_gradients(const Particles<Dim> &particles, LinkList<Dim> &links,
                        double spacing = 0.0);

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
