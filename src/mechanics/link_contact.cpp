#include "ehm/mechanics/link_contact.hpp"

#include "ehm/parallel/halo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehm {

template <int Dim>
double contact_kappa(const Particles<Dim> &p, const LinkList<Dim> &links,
                     std::span<const std::uint8_t> eligible, double modulus, int axis) {
    double fullest = 0.0;
    for (Index i = 0; i < p.owned; ++i) {
        if (!eligible[i])
            continue;
        double sum = 0.0;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned || !eligible[j])
                continue;
            const Vec<Dim> r0 = reference_vector(p, links, i, k);
            sum += p.volume[j] * r0[axis] * r0[axis] / r0.norm();
        }
        fullest = std::max(fullest, sum);
    }
    return fullest > 0.0 ? 2.0 * modulus / fullest : 0.0;
}

template <int Dim>
LinkContact<Dim>::LinkContact(const Particles<Dim> &p, const LinkList<Dim> &links,
                              std::vector<std::uint8_t> eligible, ContactParameters params)
    : particles_(p), links_(links), eligible_(std::move(eligible)), params_(params),
      slot_(links.size(), -1) {}

template <int Dim>
bool LinkContact<Dim>::oriented(LinkIndex k, const Vec<Dim> &normal, Vec<Dim> &m_k) const {
    const Index j = links_.partner[k];
    const LinkIndex back = links_.reverse[k];
    if (back < 0 || j >= particles_.owned || !eligible_[j] || !eligible_[links_.partner[back]])
        return false;
    const Vec<Dim> r0 = reference_vector(particles_, links_, links_.partner[back], k);
    const Vec<Dim> m = normal.normalized();
    m_k = r0.dot(m) >= 0.0 ? m : Vec<Dim>(-m);
    return true;
}

template <int Dim>
double LinkContact<Dim>::touch_at(LinkIndex k, const Vec<Dim> &normal,
                                  std::span<const Vec<Dim>> x) const {
    Vec<Dim> m_k;
    if (!oriented(k, normal, m_k))
        return 0.0;
    const Index j = links_.partner[k], i = links_.partner[links_.reverse[k]];
    return ((x[j] - x[i]) - reference_vector(particles_, links_, i, k)).dot(m_k); // both ways
}

template <int Dim>
void LinkContact<Dim>::add_pair(LinkIndex k, const Vec<Dim> &normal, double touch,
                                std::uint8_t kind) {
    Vec<Dim> m_k;
    if (!oriented(k, normal, m_k))
        return;
    const LinkIndex back = links_.reverse[k];
    for (const LinkIndex l : {k, back}) {
        if (slot_[l] < 0) {
            slot_[l] = static_cast<std::int32_t>(slots_.size());
            slots_.emplace_back();
            dissipated_.push_back(0.0);
        }
        auto &s = slots_[slot_[l]];
        s.link = static_cast<std::int32_t>(l);
        s.kind = kind;
        s.touch = touch;
        Eigen::Map<Vec<Dim>>(s.normal.data()) = l == k ? m_k : Vec<Dim>(-m_k);
    }
}

template <int Dim>
void LinkContact<Dim>::enable(LinkIndex k, const Vec<Dim> &normal, double touch) {
    add_pair(k, normal, touch, 1);
}

template <int Dim> void LinkContact<Dim>::enable_platen(LinkIndex k, const Vec<Dim> &normal) {
    add_pair(k, normal, 0.0, 2);
}

template <int Dim> Vec<Dim> LinkContact<Dim>::shear_of(LinkIndex k) const {
    return slot_[k] < 0 ? Vec<Dim>(Vec<Dim>::Zero())
                        : Vec<Dim>(Eigen::Map<const Vec<Dim>>(slots_[slot_[k]].shear.data()));
}

template <int Dim>
void LinkContact<Dim>::add_forces(std::span<const Vec<Dim>> x, std::span<const Vec<Dim>> v,
                                  double dt, std::span<Vec<Dim>> force) {
    const auto &L = links_;
    const auto &vol = particles_.volume;
    const double beta = params_.shear_ratio;
    stored_.resize(slots_.size(), 0.0);
    state_.resize(slots_.size(), 0);
    dissipated_.resize(slots_.size(), 0.0); // (restored with the slots: the same size)
    const bool all = distribution_ == nullptr;
    const Index n = all ? particles_.owned : static_cast<Index>(own_.size());
#pragma omp parallel for schedule(static)
    for (Index t = 0; t < n; ++t) {
        const Index i = all ? t : own_[t];
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            if (slot_[k] < 0)
                continue;
            const auto slot = static_cast<std::size_t>(slot_[k]);
            auto &c = slots_[slot];
            const Index j = L.partner[k];
            const Eigen::Map<const Vec<Dim>> m(c.normal.data());
            const Vec<Dim> r0 = particles_.position[j] - particles_.position[i]; // X_j - X_i
            const Vec<Dim> u = (x[j] - x[i]) - r0; // relative displacement of j
            const double overlap = c.touch - u.dot(m);
            Eigen::Map<Vec<Dim>> s(c.shear.data());
            stored_[slot] = 0.0;
            state_[slot] = 0;
            // Open, or slid past each other by more than their distance: no force, no spring.
            if (overlap <= 0.0 || (u - u.dot(m) * m).squaredNorm() > r0.squaredNorm()) {
                s.setZero();
                continue;
            }
            const double k_n = params_.kappa * vol[i] * vol[j] / r0.norm();
            const double normal = k_n * overlap;
            // Cundall-Strack: the spring plus this step's relative motion, in the plane.
            const Vec<Dim> dv = dt * (v[j] - v[i]);
            s += dv - dv.dot(m) * m;
            const double k_t = beta * k_n;
            const double trial = k_t * s.norm(),
                         cap = (c.kind == 2 ? params_.platen_friction : params_.friction) * normal;
            state_[slot] = 1;
            if (trial > cap) { // sliding: the spring shrinks to the cap
                const double kept = cap / trial;
                // the friction's work on the slip |s| - |s_cap|, half per direction
                dissipated_[slot] += 0.5 * cap * (1.0 - kept) * s.norm();
                s *= kept;
                state_[slot] = 2;
            }
            // half per direction
            stored_[slot] = 0.25 * (k_n * overlap * overlap + k_t * s.squaredNorm());
            f += (-normal * m + k_t * s) / vol[i];
        }
        force[i] += f;
    }
}

