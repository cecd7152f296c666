#pragma once
// The SPH seepage model (paper section 2, Eqs 1-9 with the guide's corrections).
//
// State is the head H (m) on owned and ghost particles; p = rho_w g H. Two discretisations:
//  - "paper" (Eq 4/9), two passes through the links:
//        v_i     = sum_j kappa_ij V_j (H_i - H_j) grad_ij            (Darcy velocity, -kappa grad
//        H) dH_i/dt = (1/S_i) sum_j V_j (v_i - v_j) . grad_ij             (-(1/S) div v)
//    with kappa_ij = (kappa_i + kappa_j)/2 inside the sum (guide) and corrected gradients;
//  - "brookshaw", one pass:
//        dH_i/dt = (1/S_i) sum_j 2 kappa_ij n_ij V_j (H_i - H_j) W'_ij / r_ij,
//    with n_ij = (n_i + n_j)/2, n_i = Dim / sum_j V_j r_ij (-W'_ij): the lattice sum of the
//    kernel's second moment differs from its integral by an O(1) amount when h is a fixed
//    multiple of dx, which would make the diffusivity wrong at every resolution; n_i makes
//    the operator exact for quadratic fields on a full neighbourhood. The pair average keeps
//    the pair terms antisymmetric, so stored water is conserved.
// Fixed-head particles (reservoirs) have dH/dt = 0; with Brookshaw's scheme a held patch acts
// at its geometric edge (hold_at_crossing). The seepage sums run over every link,
// broken or not (guide): f_ij enters only through the damage, and so the permeability.
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/links/link_stencil.hpp"
#include "ehm/parallel/halo.hpp"
#include "ehm/seepage/seepage_scheme.hpp"

#include <span>
#include <vector>

namespace ehm {

// Eqs 6-7: kappa_t = psi_d kappa_d + (1 - psi_d) kappa_s, psi_d = clamp((D - c1)/(c2 - c1)).
struct PermeabilityLaw {
    double intact = 0.0;  // kappa_s
    double damaged = 0.0; // kappa_d
    double c1 = 0.0, c2 = 0.5;

    [[nodiscard]] double operator()(double damage) const;
};

template <int Dim> class SeepageModel {
public:
    SeepageModel(const Particles<Dim> &particles, const LinkList<Dim> &links, SeepageScheme scheme);

    // Per-particle inputs (owned entries; ghosts are filled from their sources).
    void set_permeability(std::span<const double> owned_permeability);
    void set_storage(std::span<const double> owned_storage);
    void hold(Index i, double head); // make i a fixed-head reservoir
    // Brookshaw scheme: the held head of link k's partner applies where the link enters the
    // held region, at `fraction` (0, 1] of the way from its particle (a Shortley-Weller
    // boundary: H_i + (H_held - H_i) / fraction stands in for the partner's head), so a held
    // patch holds its pressure at its geometric edge and not at its outermost particle centres.
    void hold_at_crossing(LinkIndex k, double fraction);

    // rate = dH/dt for the owned particles. head must be sized size(); its ghost entries and
    // `darcy` (size()) are overwritten. homogeneous = true drops the ghost offsets (the
    // linear part of the operator, for the stability estimate).
    void head_rate(std::span<double> head, std::span<Vec<Dim>> darcy, std::span<double> rate,
                   bool homogeneous = false) const;
    // Darcy velocity alone (ghost heads refreshed first); in a distributed run every rank
    // receives every particle's (an output's read).
    void darcy_velocity(std::span<double> head, std::span<Vec<Dim>> darcy) const;
    // The ghost heads refreshed, after the halo's heads arrived in a distributed run: for a
    // reader of the heads' partners outside the model (the coupling's forces).
    void refresh_heads(std::span<double> head) const;
    // A distributed run (halo.hpp): from now on head_rate computes the rates of this rank's
    // particles only, after receiving its halo's heads, and exchanges the Darcy velocities its
    // divergence reads. Call after the stable step is estimated (it needs every particle).
    void distribute(Distribution &distribution);

    [[nodiscard]] const std::vector<double> &permeability() const { return permeability_; }
    [[nodiscard]] const std::vector<double> &storage() const { return storage_; }
    [[nodiscard]] const std::vector<unsigned char> &fixed() const { return fixed_; }
    [[nodiscard]] const std::vector<double> &fixed_head() const { return fixed_head_; }
    [[nodiscard]] SeepageScheme scheme() const { return scheme_; }
    // Per link: 2 n_ij V_j W'_ij / r_ij of the Brookshaw form (kappa_ij applied at use).
    [[nodiscard]] const std::vector<double> &laplacian_weight() const { return laplacian_weight_; }
    [[nodiscard]] const Particles<Dim> &particles() const { return particles_; }
    [[nodiscard]] const LinkList<Dim> &links() const { return links_; }
    // The runs of the Darcy and divergence passes (link_stencil.hpp).
    [[nodiscard]] const LinkStencil<Dim> &stencil() const { return stencil_; }

private:
    void refresh_ghost_heads(std::span<double> head, bool homogeneous) const;
    // The passes over the particles that `st` sweeps (stencil_ or one of its halves).
    void darcy_pass(std::span<const double> head, std::span<Vec<Dim>> darcy,
                    const LinkStencil<Dim> &st) const;
    void divergence_pass(std::span<const Vec<Dim>> darcy, std::span<double> rate,
                         const LinkStencil<Dim> &st) const;
    // The Brookshaw pass for particle i.
    [[nodiscard]] double brookshaw_rate(std::span<const double> head, Index i) const;
    // head_rate of a distributed run, its exchanges overlapped with the passes.
    void distributed_head_rate(std::span<double> head, std::span<Vec<Dim>> darcy,
                               std::span<double> rate, bool homogeneous) const;
    // The halo's Darcy velocities copied into darcy_soa_, once they arrived.
    void halo_velocities_as_runs(std::span<const Vec<Dim>> darcy) const;

    const Particles<Dim> &particles_;
    const LinkList<Dim> &links_;
    SeepageScheme scheme_;
    std::vector<double> permeability_;     // size(): owned and ghosts
    std::vector<double> storage_;          // owned
    std::vector<unsigned char> fixed_;     // owned
    std::vector<double> fixed_head_;       // owned
    std::vector<double> laplacian_weight_; // per link, Brookshaw scheme only
    LinkStencil<Dim> stencil_;             // the Darcy passes' regular runs
    // A distributed run's stencil_ split: this rank's particles that read no halo value (the
    // plan's interior) and the rest (its border).
    LinkStencil<Dim> interior_stencil_, border_stencil_;
    // The Darcy velocity of the owned particles component by component (x of all, then y ...),
    // for the divergence pass's sweeps along the runs; scratch, rewritten by every Darcy pass.
    mutable std::vector<double> darcy_soa_;
    Distribution *distribution_ = nullptr; // a distributed run's; null on one rank
};

} // namespace ehm
