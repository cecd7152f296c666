#include "ehm/sim/crack_analysis.hpp"

#include <cmath>

namespace ehm {

template <int Dim> std::vector<FlawTip<Dim>> flaw_tips(const std::vector<Slot<Dim>> &slots) {
    std::vector<FlawTip<Dim>> tips;
    for (std::size_t f = 0; f < slots.size(); ++f) {
        const auto &s = slots[f];
        if (s.circle)
            continue;
        for (int end = 0; end < 2; ++end) {
            const double sign = end == 0 ? -1.0 : 1.0;
            FlawTip<Dim> t;
            t.flaw = static_cast<int>(f);
            t.end = end;
            t.outward = sign * s.axes.col(0);
            t.normal = s.axes.col(1);
            t.at = s.center + s.half[0] * t.outward;
            tips.push_back(t);
        }
    }
    return tips;
}

template <int Dim>
CrackAnalysis<Dim>::CrackAnalysis(std::vector<FlawTip<Dim>> tips, double spacing, double tip_radius,
                                  long initiation_links)
    : tips_(std::move(tips)), state_(tips_.size()), radius_(tip_radius * spacing),
      needed_(initiation_links) {}

template <int Dim>
void CrackAnalysis<Dim>::record(const LoadState &load, const std::vector<BreakEvent> &events,
                                const std::vector<Vec<Dim>> &midpoints) {
    if (!events.empty() && !first_)
        first_ = load;
    for (std::size_t e = 0; e < events.size(); ++e) {
        const bool tension = events[e].mode == FailureMode::Tension;
        (tension ? tension_ : shear_) += 1;
        for (std::size_t t = 0; t < tips_.size(); ++t) {
            const auto &tip = tips_[t];
            auto &st = state_[t];
            const Vec<Dim> d = midpoints[e] - tip.at;
            // In-plane distance: the components along the flaw and its normal.
            const double a = d.dot(tip.outward), b = d.dot(tip.normal);
            const double r = std::hypot(a, b);
            // Shear-crack initiation: the same count of shear breaks in the tip zone, whatever
            // broke first there (the paper's quasi-coplanar shear cracks after the wing cracks).
            if (!tension && r <= radius_ && st.shear_count < needed_ && ++st.shear_count == needed_)
                st.shear_initiation = load;
            Cluster *c = r <= radius_ ? &st.zone : r <= 3.0 * radius_ ? &st.ring : nullptr;
            if (!c || c->count >= needed_)
                continue;
            ++c->count;
            c->tension += tension;
            c->sum += midpoints[e];
            if (c == &st.zone && c->count == needed_) {
                st.initiation = load;
                st.position = c->sum / static_cast<double>(needed_);
                st.mode = 2 * c->tension >= needed_ ? FailureMode::Tension : FailureMode::Shear;
            }
            if (c == &st.ring && c->count == needed_) {
                const Vec<Dim> dir = c->sum / static_cast<double>(needed_) - tip.at;
                const double along = dir.dot(tip.outward), across = dir.dot(tip.normal);
                st.angle_deg = std::atan2(std::abs(across), along) * 180.0 / M_PI;
                st.angle_at = load;
            }
        }
    }
}

template <int Dim> std::optional<LoadState> CrackAnalysis<Dim>::first_initiation() const {
    std::optional<LoadState> best;
    for (const auto &st : state_)
        if (st.initiation && (!best || st.initiation->step < best->step))
            best = st.initiation;
    return best;
}

template <int Dim> nlohmann::json CrackAnalysis<Dim>::tips_json() const {
    auto load_json = [](const LoadState &l) {
        return nlohmann::json{{"step", l.step},
                              {"time_s", l.time},
                              {"nominal_stress_Pa", l.stress},
                              {"nominal_strain", l.strain}};
    };
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t t = 0; t < tips_.size(); ++t) {
        const auto &tip = tips_[t];
        const auto &st = state_[t];
        nlohmann::json j;
        j["flaw"] = tip.flaw;
        j["end"] = tip.end == 0 ? "minus" : "plus";
        j["tip_m"] = std::vector<double>(tip.at.data(), tip.at.data() + Dim);
        if (st.initiation) {
            auto init = load_json(*st.initiation);
            init["position_m"] = std::vector<double>(st.position.data(), st.position.data() + Dim);
            init["mode"] = mode_name(st.mode);
            j["initiation"] = init;
        } else {
            j["initiation"] = nullptr;
        }
        j["shear_initiation"] = st.shear_initiation ? load_json(*st.shear_initiation) : nullptr;
        if (st.angle_deg) {
            j["initiation_angle_deg"] = *st.angle_deg;
            j["angle_measured_at_step"] = st.angle_at->step;
        } else {
            j["initiation_angle_deg"] = nullptr;
        }
        out.push_back(j);
    }
    return out;
}

