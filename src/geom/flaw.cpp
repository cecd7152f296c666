#include "ehm/geom/flaw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehm {

template <int Dim> bool Slot<Dim>::contains(const Vec<Dim> &x) const {
    const Vec<Dim> s = axes.transpose() * (x - center);
    if (circle)
        return s.template head<2>().norm() < half[0] &&
               (Dim == 2 || std::abs(s[Dim - 1]) <= half[Dim - 1]);
    const double eps = 1e-12 * half[0];
    for (int k = 0; k < Dim; ++k) {
        if (k == 1) {
            if (!(std::abs(s[k]) < half[k] - eps))
                return false; // strict: width 0 is empty
        } else if (std::abs(s[k]) > half[k] + eps) {
            return false;
        }
    }
    return true;
}

template <int Dim> bool Slot<Dim>::crosses(const Vec<Dim> &a, const Vec<Dim> &b) const {
    if (circle) {
        // The in-plane distance from the centre to the segment (3D: within the cylinder's length).
        const Vec<Dim> p = axes.transpose() * (a - center), q = axes.transpose() * (b - center);
        const Eigen::Vector2d p2 = p.template head<2>(), d2 = (q - p).template head<2>();
        const double t =
            d2.squaredNorm() > 0 ? std::clamp(-p2.dot(d2) / d2.squaredNorm(), 0.0, 1.0) : 0.0;
        const bool inside_length =
            Dim == 2 || std::abs(p[Dim - 1] + t * (q[Dim - 1] - p[Dim - 1])) <= half[Dim - 1];
        return (p2 + t * d2).norm() < half[0] && inside_length;
    }
    // Liang-Barsky clipping of the segment against the slabs |s_k| <= half_k.
    const Vec<Dim> p = axes.transpose() * (a - center);
    const Vec<Dim> d = axes.transpose() * (b - a);
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < Dim; ++k) {
        if (std::abs(d[k]) < 1e-300) {
            if (std::abs(p[k]) > half[k])
                return false;
            if (k == 1 && half[k] == 0.0)
                return false; // parallel to a cut line: no crossing
            continue;
        }
        double ta = (-half[k] - p[k]) / d[k];
        double tb = (half[k] - p[k]) / d[k];
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1)
            return false;
    }
    return true;
}

template <int Dim> double Slot<Dim>::surface_distance(const Vec<Dim> &x) const {
    const Vec<Dim> s = axes.transpose() * (x - center);
    // Signed distances to the bounding slabs: positive outside, negative inside.
    Eigen::Matrix<double, Dim, 1> out;
    if (circle) {
        out.setConstant(-std::numeric_limits<double>::infinity());
        out[0] = s.template head<2>().norm() - half[0];
        if constexpr (Dim == 3)
            out[2] = std::abs(s[2]) - half[2];
    } else {
        out = s.cwiseAbs() - half;
    }
    const double inside = out.maxCoeff();
    if (inside <= 0.0)
        return -inside;
    return out.cwiseMax(0.0).norm();
}

template <int Dim> Slot<Dim> Slot<Dim>::mirrored(int axis, double wall) const {
    Slot out = *this;
    out.center[axis] = 2.0 * wall - center[axis];
    out.axes.row(axis) *= -1.0;
    return out;
}

template struct Slot<2>;
template struct Slot<3>;

} // namespace ehm
