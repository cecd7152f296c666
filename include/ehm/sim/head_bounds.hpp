#pragma once
// The seepage guard's scale (docs/reliability.md, "run-time guards"): the largest head a stable
// run can reach, from every given pressure and the physics, and the check of the heads
// against it. A diverging explicit step grows geometrically, by |1 - dt lambda| per step, and
// passes any such bound within a few dozen steps; a stable run never comes near it.
//
// Without a source the seepage obeys a maximum principle: heads stay between the smallest and
// the largest given head (held edges and boxes, flaw water with the targets of its ramps, the
// initial pressure). The discrete schemes overshoot it: the paper's two-pass scheme (Eqs 4, 9)
// by its odd-even modes, 0.9 times the given span above the top in the five-spot (22.5 MPa
// beside wells at +-8 MPa) and 10.6 MPa beside a 9.5 MPa inflow (docs/validation.md);
// Brookshaw's scheme stays within the given pressures. With the Biot source a coupled run's
// skeleton adds the undrained pore pressure of its volume change, alpha |J - 1| / S of head.
#include "ehm/config/scenario.hpp"
#include "ehm/core/types.hpp"
#include "ehm/time/stage.hpp"

#include <span>

namespace ehm {

struct HeadBounds {
    double low = 0.0, high = 0.0; // the smallest and the largest given head (m)
    double overshoot = 0.0;       // the scheme's allowance, in multiples of high - low

    // The largest |head| a stable run reaches, at least 1 m: max(|low|, |high|) plus the
    // overshoot of the span plus `undrained` (m, the Biot source's; 0 without it).
    [[nodiscard]] double reach(double undrained = 0.0) const;
};

// The guard stops a run whose heads pass this many times HeadBounds::reach.
inline constexpr double head_guard_factor = 100.0;

// Every pressure the scenario gives (as heads) and the heads of `initial_head` (owned ones).
HeadBounds given_head_bounds(const Scenario &sc, std::span<const double> initial_head);

// The first of the `owned` heads that is not finite or above head_guard_factor * reach.
void check_heads(std::span<const double> head, Index owned, double reach, GuardFailure &failure);

} // namespace ehm
