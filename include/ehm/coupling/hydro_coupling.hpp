#pragma once
// The two-way hydro-mechanical coupling (paper section 3.3, Fig 13): the seepage model of the
// sample and the TLSPH skeleton on the same lattice, matched particle by particle.
//
// The seepage model is built as for a seepage run (seepage_setup.hpp): water-filled flaws keep
// their particles as fixed-pressure reservoirs, mirror ghosts at the walls carry the
// hydraulic edge conditions. The skeleton (solid_setup.hpp) has the platen layers and no
// particles in any flaw. A rock particle of one is the particle of the other in the same
// lattice cell. Each mechanical step (order of docs/model.md, "Coupled step"):
//   1. seepage: with the permeability of the current damage (Eqs 6-7, the larger of the
//      flaw-cut damage of the seepage links and the skeleton's broken-link damage), the
//      seepage takes its own steps while they fit before the mechanical time: several per
//      mechanical step, or one every few of them (subcycling either way);
//   2. the pore water's push on the skeleton for the new heads. coupling.flaw_water =
//      "traction": -alpha div(p I) and the flaw water's pressure on the flaw faces
//      (pore_pressure_force.hpp, Eq 13 in effective-stress form) in the particle load;
//      "pore_pressure" (the paper's reading): the rock particles' p in the stress that the
//      skeleton's links carry (Eqs 13, 14, 27; pore_pressure_link_force), nothing from the
//      flaw water.
//      Either way, when asked, the seepage force of Eq 16 (seepage_force.hpp) is added to the
//      particle load; the skeleton then steps, and its stress is the effective stress of
//      Eq 26.
// Beyond the paper, `coupling.biot_source` adds the skeleton's volume change to the storage
// equation, S dH/dt = div(kappa grad H) - alpha d(tr e)/dt, with tr e = J - 1 of each rock
// particle: the seepage steps of a call share the change of J since the last call in
// proportion to their lengths, so the water the skeleton squeezes out is conserved exactly.
// With Eqs 20-22 (`hydraulics.stress_permeability`) the permeability follows the skeleton's
// mean effective stress and is refreshed before each call's seepage steps.
#include "ehm/parallel/halo.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "ehm/sim/frame_writer.hpp"
#include "ehm/sim/head_bounds.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "ehm/time/stage.hpp"

#include <memory>

