#pragma once
// The TLSPH rock skeleton: state (positions, velocities), the force evaluation that chains
// kinematics -> stress -> internal force + artificial viscosity + hourglass control, and
// velocity-Verlet steps with prescribed velocity components (platens, fixed particles) and
// optional mass-proportional damping.
#include "ehm/mechanics/elastic_law.hpp"
#include "ehm/mechanics/internal_force.hpp"
#include "ehm/mechanics/kinematics.hpp"
#include "ehm/mechanics/link_contact.hpp"
#include "ehm/mechanics/stabilisation.hpp"

#include <span>
#include <vector>

namespace ehm {

class Distribution;

struct SolidParameters {
    double density = 0.0; // rho0
    double young = 0.0;   // E, for the hourglass term
    LinearElastic law;
    ViscosityParameters viscosity; // alpha = beta = 0 disables it
    double hourglass = 0.0;        // C of the hourglass term
    double damping = 0.0;          // 1/s, a_i -= damping v_i
    double kernel_at_zero = 1.0;   // W(0)
    // > 0: the lattice spacing; the rows of gradients and hourglass weights are then made from
    // lattice offsets and stored once per neighbourhood (kinematics.hpp). 0: from X_j - X_i.
    double lattice_spacing = 0.0;
};

template <int Dim> class SolidModel {
public:
    SolidModel(const Particles<Dim> &particles, const LinkList<Dim> &links, SolidParameters params);

    // Components of velocity that are prescribed: mask bit d set = v_d held at `value[d]`.
    void prescribe(Index i, std::uint8_t mask, const Vec<Dim> &value);

    // For checkpoints: the state a step starts from is the positions, the velocities and the
    // forces of the last evaluation (the first half kick uses them), with the link factors
    // (restored by the caller, then links_restored()).
    [[nodiscard]] std::span<Vec<Dim>> force_for_restore() { return force_; }
    // F and the Cauchy stress of the last evaluation, which readers between steps (the
    // coupling) use: after links broke they belong to the gradients before the breaks, so a
    // resumed run restores them rather than evaluating them again.
    [[nodiscard]] std::span<Mat<Dim>> deformation_for_restore() { return f_; }
    [[nodiscard]] std::span<Mat<Dim>> cauchy_for_restore() { return sigma_; }

    // Scales every prescribed velocity (a smooth start of the platens).
    void set_prescribed_scale(double s) {
        held_scale_ = s;
        apply_prescribed();
    }

    // A body force per unit volume on every particle that is not fully held.
    void set_body_force(const Vec<Dim> &b) { body_ = b; }
    // A force per unit volume per particle (the pore water's push, hydro_coupling.hpp), added
    // like the body force until the next call; empty clears it.
    void set_particle_load(std::span<const Vec<Dim>> load) {
        load_.assign(load.begin(), load.end());
    }
    [[nodiscard]] std::span<const Vec<Dim>> particle_load() const { return load_; }
    // A second load of the same kind, for the edge tractions (sim/edge_tractions.hpp), kept
    // apart from the pore water's so that each owner replaces only its own.
    void set_edge_load(std::span<const Vec<Dim>> load) {
        edge_load_.assign(load.begin(), load.end());
    }

    // The contact of broken links (link_contact.hpp), evaluated with the forces; null: none.
    void set_contact(LinkContact<Dim> *contact) { contact_ = contact; }
    [[nodiscard]] const LinkContact<Dim> *contact() const { return contact_; }

    // After links of these particles broke (their f_ij changed; each listed once): recomputes
    // their rows of corrected gradients and hourglass weights, which their partners read too.
    // Returns how many of them are now detached (see kinematics.hpp).
    Index links_changed(std::span<const Index> touched);
    // After the link factors were restored: every row made again, shared as at the start.
    void links_restored();
    // Detached (kinematics.hpp): no regular correction matrix left, every mechanical link
    // broken or the rest in a narrow cone. Read from the gradients, which follow the link
    // factors (a resumed run agrees), not from F, known only after the next evaluation.
    [[nodiscard]] bool detached(Index i) const;

    // F, P and force per unit volume for the current state; the contacts' shear springs
    // advance by the motion dt v of the drift before it (0: none, as at the start).
    void evaluate_forces(double dt = 0.0);
    // One velocity-Verlet step (kick, drift, forces, kick).
    void step(double dt);
    // The same in two parts, for a load that must be read at the new positions before the
    // second kick (the Biot-coupled pore pressure): kick, drift, forces; then the kick.
    void kick_drift(double dt);
    void kick(double dt);
    // Largest stable step: omega_max from power iteration on the linearised stiffness (small
    // displacements about the reference state, hourglass term included), reduced for the
    // damping and the artificial viscosity (see the .cpp); with contact, no longer than the
    // step of a closed contact lattice. Distributed (after distribute()), each rank evaluates
    // its own particles and the result is one rank's to the bit.
    [[nodiscard]] double stable_step(int iterations = 100) const;

    [[nodiscard]] std::span<Vec<Dim>> position() { return x_; }
    [[nodiscard]] std::span<Vec<Dim>> velocity() { return v_; }
    [[nodiscard]] std::span<const Vec<Dim>> position() const { return x_; }
    [[nodiscard]] std::span<const Vec<Dim>> velocity() const { return v_; }
    [[nodiscard]] std::span<const Vec<Dim>> force() const { return force_; }
    [[nodiscard]] std::span<const Mat<Dim>> deformation() const { return f_; }
    [[nodiscard]] std::span<const Mat<Dim>> cauchy() const { return sigma_; }
    // g_ij, g_ji and the hourglass weights (kinematics.hpp).
    [[nodiscard]] const MechanicalRows<Dim> &rows() const { return rows_; }
    [[nodiscard]] const SolidParameters &parameters() const { return params_; }

    // sum_i 1/2 rho0 V_i |v_i|^2
    [[nodiscard]] double kinetic_energy() const;
    // sum_i V_i 1/2 sigma_i : e_i (the stored energy of the linear law at small strain)
    [[nodiscard]] double strain_energy() const;
    // Particle i's power of the prescribed motion: - sum over its held components of
    // V_i f_i,d v_i,d.
    [[nodiscard]] double external_power(Index i) const;
    // Particle i's power of the particle and edge loads and of the body force: sum over its
    // free components of V_i (load_i,d + edge_load_i,d + b_d) v_i,d.
    [[nodiscard]] double load_power(Index i) const;

    // A distributed run (parallel/halo.hpp): from now on each step moves this rank's particles
    // only; before each evaluation their halo's positions and velocities arrive, and after F
    // the halo's F, from which this rank makes the halo's stresses as their owners do (the
    // same bits). The link factors and rows stay every particle's (every rank applies every
    // break). The contact, if any, is distributed with it.
    void distribute(Distribution &distribution);
    // Every rank receives every particle's positions, velocities, forces, F and stress (and
    // the contacts' state): before output and checkpoints. Nothing on one rank.
    void collect();
    // f(i) for each of this rank's particles (every particle on one rank), in parallel.
    template <class F> void for_own(const F &f) const {
        const bool all = distribution_ == nullptr;
        const Index n = all ? particles_.owned : static_cast<Index>(own_.size());
#pragma omp parallel for schedule(static)
        for (Index t = 0; t < n; ++t)
            f(all ? t : own_[t]);
    }
    // This rank's particles, and those with their halo, ascending (empty on one rank).
    [[nodiscard]] std::span<const Index> own() const {
        return own_;
    }
    [[nodiscard]] std::span<const Index> reads() const {
        return reads_;
    }

private:
    // Eqs 12-14 at one particle: sigma, P = J sigma F^-T and J F^-T from F (zero when J <= 0).
    void stress_of(const Mat<Dim> &f, Mat<Dim> &sigma, Mat<Dim> &piola, Mat<Dim> &cofactor) const;
    // The link-force inputs of the elastic part (Eq 18/27 and the hourglass term) for P, F, x.
    [[nodiscard]] LinkForceInputs<Dim> elastic_inputs(std::span<const Mat<Dim>> piola,
                                                      std::span<const Mat<Dim>> deformation,
                                                      std::span<const Vec<Dim>> x) const;
    void apply_prescribed();
    // What the rows are made from (spacing, hourglass weight).
    [[nodiscard]] MechanicalRowInputs row_inputs() const;

    const Particles<Dim> &particles_;
    const LinkList<Dim> &links_;
    SolidParameters params_;
    MechanicalRows<Dim> rows_;
    SolidRuns<Dim> runs_; // the regular interior, swept along runs (internal_force.hpp)
    std::vector<std::uint8_t> row_alone_; // per particle: its row is its own (renewed after breaks)
    std::vector<Vec<Dim>> x_, v_, force_;
    std::vector<Mat<Dim>> f_, sigma_, piola_, cofactor_; // cofactor = J F^-T
    Vec<Dim> body_ = Vec<Dim>::Zero();
    std::vector<Vec<Dim>> load_;      // empty or one per owned particle
    std::vector<Vec<Dim>> edge_load_; // empty or one per owned particle
    std::vector<std::uint8_t> held_;
    std::vector<Vec<Dim>> held_value_;
    double held_scale_ = 1.0;
    LinkContact<Dim> *contact_ = nullptr;
    Distribution *distribution_ = nullptr; // a distributed run's; null on one rank
    std::vector<Index> own_, reads_;
    // The runs of this rank's particles only (after the runs were made again).
    void keep_own_runs();
};

} // namespace ehm