template <int Dim> std::vector<double> CrackAnalysis<Dim>::state() const {
    std::vector<double> out;
    auto load = [&](const std::optional<LoadState> &l) {
        out.push_back(l ? 1.0 : 0.0);
        out.push_back(l ? static_cast<double>(l->step) : 0.0);
        out.push_back(l ? l->time : 0.0);
        out.push_back(l ? l->stress : 0.0);
        out.push_back(l ? l->strain : 0.0);
    };
    auto cluster = [&](const Cluster &c) {
        out.push_back(static_cast<double>(c.count));
        out.push_back(static_cast<double>(c.tension));
        for (int d = 0; d < Dim; ++d)
            out.push_back(c.sum[d]);
    };
    out.push_back(static_cast<double>(tension_));
    out.push_back(static_cast<double>(shear_));
    load(first_);
    for (const auto &st : state_) {
        cluster(st.zone);
        cluster(st.ring);
        load(st.initiation);
        for (int d = 0; d < Dim; ++d)
            out.push_back(st.position[d]);
        out.push_back(static_cast<double>(st.mode));
        out.push_back(st.angle_deg ? 1.0 : 0.0);
        out.push_back(st.angle_deg.value_or(0.0));
        load(st.angle_at);
        out.push_back(static_cast<double>(st.shear_count));
        load(st.shear_initiation);
    }
    return out;
}

template <int Dim> void CrackAnalysis<Dim>::restore(const std::vector<double> &in) {
    std::size_t at = 0;
    auto next = [&] { return in.at(at++); };
    auto load = [&](std::optional<LoadState> &l) {
        const bool has = next() != 0.0;
        LoadState s;
        s.step = static_cast<long>(next());
        s.time = next(), s.stress = next(), s.strain = next();
        l = has ? std::optional<LoadState>(s) : std::nullopt;
    };
    auto cluster = [&](Cluster &c) {
        c.count = static_cast<long>(next());
        c.tension = static_cast<long>(next());
        for (int d = 0; d < Dim; ++d)
            c.sum[d] = next();
    };
    tension_ = static_cast<long>(next());
    shear_ = static_cast<long>(next());
    load(first_);
    for (auto &st : state_) {
        cluster(st.zone);
        cluster(st.ring);
        load(st.initiation);
        for (int d = 0; d < Dim; ++d)
            st.position[d] = next();
        st.mode = static_cast<FailureMode>(static_cast<int>(next()));
        const bool has_angle = next() != 0.0;
        const double angle = next();
        st.angle_deg = has_angle ? std::optional<double>(angle) : std::nullopt;
        load(st.angle_at);
        st.shear_count = static_cast<long>(next());
        load(st.shear_initiation);
    }
    if (at != in.size())
        throw std::runtime_error("crack analysis state: size mismatch");
}

template std::vector<FlawTip<2>> flaw_tips(const std::vector<Slot<2>> &);
template std::vector<FlawTip<3>> flaw_tips(const std::vector<Slot<3>> &);
template class CrackAnalysis<2>;
template class CrackAnalysis<3>;

} // namespace ehm
