#pragma once
// Breaking virtual links (paper 3.4, Eq 27): after each mechanical step every intact,
// breakable link is tested against the failure criteria with the link stress of Eq 26, and a
// link that fails has f_ij = f_ji = 0 from then on. Links between two rock particles are
// breakable; links to platen particles are not.
//
// A link's strengths are the means of its two particles' (documented in docs/model.md), so the
// test is symmetric and both directions of a pair break together. The scan reads the stresses
// of the step and writes only the links it breaks, so its result does not depend on the thread
// count; the events come back sorted by (i, j).
#include "ehm/fracture/failure_criteria.hpp"
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"

#include <span>
#include <vector>

namespace ehm {

struct BreakEvent {
    Index i = 0, j = 0; // i < j
    LinkIndex link = 0; // the link i -> j
    FailureMode mode = FailureMode::None;
    double s_max = 0.0, s_min = 0.0; // principal stresses of the link stress at the break
};

template <int Dim> class LinkFracture {
public:
    // Per owned particle: tensile strength, cohesion, and whether it can break (rock = 1).
    LinkFracture(const Particles<Dim> &particles, LinkList<Dim> &links, std::vector<double> tensile,
                 std::vector<double> cohesion, std::vector<std::uint8_t> breakable,
                 FailureCriteria criteria);

    // Tests the links against the criteria for these (effective, tension-positive) Cauchy
    // stresses and breaks those that fail. Returns the breaks, sorted by (i, j).
    std::vector<BreakEvent> break_links(std::span<const Mat<Dim>> stress);
    // The two halves of break_links: the links that fail, of the particles `own` (ascending;
    // empty: every particle) with `reads` the particles whose stresses that reads (they and
    // their halo), sorted by (i, j); and Eq 27 for each of `events`.
    [[nodiscard]] std::vector<BreakEvent> failing_links(std::span<const Mat<Dim>> stress,
                                                        std::span<const Index> own = {},
                                                        std::span<const Index> reads = {});
    void break_events(std::span<const BreakEvent> events);

    [[nodiscard]] std::span<const double> tensile_strength() const { return tensile_; }
    [[nodiscard]] std::span<const double> cohesion() const { return cohesion_; }
    [[nodiscard]] const FailureCriteria &criteria() const { return criteria_; }

private:
    const Particles<Dim> &particles_;
    LinkList<Dim> &links_;
    std::vector<double> tensile_, cohesion_;
    std::vector<std::uint8_t> breakable_;
    FailureCriteria criteria_;
    std::vector<double> tension_margin_, shear_margin_; // per particle, this step
    std::vector<std::vector<BreakEvent>> found_;        // per thread
};

} // namespace ehm
