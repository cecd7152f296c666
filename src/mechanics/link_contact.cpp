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
      active_(links.size(), 0), shear_(links.size(), Vec<Dim>::Zero()),
      normal_(links.size(), Vec<Dim>::Zero()), touch_(links.size(), 0.0) {}

template <int Dim>
void LinkContact<Dim>::enable(LinkIndex k, const Vec<Dim> &normal, std::span<const Vec<Dim>> x) {
    const Index j = links_.partner[k];
    const LinkIndex back = links_.reverse[k];
    if (back < 0 || j >= particles_.owned || !eligible_[j] || !eligible_[links_.partner[back]])
        return;
    active_[k] = active_[back] = 1;
    const Index i = links_.partner[back];
    const Vec<Dim> r0 = reference_vector(particles_, links_, i, k);
    const Vec<Dim> m = normal.normalized();
    normal_[k] = r0.dot(m) >= 0.0 ? m : Vec<Dim>(-m);
    normal_[back] = -normal_[k];
    touch_[k] = touch_[back] =
        x.empty() ? 0.0 : ((x[j] - x[i]) - r0).dot(normal_[k]); // the same both ways
}

template <int Dim> void LinkContact<Dim>::enable_platen(LinkIndex k, const Vec<Dim> &normal) {
    const LinkIndex back = links_.reverse[k];
    if (back < 0)
        return;
    enable(k, normal);
    if (active_[k])
        active_[k] = active_[back] = 2;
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
            if (!active_[k])
                continue;
            const Index j = L.partner[k];
            const Vec<Dim> &m = normal_[k];
            const Vec<Dim> r0 = particles_.position[j] - particles_.position[i]; // X_j - X_i
            const Vec<Dim> u = (x[j] - x[i]) - r0; // relative displacement of j
            const double overlap = touch_[k] - u.dot(m);
            Vec<Dim> &s = shear_[k];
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
                         cap = (active_[k] == 2 ? params_.platen_friction : params_.friction) *
                               normal;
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
