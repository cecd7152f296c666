#include "ehm/links/link_list.hpp"

#include "ehm/links/cell_list.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/links/link_rows.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace ehm {
namespace {

// The slots as seen from a ghost: mirrored across every wall the ghost was reflected over,
// and across every subset of them (a link to a corner ghost can cross either image).
template <int Dim>
bool link_is_cut(const std::vector<Slot<Dim>> &slots, const Vec<Dim> &a, const Vec<Dim> &b,
                 std::uint8_t flip, const Box<Dim> &walls) {
    for (const auto &slot : slots) {
        for (unsigned subset = 0; subset < (1u << Dim); ++subset) {
            if ((subset & ~flip) != 0)
                continue;
            Slot<Dim> s = slot;
            for (int d = 0; d < Dim; ++d) {
                if (!(subset & (1u << d)))
                    continue;
                // The ghost lies beyond the wall nearer to it.
                const double wall = b[d] < walls.lo[d] ? walls.lo[d] : walls.hi[d];
                s = s.mirrored(d, wall);
            }
            if (!s.crosses(a, b))
                continue;
            if (s.has_water && s.contains(a) && s.contains(b))
                continue; // inside one reservoir
            return true;
        }
    }
    return false;
}

// Particle i's corrected gradients, one per link, into out; false when its matrix is
// near-singular (and the scaled uncorrected gradient was used).
template <int Dim>
bool corrected_row(const Particles<Dim> &p, const LinkList<Dim> &links, double dx, Index i,
                   Vec<Dim> *out) {
    Mat<Dim> m = Mat<Dim>::Zero();
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        const Vec<Dim> r0 = gradient_offset(p, links, dx, i, k);
        const double r = r0.norm();
        const Vec<Dim> g = -links.kernel_slope(r) / r * r0; // grad_i W(X_i - X_j)
        m += p.volume[links.partner[k]] * g * r0.transpose();
    }
    Eigen::JacobiSVD<Mat<Dim>> svd(m);
    const auto sv = svd.singularValues();
    Mat<Dim> b;
    const bool regular = sv[0] > 0 && sv[Dim - 1] > 1e-6 * sv[0];
    if (regular) {
        b = m.inverse();
    } else {
        const double tr = m.trace();
        b = tr > 0 ? Mat<Dim>(Mat<Dim>::Identity() * (Dim / tr)) : Mat<Dim>(Mat<Dim>::Zero());
    }
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        const Vec<Dim> r0 = gradient_offset(p, links, dx, i, k);
        const double r = r0.norm();
        out[k - links.offset[i]] = b * (-links.kernel_slope(r) / r * r0);
    }
    return regular;
}

} // namespace

template <int Dim>
LinkList<Dim> build_links(const Particles<Dim> &p, double radius,
                          const std::vector<Slot<Dim>> &slots, const Box<Dim> &walls,
                          bool kernel_values) {
    const CellList<Dim> cells(p.position, radius);
    const CubicSpline<Dim> kernel(radius);
    LinkList<Dim> links;
    links.offset.assign(static_cast<std::size_t>(p.owned) + 1, 0);
    // Two passes: count, then fill, each in parallel over particles (gather form).
    std::vector<LinkIndex> count(static_cast<std::size_t>(p.owned));
#pragma omp parallel for schedule(dynamic, 256)
    for (Index i = 0; i < p.owned; ++i) {
        LinkIndex n = 0;
        cells.for_each_near(p.position[i], [&](Index j, double) { n += (j != i); });
        count[i] = n;
    }
    for (Index i = 0; i < p.owned; ++i)
        links.offset[i + 1] = links.offset[i] + count[i];
    const auto total = static_cast<std::size_t>(links.offset[p.owned]);
    if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
        p.size() > std::numeric_limits<std::int32_t>::max())
        throw std::length_error(fmt::format(
            "{} links among {} particles: more than 2^31 - 1 on one rank (32-bit link indices)",
            total, p.size()));
    links.partner.resize(total);
    links.reverse.assign(total, -1);
    if (kernel_values)
        links.w.resize(total);
    links.factor.assign(total, 1);
    links.radius = radius;
#pragma omp parallel for schedule(dynamic, 256)
    for (Index i = 0; i < p.owned; ++i) {
        LinkIndex k = links.offset[i];
        cells.for_each_near(p.position[i], [&](Index j, double r) {
            if (j == i)
                return;
            links.partner[k] = static_cast<std::int32_t>(j);
            if (kernel_values)
                links.w[k] = kernel.value(r);
            const std::uint8_t flip = j >= p.owned ? p.ghost[j - p.owned].flip : 0;
            if (!slots.empty() && link_is_cut(slots, p.position[i], p.position[j], flip, walls))
                links.factor[k] = 0;
            ++k;
        });
    }
    // Reverse links: partners are sorted, so j's link to i is found by binary search.
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j >= p.owned)
                continue;
            const auto first = links.partner.begin() + links.offset[j];
            const auto last = links.partner.begin() + links.offset[j + 1];
            const auto it = std::lower_bound(first, last, static_cast<std::int32_t>(i));
            links.reverse[k] = static_cast<std::int32_t>(it - links.partner.begin());
        }
    }
    return links;
}

template <int Dim>
Index correct_gradients(const Particles<Dim> &p, LinkList<Dim> &links, double spacing) {
    return share_rows(
        links, p.owned,
        [&](Index i, Vec<Dim> *out) { return corrected_row(p, links, spacing, i, out); },
        links.grad);
}

template <int Dim>
void link_damage(const Particles<Dim> &p, const LinkList<Dim> &links, std::span<double> damage,
                 double max_length, std::span<const std::uint8_t> body) {
    const bool bodies = !body.empty();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < p.owned; ++i) {
        double all = 0.0, intact = 0.0;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            if (reference_vector(p, links, i, k).squaredNorm() > max_length * max_length)
                continue;
            if (bodies && links.partner[k] < p.owned && body[links.partner[k]] != body[i])
                continue;
            const double v = p.volume[links.partner[k]];
            all += v;
            intact += links.factor[k] * v;
        }
        damage[i] = all > 0 ? 1.0 - intact / all : 0.0;
    }
}

template LinkList<2> build_links(const Particles<2> &, double, const std::vector<Slot<2>> &,
                                 const Box<2> &, bool);
template Index correct_gradients(const Particles<2> &, LinkList<2> &, double);
template void link_damage(const Particles<2> &, const LinkList<2> &, std::span<double>, double,
                          std::span<const std::uint8_t>);
template LinkList<3> build_links(const Particles<3> &, double, const std::vector<Slot<3>> &,
                                 const Box<3> &, bool);
template Index correct_gradients(const Particles<3> &, LinkList<3> &, double);
template void link_damage(const Particles<3> &, const LinkList<3> &, std::span<double>, double,
                          std::span<const std::uint8_t>);

} // namespace ehm
