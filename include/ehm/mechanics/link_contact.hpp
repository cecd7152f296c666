#pragma once
// Frictional contact of broken links (beyond Eq 27: damage.broken_links = "contact",
// docs/model.md "Contact of broken links"). Eq 27 takes a broken link out of every sum, so a
// closed crack carries nothing, not even compression. As in PFC's parallel bond (a frictional
// interface remains when the bond breaks) and in GPD (the paper's reference 4: broken virtual
// bonds bear compression and friction), a broken rock-rock link, or one cut by a closed
// (zero-width) flaw, becomes a contact between its two particles across the crack's plane.
// As PFC's smooth joint, the contact acts along the plane's normal m (the flaw's, or the
// failure plane of the break: fracture/failure_criteria.hpp), not along the line of the
// particle centres: on a lattice, pairs inclined to a crack would otherwise press harder as
// the faces slide (the faces' steps interlock), and no crack could slide. With the relative
// displacement u = (x_j - x_i) - (X_j - X_i) and a pair stiffness k_ij = kappa V_i V_j / L:
//   normal:     compression only, while the faces overlap: d = u0.m - u.m > 0, F_n = k_ij d
//               along m, u0 the relative displacement at the break (0 for a closed flaw), so
//               that a contact starts without a jump of force;
//   tangential: a stored spring s in the plane (Cundall-Strack): each step's tangential
//               relative motion is added to s, and F_t = beta k_ij s is capped at tan(phi_r)
//               F_n (sliding: s shrinks to the cap, and the friction's work on the slip,
//               tan(phi_r) F_n (|s| - |s_cap|), is the dissipated energy). s is reset when
//               the faces open. A velocity-sign
//               friction law would chatter.
// The link list holds every pair ever linked, so no contact search is needed: a pair whose
// faces slid past each other by more than the pair's distance no longer touches, and new
// pairs are not found (a documented limit). m is fixed in the reference frame
// (total-Lagrangian, small rotations).
//
// Gather form: each particle sums over its own links, and both directions of a pair hold
// negated normals and springs (IEEE negation is exact), so the forces are equal and opposite,
// the result does not depend on the thread count, and momentum is conserved. The energies and
// counts are kept per slot and summed in slot order when read, so they do not depend on the
// thread or rank count either. Point particles
// carry no rotation: a closed pair that turns rigidly stores tangential spring force (a known
// limit of point-particle contact, small in compression tests).
//
// A contact platen (loading.platens.interface = "contact") is the same contact on the links
// between the rock and the platen rows, normal to the loading face, closed at the reference
// distance and with a friction of its own: the rock's end rows are free surfaces that the
// platen presses, instead of rows bonded to a rigid layer (which are compliant,
// docs/validation.md).
//
// Storage is sparse: per link only a 32-bit slot (-1: no contact), and per contact (each
// direction of a pair) a slot of 48 bytes in 2D, appended as links become contacts. A table
// per link would cost 41 bytes per link, a kilobyte per particle, in every run with contact
// platens (bench/README.md "Memory"). Slots are appended in the order of the (serial) calls
// to enable, so their order does not depend on the thread count.
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace ehm {

class Distribution;

// One direction of a contact pair. Trivially copyable and without padding (the tail bytes are
// members): kept in checkpoints as its bytes, the same bytes in every run.
template <int Dim> struct ContactSlot {
    double touch = 0.0;               // u.m where the faces touch
    std::array<double, Dim> shear{};  // s of j relative to i, in the plane
    std::array<double, Dim> normal{}; // m, oriented from i to j
    std::int32_t link = -1;           // k = i -> j
    std::uint8_t kind = 0;            // 1 crack or flaw, 2 platen
    std::array<std::uint8_t, 3> unused{};
};
static_assert(sizeof(ContactSlot<2>) == 48 && sizeof(ContactSlot<3>) == 64);

struct ContactParameters {
    double kappa = 0.0;       // pair stiffness constant, k_ij = kappa V_i V_j / L (Pa / m^Dim)
    double shear_ratio = 0.5; // beta = k_t / k_n
    double friction = 0.0;    // tan(phi_r)
    double platen_friction = 0.0; // tan of loading.platens.friction_angle
    bool cracks = true;           // broken links become contacts (damage.broken_links)
};

// The kappa for which a closed lattice of contacts normal to `axis` (every link of an interior
// particle a contact) carries uniaxial strain eps along `axis` with the P-wave modulus M:
// the pair virial of the homogeneous strain, sigma = eps kappa / 2 sum_j V_j L_ij n_a^2 = M eps,
// with the sum of the fullest neighbourhood among the particles with `eligible` set (on a
// square or cubic lattice the sum is the same for every axis).
template <int Dim>
double contact_kappa(const Particles<Dim> &particles, const LinkList<Dim> &links,
                     std::span<const std::uint8_t> eligible, double modulus, int axis);

template <int Dim> class LinkContact {
public:
    // eligible: per owned particle, 1 where its broken links become contacts (rock).
    LinkContact(const Particles<Dim> &particles, const LinkList<Dim> &links,
                std::vector<std::uint8_t> eligible, ContactParameters params);

    // Link k (and its reverse) is a contact across the plane of normal `normal` from now on,
    // if both particles are eligible (either sign: it is oriented along the link). The faces
    // touch at u.m = touch: touch_at for a break (the contact starts without a jump of force),
    // 0 for a closed flaw (at the reference distance).
    void enable(LinkIndex k, const Vec<Dim> &normal, double touch = 0.0);
    // The u.m of link k at positions x, along the normal as enable orients it.
    [[nodiscard]] double touch_at(LinkIndex k, const Vec<Dim> &normal,
                                  std::span<const Vec<Dim>> x) const;
    // Link k (and its reverse) between the rock and a platen: a contact across the loading
    // face (normal `normal`), closed at the reference distance, with the platen friction.
    void enable_platen(LinkIndex k, const Vec<Dim> &normal);
    [[nodiscard]] bool enabled(LinkIndex k) const { return slot_[k] >= 0; }
    // The shear spring of link k (zero when it is no contact).
    [[nodiscard]] Vec<Dim> shear_of(LinkIndex k) const;

    // Adds the contact force per unit volume at positions x to `force`, after advancing the
    // shear springs by the relative motion dt v since the last call (dt = 0: no advance).
    void add_forces(std::span<const Vec<Dim>> x, std::span<const Vec<Dim>> v, double dt,
                    std::span<Vec<Dim>> force);

    // Energy stored in the closed contacts at the last add_forces, and dissipated by sliding.
    [[nodiscard]] double stored_energy() const;
    [[nodiscard]] double dissipated() const;
    // Contacts closed at the last add_forces (pairs) and of those, sliding.
    [[nodiscard]] LinkIndex closed() const;
    [[nodiscard]] LinkIndex sliding() const;
    // A distributed run (halo.hpp): add_forces sums this rank's particles only, and updates
    // the slots of their links; collect() gives every rank every slot's state.
    void distribute(const Distribution &distribution);
    void collect();
    // The slots whose link starts at this rank's particles (ascending): its checkpoint
    // piece's (every slot when not distributed).
    [[nodiscard]] std::vector<Index> own_slots() const;
    // Largest stable explicit step if every eligible link were a closed contact (Gershgorin:
    // omega^2 <= max_i 2 sum_j k_ij / (rho V_i); the tangential spring is no stiffer, beta <= 1).
    [[nodiscard]] double stable_step(double density) const;
    [[nodiscard]] const ContactParameters &parameters() const { return params_; }

    // Kept in checkpoints.
    [[nodiscard]] std::vector<std::int32_t> &slot() { return slot_; }
    [[nodiscard]] std::vector<ContactSlot<Dim>> &slots() { return slots_; }
    [[nodiscard]] std::vector<double> &dissipated_for_restore() { return dissipated_; }
    // The stored energies and states of the last force pass: a run resumed at its last step
    // writes its history row and summary from them before any pass.
    [[nodiscard]] std::vector<double> &stored_for_restore() { return stored_; }
    [[nodiscard]] std::vector<std::uint8_t> &state_for_restore() { return state_; }

private:
    const Particles<Dim> &particles_;
    const LinkList<Dim> &links_;
    std::vector<std::uint8_t> eligible_; // per owned particle
    ContactParameters params_;
    // Enables link k and its reverse (k's normal oriented from i to j), if both are eligible.
    void add_pair(LinkIndex k, const Vec<Dim> &normal, double touch, std::uint8_t kind);
    // Link k's normal oriented from i to j (m_k); false when the pair cannot be a contact.
    [[nodiscard]] bool oriented(LinkIndex k, const Vec<Dim> &normal, Vec<Dim> &m_k) const;

    std::vector<std::int32_t> slot_;      // per link: its slot in slots_, or -1
    std::vector<ContactSlot<Dim>> slots_; // per contact direction
    // Per slot: stored energy at the last add_forces (half the pair's), the energy dissipated
    // so far (half the pair's), and 0 open, 1 closed, 2 closed and sliding.
    std::vector<double> stored_, dissipated_;
    std::vector<std::uint8_t> state_;
    const Distribution *distribution_ = nullptr;
    std::vector<Index> own_;         // a distributed run's particles of this rank
    std::vector<int> collect_owner_; // collect()'s buffers, kept between calls
    std::vector<double> collect_values_;
};

} // namespace ehm