namespace ehm {

template <int Dim> class HydroCoupling final : public Stage {
public:
    // Refuses (InputError) a seepage step above the stable limit of the initial permeability,
    // and, with the Biot source, one longer than the mechanical step `mechanical_dt`.
    HydroCoupling(const Scenario &sc, SolidSetup<Dim> &solid, double mechanical_dt);

    // Step 1: seepage steps up to `time`.
    void advance_to(double time);
    // Step 2: the pore water's force on the skeleton, from the current heads.
    void push_skeleton();
    // The skeleton's links of these particles broke (fracture): the damage and permeability
    // follow at the next seepage step, and their volumes are re-read (Biot source).
    void links_broke(std::span<const Index> touched);

    // Per skeleton particle (platens: 0).
    [[nodiscard]] double pressure(Index solid_index) const;
    [[nodiscard]] Vec<Dim> darcy(Index solid_index);
    [[nodiscard]] Vec<Dim> seepage_force(Index solid_index) const;
    [[nodiscard]] double permeability(Index solid_index) const;
    [[nodiscard]] double biot_coefficient() const { return biot_; }

    [[nodiscard]] double pressure_peak() const { return pressure_peak_; }
    [[nodiscard]] double seepage_force_peak() const { return force_peak_; }
    // The same over every rock particle, and where it was (reference position).
    [[nodiscard]] double seepage_force_max() const { return force_max_; }
    [[nodiscard]] const Vec<Dim> &seepage_force_max_at() const { return force_max_at_; }
    [[nodiscard]] Index near_flaw_particles() const { return Index(near_water_.size()); }
    [[nodiscard]] const SeepageStepper<Dim> &run() const { return *run_; }
    [[nodiscard]] const SeepageSample<Dim> &model() const { return *model_; }
    [[nodiscard]] double seepage_dt() const { return dt_; }
    [[nodiscard]] double smallest_seepage_dt() const { return dt_smallest_; }
    // A distributed run (halo.hpp), with the skeleton's distribution: each seepage particle is
    // the rank's of its skeleton twin (flaw water: of its first partner with one), so that a
    // rank's seepage steps and pushes read and write its own skeleton particles; the seepage
    // steps its own particles (SeepageStepper::distribute), and the pushes are made for them.
    // Implicit seepage goes through PETSc (seepage_stepper.hpp); with Eqs 20-22 each rank
    // makes its own particles' permeability from their stress and every rank gathers all.
    void distribute(Distribution &solid_distribution);
    void collect() override;
    // Wall time spent in advance_to and push_skeleton.
    [[nodiscard]] double seconds() const { return seconds_; }

    // The stepper's stage: step 1 before the skeleton's step, or, with the Biot source, at the
    // new positions between its kicks; breaks mark the damage stale.
    void seepage(StepWindow &w) override {
        if (!sc_.coupling.biot_source)
            advance_to(w.end);
    }
    void midstep(StepWindow &w) override {
        if (sc_.coupling.biot_source)
            advance_to(w.end);
    }
    void links_changed(const StepWindow &, const LinkBreaks &b) override { links_broke(b.touched); }
    // The seepage's guard (head_bounds.hpp); with the Biot source the bound grows by the
    // skeleton's undrained pore pressure.
    void guard(GuardFailure &failure) const override;
    void register_fields(Registry &registry) override;
    void restored() override;
    void summary(nlohmann::json &j) const override;
    // The frame fields (pore pressure, Darcy velocity, seepage force, permeability per skeleton
    // particle) and their maps.
    void register_frame_fields(FieldStore &store);
    void add_maps(FrameWriter<Dim> &writer) const;

private:
    void match_particles();
    void choose_seepage_step(double mechanical_dt);
    void refresh_permeability();
    [[nodiscard]] double largest_rate() const;
    // The Biot source of the next seepage steps, which span `span` seconds (head per second).
    void set_biot_source(double span);

    const Scenario &sc_;
    SolidSetup<Dim> &solid_;
    std::unique_ptr<SeepageSample<Dim>> model_;
    std::unique_ptr<SeepageStepper<Dim>> run_;
    std::vector<Index> solid_of_;         // per seepage owned particle; -1 for flaw water
    std::vector<Index> seepage_of_;       // per skeleton particle; -1 for platens
    std::vector<std::uint8_t> water_;     // per seepage particle (ghosts too): flaw water
    std::vector<double> flaw_damage_;     // seepage damage of the flaw cuts alone
    std::vector<double> damage_;          // seepage owned: the damage the permeability uses
    std::vector<Vec<Dim>> seepage_force_; // per seepage owned particle (Eq 16), N/m^3
    std::vector<Vec<Dim>> load_;          // per skeleton particle, N/m^3
    std::vector<double> pore_of_solid_;   // per skeleton particle, Pa (flaw_water pore_pressure)
    std::vector<Vec<Dim>> solid_pore_force_; // per skeleton particle, N/m^3 (the same)
    std::vector<Index> near_water_;       // rock particles within 2 spacings of flaw water
    std::vector<double> volume_seen_;     // per seepage owned particle: J at the last source
    std::vector<double> source_;          // per seepage owned particle: dH/dt of the source
    std::vector<std::uint8_t> rebase_;    // per skeleton particle: gradients changed (breaks)
    HeadBounds head_bounds_; // of the given pressures (the guard)
    double biot_ = 1.0;
    double dt_ = 0.0;                // seepage step in use
    double dt_requested_ = 0.0;      // coupling.seepage_dt, or 0.9 x the stable step
    double stable_times_rate_ = 0.0; // stable step x largest_rate() (explicit)
    double dt_smallest_ = 0.0;
    bool damage_stale_ = false;
    double seconds_ = 0.0;
    std::vector<double> kappa_restored_; // the checkpoint's permeability, set by restored()
    double pressure_peak_ = 0.0, force_peak_ = 0.0, force_max_ = 0.0;
    Vec<Dim> force_max_at_ = Vec<Dim>::Zero();
    // Where force_max_ was first met: the push (counted) and the seepage particle; -1 before
    // the run (or this process) began. Ties between ranks go to the earlier.
    long pushes_ = 0, force_max_push_ = -1;
    Index force_max_index_ = -1;
    std::unique_ptr<Distribution> seepage_distribution_; // a distributed run's
    Distribution *solid_distribution_ = nullptr;
    std::vector<Index> near_water_own_; // near_water_ of this rank (all on one rank)
    // This rank's seepage particles (empty on one rank: all).
    [[nodiscard]] std::span<const Index> own_seepage() const;
    void gather_force_max();
};

} // namespace ehm
