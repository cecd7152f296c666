#pragma once
// Normal tractions on sample edges ([[loading.tractions]]): a pressure p on an edge acts on
// the outermost row of rock particles there as a load per unit volume p A_i / V_i along the
// inward normal (A_i = dx^(Dim-1), the face a particle carries; V_i its volume), so the row
// takes p times the edge's area in all. Measured: a 1D column under such a load settles by
// 3.6 / 1.8 / 0.9 % more than p H / M at 20 / 40 / 80 rows (a boundary layer of about 0.7 dx
// at the loaded edge and the base); rejected: the surface term of a uniform stress -p n n,
// b_i = p n (n . sum_j V_j (g_ij - g_ji)) over two horizons, which makes a uniform stress an
// exact discrete equilibrium but settled 7.4 / 3.8 / 1.9 % too far (its loads alternate in
// sign from row to row and drive the lattice's odd-even mode). The load is the total stress
// on the edge: in a coupled run the skeleton takes all of it unless the edge is drained
// (docs/model.md, Edge tractions).
#include "ehm/setup/solid_setup.hpp"
#include "ehm/time/stage.hpp"

#include <string>
#include <vector>

namespace ehm {

template <int Dim> class EdgeTractions {
public:
    // Throws InputError (at the traction) when its edge has no rock particle.
    EdgeTractions(const Scenario &sc, const SolidSetup<Dim> &solid);

    [[nodiscard]] bool empty() const { return loaded_.empty(); }
    // Links broke: a loaded particle that is now detached (no regular correction matrix left:
    // every mechanical link broken, or the rest in a narrow cone; kinematics.hpp) carries no
    // traction (nothing holds it; a fragment would be driven off).
    void links_changed(const SolidModel<Dim> &solid);
    // Sets the skeleton's edge load for time t (each pressure at its ramp's value). Only does
    // work while a ramp is rising or on the first call.
    void apply(double t, SolidModel<Dim> &solid);
    // Per traction: the mean displacement of its loaded particles along the inward normal
    // (settlement, positive when the edge moves in).
    [[nodiscard]] double displacement(std::size_t k, const SolidModel<Dim> &solid) const;
    // Per traction: "top_displacement_m" and so on, for the history columns.
    [[nodiscard]] std::vector<std::string> column_names() const;
    [[nodiscard]] Index loaded_particles(std::size_t k) const { return Index(loaded_[k].size()); }
    // The total load of traction k per unit pressure (N/Pa; area, or length in 2D, times the
    // inward normal): the edge's area when the load is consistent.
    [[nodiscard]] Vec<Dim> total_per_pascal(std::size_t k) const;

private:
    const Scenario &sc_;
    const SolidSetup<Dim> &setup_;
    std::vector<std::vector<Index>> loaded_;  // per traction: its row
    std::vector<std::vector<Vec<Dim>>> unit_; // per traction and loaded particle: b_i at 1 Pa
    std::vector<Vec<Dim>> inward_;            // per traction
    std::vector<Vec<Dim>> load_;              // per particle
    std::vector<std::uint8_t> detached_;      // per particle
    bool steady_ = false;                     // every ramp is complete and the load set
};

// The tractions as the stepper's stage: each step's load at its middle, detached rows let go
// after breaks (and after a restore), a settlement column per traction in history.csv.
template <int Dim> class TractionStage final : public Stage {
public:
    TractionStage(EdgeTractions<Dim> &tractions, SolidModel<Dim> &solid)
        : tractions_(tractions), solid_(solid) {}
    void register_fields(Registry &registry) override {
        const auto names = tractions_.column_names();
        for (std::size_t k = 0; k < names.size(); ++k)
            registry.history.add_column(names[k],
                                        [this, k] { return tractions_.displacement(k, solid_); });
    }
    void start() override { tractions_.apply(0.0, solid_); }
    void restored() override { tractions_.links_changed(solid_); }
    void begin_step(StepWindow &w) override { tractions_.apply(w.middle, solid_); }
    void links_changed(const StepWindow &, const LinkBreaks &) override {
        tractions_.links_changed(solid_);
    }

private:
    EdgeTractions<Dim> &tractions_;
    SolidModel<Dim> &solid_;
};

} // namespace ehm
