#include "ehm/sim/breakdown.hpp"

#include "ehm/time/ramp.hpp"

#include <cmath>
#include <stdexcept>

namespace ehm {

template <int Dim> double WallBreakdown<Dim>::Axial::direction_deg() const {
    double deg = 0.5 * std::atan2(s, c) * 180.0 / M_PI; // (-90, 90]
    return deg <= -90.0 ? deg + 180.0 : deg;
}

template <int Dim> double WallBreakdown<Dim>::Axial::concentration() const {
    return count > 0 ? std::hypot(c, s) / static_cast<double>(count) : 0.0;
}

template <int Dim>
WallBreakdown<Dim>::WallBreakdown(const std::vector<Slot<Dim>> &slots,
                                  const Particles<Dim> &particles, const LinkList<Dim> &links,
                                  const std::vector<std::uint8_t> &rock, double spacing,
                                  std::vector<PressurisedFlaw> flaws, long direction_links)
    : particles_(particles), flaws_(std::move(flaws)), state_(flaws_.size()),
      needed_(direction_links) {
    const Index n = particles.owned;
    const double nearest = 1.5 * spacing;
    for (const auto &f : flaws_) {
        const auto &slot = slots.at(static_cast<std::size_t>(f.flaw));
        centers_.push_back(slot.center);
        std::vector<std::uint8_t> wall(n, 0);
        Index count = 0;
        for (Index i = 0; i < n; ++i) {
            if (!rock[i])
                continue;
            bool near = slot.surface_distance(particles.position[i]) <= spacing * (1.0 + 1e-9);
            for (LinkIndex k = links.offset[i]; k < links.offset[i + 1] && !near; ++k)
                near = reference_vector(particles, links, i, k).norm() < nearest &&
                       slot.crosses(particles.position[i], particles.position[links.partner[k]]);
            wall[i] = near;
            count += near;
        }
        wall_.push_back(std::move(wall));
        wall_count_.push_back(count);
    }
}

template <int Dim>
double WallBreakdown<Dim>::polar_angle(std::size_t k, const BreakEvent &e) const {
    const Vec<Dim> m = 0.5 * (particles_.position[e.i] + particles_.position[e.j]) - centers_[k];
    return std::atan2(m[Dim - 1], m[0]); // from +x, towards +y (2D) or +z (3D)
}

template <int Dim>
void WallBreakdown<Dim>::record(long step, double time, const std::vector<BreakEvent> &events) {
    for (std::size_t k = 0; k < flaws_.size(); ++k) {
        auto &st = state_[k];
        const bool first_step = !st.broke, early_open = st.early_step < 0;
        if (!first_step && !early_open)
            continue;
        // Every wall break of a step counts, so that a step's symmetric breaks stay together.
        for (const auto &e : events) {
            if (!wall_[k][e.i] && !wall_[k][e.j])
                continue;
            const double theta = polar_angle(k, e);
            if (first_step) {
                st.broke = true;
                st.first.add(theta);
            }
            if (early_open)
                st.early.add(theta);
        }
        if (first_step && st.broke) {
            st.step = step;
            st.time = time;
            st.pressure = flaws_[k].pressure * cosine_ramp(time, flaws_[k].ramp);
        }
        if (early_open && st.early.count >= needed_)
            st.early_step = step;
    }
}

template <int Dim> nlohmann::json WallBreakdown<Dim>::json() const {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t k = 0; k < flaws_.size(); ++k) {
        const auto &st = state_[k];
        nlohmann::json j;
        j["flaw"] = flaws_[k].flaw;
        j["wall_particles"] = wall_count_[k];
        if (st.broke) {
            j["step"] = st.step;
            j["time_s"] = st.time;
            j["pressure_Pa"] = st.pressure;
            j["direction_deg"] = st.first.direction_deg();
            j["direction_concentration"] = st.first.concentration();
            j["wall_breaks"] = st.first.count;
        } else {
            for (const char *key : {"step", "time_s", "pressure_Pa", "direction_deg",
                                    "direction_concentration", "wall_breaks"})
                j[key] = nullptr;
        }
        if (st.early_step >= 0)
            j["early"] = {{"wall_breaks", st.early.count},
                          {"step", st.early_step},
                          {"direction_deg", st.early.direction_deg()},
                          {"direction_concentration", st.early.concentration()}};
        else
            j["early"] = nullptr;
        out.push_back(j);
    }
    return out;
}

template <int Dim> std::vector<double> WallBreakdown<Dim>::state() const {
    std::vector<double> out;
    auto axial = [&](const Axial &a) {
        out.push_back(static_cast<double>(a.count));
        out.push_back(a.c);
        out.push_back(a.s);
    };
    for (const auto &st : state_) {
        out.push_back(st.broke ? 1.0 : 0.0);
        out.push_back(static_cast<double>(st.step));
        out.push_back(st.time);
        out.push_back(st.pressure);
        axial(st.first);
        axial(st.early);
        out.push_back(static_cast<double>(st.early_step));
    }
    return out;
}

template <int Dim> void WallBreakdown<Dim>::restore(const std::vector<double> &in) {
    std::size_t at = 0;
    auto next = [&] { return in.at(at++); };
    auto axial = [&](Axial &a) {
        a.count = static_cast<long>(next());
        a.c = next();
        a.s = next();
    };
    for (auto &st : state_) {
        st.broke = next() != 0.0;
        st.step = static_cast<long>(next());
        st.time = next();
        st.pressure = next();
        axial(st.first);
        axial(st.early);
        st.early_step = static_cast<long>(next());
    }
    if (at != in.size())
        throw std::runtime_error("breakdown state: size mismatch");
}

template class WallBreakdown<2>;
template class WallBreakdown<3>;

} // namespace ehm
