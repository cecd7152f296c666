#include "ehm/sim/head_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace ehm {

double HeadBounds::reach(double undrained) const {
    const double top = std::max(std::abs(low), std::abs(high)) + overshoot * (high - low);
    return std::max(1.0, top + std::abs(undrained));
}

HeadBounds given_head_bounds(const Scenario &sc, std::span<const double> initial_head) {
    std::vector<double> given{sc.hydraulics.initial_pressure / water_unit_weight};
    for (const auto &b : sc.hydraulics.boundaries) // edges (mirror ghosts) and boxes
        given.push_back(b.pressure / water_unit_weight);
    for (const auto &f : sc.flaws) // a ramped flaw's target, not its start at 0
        if (f.water_pressure)
            given.push_back(*f.water_pressure / water_unit_weight);
    given.insert(given.end(), initial_head.begin(), initial_head.end());
    const auto [low, high] = std::minmax_element(given.begin(), given.end());
    // Twice the largest overshoot measured for the paper scheme; Brookshaw's scheme keeps the
    // maximum principle, with a margin for its small corrected-gradient overshoots.
    const double overshoot = sc.seepage.scheme == SeepageScheme::Brookshaw ? 0.5 : 2.0;
    return {*low, *high, overshoot};
}

void check_heads(std::span<const double> head, Index owned, double reach, GuardFailure &failure) {
    for (Index i = 0; i < owned; ++i) {
        const double h = head[i];
        if (std::isfinite(h) && std::abs(h) <= head_guard_factor * reach)
            continue;
        failure.who = "seepage";
        failure.particle = i;
        failure.what = fmt::format("head {} m is beyond {:g} times the {:.4g} m a stable run "
                                   "reaches (the given pressures, the scheme's overshoot and "
                                   "the undrained pore pressure)",
                                   h, head_guard_factor, reach);
        return;
    }
}

} // namespace ehm
