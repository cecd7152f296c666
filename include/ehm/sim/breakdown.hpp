#pragma once
// Breakdown of pressurised flaws (docs/model.md, "Breakdown"): the first break of a link at
// the wall of a flaw that holds water, the flaw's water pressure at that moment and the
// direction in which the crack leaves the wall.
//
// Wall particle of a flaw: a rock particle within one spacing of the flaw's surface
// (Slot::surface_distance), or one with a nearest-ring link (|X_ij| < 1.5 dx) that the flaw
// cuts. Wall break: a broken link with a wall particle at either end. Breakdown: the first
// step with a wall break. Direction: the axial mean of the polar angles theta_e of the
// reference midpoints of that step's wall breaks about the flaw centre, measured from +x
// (in the x-z plane in 3D), 1/2 atan2(sum sin 2 theta_e, sum cos 2 theta_e), in (-90, 90] deg;
// its concentration |sum exp(2 i theta_e)| / n is 1 when every break lies on one axis through
// the centre and 0 when they are spread evenly around it. The same over the wall breaks up to
// the step at which they number N = damage.initiation_links or more (`early`), which may take
// several steps; all of that step's wall breaks count.
#include "ehm/fracture/link_fracture.hpp"
#include "ehm/geom/flaw.hpp"
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace ehm {

// A flaw whose water pressure rises as pressure x cosine_ramp(t, ramp).
struct PressurisedFlaw {
    int flaw = 0;
    double pressure = 0.0; // Pa, full value
    double ramp = 0.0;     // s
};

template <int Dim> class WallBreakdown {
public:
    // `rock`: per owned particle, whether it is rock (platens have no wall).
    WallBreakdown(const std::vector<Slot<Dim>> &slots, const Particles<Dim> &particles,
                  const LinkList<Dim> &links, const std::vector<std::uint8_t> &rock, double spacing,
                  std::vector<PressurisedFlaw> flaws, long direction_links);

    // The breaks of one step, which ends at `time`.
    void record(long step, double time, const std::vector<BreakEvent> &events);

    [[nodiscard]] bool any() const { return !flaws_.empty(); }
    [[nodiscard]] Index wall_particles(std::size_t k) const { return wall_count_[k]; }
    [[nodiscard]] bool is_wall(std::size_t k, Index i) const { return wall_[k][i] != 0; }
    // One object per pressurised flaw, in flaw order.
    [[nodiscard]] nlohmann::json json() const;

    // Everything recorded so far as numbers, for checkpoints, and its restoration.
    [[nodiscard]] std::vector<double> state() const;
    void restore(const std::vector<double> &state);

private:
    struct Axial { // sums of the doubled polar angles
        long count = 0;
        double c = 0.0, s = 0.0;
        void add(double theta) { ++count, c += std::cos(2 * theta), s += std::sin(2 * theta); }
        [[nodiscard]] double direction_deg() const;
        [[nodiscard]] double concentration() const;
    };
    struct FlawState {
        bool broke = false;
        long step = 0;
        double time = 0.0, pressure = 0.0;
        Axial first;          // the wall breaks of the breakdown step
        Axial early;          // the first N wall breaks
        long early_step = -1; // the step at which early reached N
    };
    [[nodiscard]] double polar_angle(std::size_t k, const BreakEvent &e) const;

    const Particles<Dim> &particles_;
    std::vector<PressurisedFlaw> flaws_;
    std::vector<Vec<Dim>> centers_;
    std::vector<std::vector<std::uint8_t>> wall_; // per pressurised flaw, per owned particle
    std::vector<Index> wall_count_;
    std::vector<FlawState> state_;
    long needed_;
};

} // namespace ehm
