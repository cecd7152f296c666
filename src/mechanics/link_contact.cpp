#include "ehm/mechanics/link_contact.hpp"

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
void LinkContact<Dim>::add_pair(LinkIndex k, const Vec<Dim> &normal, std::span<const Vec<Dim>> x,
                                std::uint8_t kind) {
    const Index j = links_.partner[k];
    const LinkIndex back = links_.reverse[k];
    if (back < 0 || j >= particles_.owned || !eligible_[j] || !eligible_[links_.partner[back]])
        return;
    const Index i = links_.partner[back];
    const Vec<Dim> r0 = reference_vector(particles_, links_, i, k);
    const Vec<Dim> m = normal.normalized();
    const Vec<Dim> m_k = r0.dot(m) >= 0.0 ? m : Vec<Dim>(-m);
    const double touch = x.empty() ? 0.0 : ((x[j] - x[i]) - r0).dot(m_k); // the same both ways
    for (const LinkIndex l : {k, back}) {
        if (slot_[l] < 0) {
            slot_[l] = static_cast<std::int32_t>(slots_.size());
            slots_.emplace_back();
        }
        auto &s = slots_[slot_[l]];
        s.link = static_cast<std::int32_t>(l);
        s.kind = kind;
        s.touch = touch;
        Eigen::Map<Vec<Dim>>(s.normal.data()) = l == k ? m_k : Vec<Dim>(-m_k);
    }
}

template <int Dim>
void LinkContact<Dim>::enable(LinkIndex k, const Vec<Dim> &normal, std::span<const Vec<Dim>> x) {
    add_pair(k, normal, x, 1);
}

template <int Dim> void LinkContact<Dim>::enable_platen(LinkIndex k, const Vec<Dim> &normal) {
    add_pair(k, normal, {}, 2);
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
    double stored = 0.0, dissipated = 0.0;
    LinkIndex closed = 0, sliding = 0;
#pragma omp parallel for schedule(static) reduction(+ : stored, dissipated, closed, sliding)
    for (Index i = 0; i < particles_.owned; ++i) {
        Vec<Dim> f = Vec<Dim>::Zero();
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            if (slot_[k] < 0)
                continue;
            auto &c = slots_[slot_[k]];
            const Index j = L.partner[k];
            const Eigen::Map<const Vec<Dim>> m(c.normal.data());
            const Vec<Dim> r0 = particles_.position[j] - particles_.position[i]; // X_j - X_i
            const Vec<Dim> u = (x[j] - x[i]) - r0; // relative displacement of j
            const double overlap = c.touch - u.dot(m);
            Eigen::Map<Vec<Dim>> s(c.shear.data());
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
            if (trial > cap) { // sliding: the spring shrinks to the cap
                const double kept = cap / trial;
                // the friction's work on the slip |s| - |s_cap|, half per direction
                dissipated += 0.5 * cap * (1.0 - kept) * s.norm();
                s *= kept;
                ++sliding;
            }
            stored += 0.25 * (k_n * overlap * overlap + k_t * s.squaredNorm()); // half per direction
            ++closed;
            f += (-normal * m + k_t * s) / vol[i];
        }
        force[i] += f;
    }
    stored_ = stored;
    dissipated_ += dissipated;
    closed_ = closed / 2;
    sliding_ = sliding / 2;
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
