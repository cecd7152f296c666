#pragma once
// Crack analysis written by the program (docs/model.md, "Crack analysis"): per flaw tip, the
// crack initiation and its angle from the flaw plane, from the stream of link breaks.
//
// Tip zone: the disc of radius R = tip_radius x spacing around the tip (3D: around the tip
// line, distances measured in the plane of the flaw's length and normal). Initiation: the
// first step at which the zone holds N = initiation_links broken links (broken links never
// heal, so the cluster is sustained); its position is the mean midpoint of those N links, its
// mode the majority mode (tension on a tie). Initiation angle: the direction from the tip to
// the mean midpoint of the first N broken links in the ring R < r <= 3R, measured from the
// flaw plane's outward direction at that tip (0 deg = straight ahead, 90 deg = normal to the
// flaw), in [0, 180] deg.
#include "ehm/fracture/link_fracture.hpp"
#include "ehm/geom/flaw.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace ehm {

template <int Dim> struct FlawTip {
    int flaw = 0;
    int end = 0;      // 0: centre - half length along the flaw, 1: centre + half length
    Vec<Dim> at;      // tip position
    Vec<Dim> outward; // unit, along the flaw, away from its centre
    Vec<Dim> normal;  // unit, in-plane normal of the flaw
};

// The two tips of every slot-shaped flaw (circles have none).
template <int Dim> std::vector<FlawTip<Dim>> flaw_tips(const std::vector<Slot<Dim>> &slots);

struct LoadState {
    long step = 0;
    double time = 0.0, stress = 0.0, strain = 0.0; // nominal stress (Pa) and strain
};

template <int Dim> class CrackAnalysis {
public:
    CrackAnalysis(std::vector<FlawTip<Dim>> tips, double spacing, double tip_radius,
                  long initiation_links);

    // The breaks of one step, with their link midpoints (current configuration).
    void record(const LoadState &load, const std::vector<BreakEvent> &events,
                const std::vector<Vec<Dim>> &midpoints);

    [[nodiscard]] long tension_breaks() const { return tension_; }
    [[nodiscard]] long shear_breaks() const { return shear_; }
    [[nodiscard]] std::optional<LoadState> first_break() const { return first_; }
    // Earliest initiation over all tips, if any.
    [[nodiscard]] std::optional<LoadState> first_initiation() const;
    [[nodiscard]] nlohmann::json tips_json() const;

    // Everything recorded so far as numbers, for checkpoints, and its restoration.
    [[nodiscard]] std::vector<double> state() const;
    void restore(const std::vector<double> &state);

private:
    struct Cluster {
        long count = 0, tension = 0;
        Vec<Dim> sum = Vec<Dim>::Zero();
    };
    struct TipState {
        Cluster zone, ring;
        std::optional<LoadState> initiation;
        Vec<Dim> position = Vec<Dim>::Zero();
        FailureMode mode = FailureMode::None;
        std::optional<double> angle_deg;
        std::optional<LoadState> angle_at;
        long shear_count = 0; // shear breaks in the tip zone, up to the initiation count
        std::optional<LoadState> shear_initiation;
    };
    std::vector<FlawTip<Dim>> tips_;
    std::vector<TipState> state_;
    double radius_;
    long needed_;
    long tension_ = 0, shear_ = 0;
    std::optional<LoadState> first_;
};

} // namespace ehm
