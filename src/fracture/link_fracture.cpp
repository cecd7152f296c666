#include "ehm/fracture/link_fracture.hpp"

#include <algorithm>
#include <limits>
#include <omp.h>

namespace ehm {

template <int Dim>
LinkFracture<Dim>::LinkFracture(const Particles<Dim> &p, LinkList<Dim> &links,
                                std::vector<double> tensile, std::vector<double> cohesion,
                                std::vector<std::uint8_t> breakable, FailureCriteria criteria)
    : particles_(p), links_(links), tensile_(std::move(tensile)), cohesion_(std::move(cohesion)),
      breakable_(std::move(breakable)), criteria_(criteria), tension_margin_(p.owned),
      shear_margin_(p.owned) {}

template <int Dim>
std::vector<BreakEvent> LinkFracture<Dim>::break_links(std::span<const Mat<Dim>> stress) {
    auto events = failing_links(stress);
    break_events(events);
    return events;
}

template <int Dim> void LinkFracture<Dim>::break_events(std::span<const BreakEvent> events) {
    auto &L = links_;
    for (const auto &e : events) { // Eq 27: f_ij = f_ji = 0
        L.factor[e.link] = 0.0;
        L.factor[L.reverse[e.link]] = 0.0;
    }
}

template <int Dim>
std::vector<BreakEvent> LinkFracture<Dim>::failing_links(std::span<const Mat<Dim>> stress,
                                                         std::span<const Index> own,
                                                         std::span<const Index> reads) {
    const Index n = particles_.owned;
    constexpr double never = -std::numeric_limits<double>::infinity();
    const bool all = own.empty();
    // Per particle margins: their pair mean bounds the link's margin from above (convexity).
    const Index marked = all ? n : static_cast<Index>(reads.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < marked; ++t) {
        const Index i = all ? t : reads[t];
        const auto [s_max, s_min] = principal_extremes<Dim>(stress[i]);
        tension_margin_[i] =
            criteria_.tension ? criteria_.tension_margin(s_max, tensile_[i]) : never;
        shear_margin_[i] =
            criteria_.shear ? criteria_.shear_margin(s_max, s_min, cohesion_[i]) : never;
    }
    found_.resize(static_cast<std::size_t>(omp_get_max_threads()));
    for (auto &f : found_)
        f.clear();
    auto &L = links_;
#pragma omp parallel
    {
        auto &mine = found_[static_cast<std::size_t>(omp_get_thread_num())];
        const Index tested = all ? n : static_cast<Index>(own.size());
#pragma omp for schedule(static)
        for (Index t = 0; t < tested; ++t) {
            const Index i = all ? t : own[t];
            if (!breakable_[i])
                continue;
            // Only links to a later partner: each pair is tested (and written) once.
            for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
                const Index j = L.partner[k];
                if (j <= i || j >= n || !breakable_[j] || L.factor[k] == 0.0)
                    continue;
                if (tension_margin_[i] + tension_margin_[j] < 0.0 &&
                    shear_margin_[i] + shear_margin_[j] < 0.0)
                    continue;
                const Mat<Dim> link_stress = 0.5 * (stress[i] + stress[j]); // Eq 26
                const auto [s_max, s_min] = principal_extremes<Dim>(link_stress);
                const double tensile = 0.5 * (tensile_[i] + tensile_[j]);
                const double cohesion = 0.5 * (cohesion_[i] + cohesion_[j]);
                const auto mode = criteria_.test(s_max, s_min, tensile, cohesion);
                if (mode == FailureMode::None)
                    continue;
                mine.push_back({i, j, k, mode, s_max, s_min});
            }
        }
    }
    std::vector<BreakEvent> events;
    for (const auto &f : found_)
        events.insert(events.end(), f.begin(), f.end());
    std::sort(events.begin(), events.end(), [](const BreakEvent &a, const BreakEvent &b) {
        return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    return events;
}

template class LinkFracture<2>;
template class LinkFracture<3>;

} // namespace ehm
