#pragma once
// Internal force of total-Lagrangian SPH (paper Eqs 18 and 27), per unit reference volume:
//     f_i = sum_j f_ij V_j (P_i g_ij - P_j g_ji),       rho0 dv_i/dt = f_i + ...
// with g the mechanical corrected gradients and g_ji the reverse link's, read from the
// partner's row (kinematics.hpp: rows are shared, so they stay in cache). With
// uncorrected gradients g_ji = -g_ij and this is the paper's sum_j V_j (P_i + P_j) grad W_ij;
// the form above keeps the pair forces equal and opposite (momentum is conserved exactly)
// when corrections differ between i and j (free surfaces, broken links).
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/links/link_stencil.hpp"
#include "ehm/mechanics/kinematics.hpp"
#include "ehm/mechanics/stabilisation.hpp"

#include <span>
#include <vector>

namespace ehm {

// The regular interior of the skeleton, swept along runs (link_stencil.hpp): particles on
// one row pattern whose partners are on it too, so that the row a partner reads back is the
// shared one. The runs give the same bits as the gather (`SolidRuns.GiveTheGatherBitForBit`).
template <int Dim> struct SolidRuns {
    LinkStencil<Dim> stencil;
    std::vector<MechanicalLink<Dim>> row; // the shared row, per stencil link
    std::vector<Index> back;              // per stencil link s: the s' with delta[s'] = -delta[s]
    std::vector<double> reference;        // X, component c of particle i at [c * owned + i]
    // Per pass: P, J F^-T, F, x, v component by component, and 1 for a particle with
    // det F > 0 (hourglass term), made by link_forces.
    mutable std::vector<double> fields, attached;

    [[nodiscard]] bool empty() const { return stencil.runs.empty(); }
};

// The runs of a skeleton with these rows (empty when fewer than a few particles would be on
// them).
template <int Dim>
SolidRuns<Dim> solid_runs(const Particles<Dim> &particles, const LinkList<Dim> &links,
                          const MechanicalRows<Dim> &rows);

// Everything the link pass reads, as views (per particle unless marked per link).
template <int Dim> struct LinkForceInputs {
    const MechanicalRows<Dim> *rows = nullptr; // g_ij, g_ji and the hourglass weights
    std::span<const Mat<Dim>> piola;           // P
    // Artificial viscosity (null = off): needs cofactor J F^-T, positions and velocities.
    const ViscosityParameters *viscosity = nullptr;
    std::span<const Mat<Dim>> cofactor;
    std::span<const Vec<Dim>> position, velocity;
    // Hourglass control (off unless `hourglass`): needs F and positions.
    bool hourglass = false;
    std::span<const Mat<Dim>> deformation;
    // The runs of the regular interior (null: every particle by the gather).
    const SolidRuns<Dim> *runs = nullptr;
    // A distributed run's (halo.hpp): the particles whose forces are computed (without runs;
    // the runs and their `others` hold this rank's only), and those whose fields the pass
    // reads (these and their halo), ascending. Empty: every particle.
    std::span<const Index> own, reads;
};

// force_i = internal force + artificial viscosity + hourglass control, in one pass over the
// links (the three terms share every load; see stabilisation.hpp for the last two).
template <int Dim>
void link_forces(const Particles<Dim> &particles, const LinkList<Dim> &links,
                 const LinkForceInputs<Dim> &in, std::span<Vec<Dim>> force);

template <int Dim>
void internal_force(const Particles<Dim> &particles, const LinkList<Dim> &links,
                    const MechanicalRows<Dim> &rows, std::span<const Mat<Dim>> piola,
                    std::span<Vec<Dim>> force);

} // namespace ehm