template <int Dim> double LinkContact<Dim>::stored_energy() const {
    double sum = 0.0;
    for (const double e : stored_)
        sum += e;
    return sum;
}

template <int Dim> double LinkContact<Dim>::dissipated() const {
    double sum = 0.0;
    for (const double e : dissipated_)
        sum += e;
    return sum;
}

template <int Dim> LinkIndex LinkContact<Dim>::closed() const {
    return static_cast<LinkIndex>(
               std::count_if(state_.begin(), state_.end(), [](std::uint8_t s) { return s != 0; })) /
           2;
}

template <int Dim> LinkIndex LinkContact<Dim>::sliding() const {
    return static_cast<LinkIndex>(std::count(state_.begin(), state_.end(), std::uint8_t{2})) / 2;
}

template <int Dim> void LinkContact<Dim>::distribute(const Distribution &distribution) {
    distribution_ = &distribution;
    const auto mine = distribution.plan().mine();
    own_.assign(mine.begin(), mine.end());
}

// Each slot is its link's source particle's, whose rank alone advanced it; every rank holds
// the same slots in the same order (every rank enables every break's contact).
template <int Dim> void LinkContact<Dim>::collect() {
    if (!distribution_ || slots_.empty())
        return;
    constexpr int width = Dim + 3; // the spring, stored, dissipated, state
    const std::size_t n = slots_.size();
    stored_.resize(n, 0.0);
    state_.resize(n, 0);
    dissipated_.resize(n, 0.0);
    auto &owner = collect_owner_;
    auto &values = collect_values_;
    owner.resize(n);
    values.resize(n * width);
    const auto &part = distribution_->plan().part;
    for (std::size_t q = 0; q < n; ++q) {
        const LinkIndex k = slots_[q].link;
        owner[q] = part[links_.partner[links_.reverse[k]]];
        double *v = values.data() + q * width;
        std::copy(slots_[q].shear.begin(), slots_[q].shear.end(), v);
        v[Dim] = stored_[q];
        v[Dim + 1] = dissipated_[q];
        v[Dim + 2] = state_[q];
    }
    distribution_->gather_items(owner, values, width);
    for (std::size_t q = 0; q < n; ++q) {
        const double *v = values.data() + q * width;
        std::copy(v, v + Dim, slots_[q].shear.begin());
        stored_[q] = v[Dim];
        dissipated_[q] = v[Dim + 1];
        state_[q] = static_cast<std::uint8_t>(v[Dim + 2]);
    }
}

template <int Dim> std::vector<Index> LinkContact<Dim>::own_slots() const {
    std::vector<Index> mine;
    for (std::size_t q = 0; q < slots_.size(); ++q) {
        const LinkIndex k = slots_[q].link;
        if (!distribution_ || distribution_->plan().part[links_.partner[links_.reverse[k]]] ==
                                  distribution_->plan().rank)
            mine.push_back(static_cast<Index>(q));
    }
    return mine;
}

template <int Dim> double LinkContact<Dim>::stable_step(double density) const {
    double omega2 = 0.0;
    for (Index i = 0; i < particles_.owned; ++i) {
        if (!eligible_[i])
            continue;
        double sum = 0.0;
        for (LinkIndex k = links_.offset[i]; k < links_.offset[i + 1]; ++k) {
            const Index j = links_.partner[k];
            if (j < particles_.owned && eligible_[j])
                sum += params_.kappa * particles_.volume[j] /
                       reference_vector(particles_, links_, i, k).norm();
        }
        omega2 = std::max(omega2, 2.0 * std::max(1.0, params_.shear_ratio) * sum / density);
    }
    return omega2 > 0.0 ? 2.0 / std::sqrt(omega2) : std::numeric_limits<double>::infinity();
}

template double contact_kappa(const Particles<2> &, const LinkList<2> &,
                              std::span<const std::uint8_t>, double, int);
template double contact_kappa(const Particles<3> &, const LinkList<3> &,
                              std::span<const std::uint8_t>, double, int);
template class LinkContact<2>;
template class LinkContact<3>;

} // namespace ehm
