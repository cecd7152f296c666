#pragma once
// The two failure criteria of a virtual link (paper 3.4, Eqs 25-26, guide "Damage"), written
// with tension-positive principal stresses s_max >= s_min of the link stress (the mean of its
// two particles' effective stresses, Eq 26). In 2D the in-plane principal stresses are used
// (choice): the out-of-plane stress of plane strain, nu (s_xx + s_yy), is ignored. It is the
// intermediate one in uniaxial loading, but under strong biaxial compression (lateral over
// axial above nu / (1 - nu), 0.16 for nu = 0.14) it is the least compressive, and a 3D
// Mohr-Coulomb test would use it.
//
//   tension: s_max >= sigma_t
//   shear (Eq 25, with sigma_1 = -s_min >= sigma_3 = -s_max compression positive):
//       (sigma_1 - sigma_3)/2 >= (c cot phi + (sigma_1 + sigma_3)/2) sin phi
//   <=> (s_max - s_min)/2 + (s_max + s_min)/2 sin phi - c cos phi >= 0
//
// Both margins are convex functions of the stress and linear in the strength, so the margin of
// a link (mean stress, mean strength) never exceeds the mean of its particles' margins: a link
// whose particles' mean margin is negative cannot fail, which lets the link scan skip it.
#include "ehm/core/types.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <utility>

namespace ehm {

enum class FailureMode : std::uint8_t { None = 0, Tension = 1, Shear = 2 };

constexpr const char *mode_name(FailureMode m) {
    return m == FailureMode::Tension ? "tension" : m == FailureMode::Shear ? "shear" : "none";
}

struct FailureCriteria {
    bool tension = true, shear = true;
    double sin_phi = 0.5, cos_phi = 0.8660254037844386; // phi = 30 deg

    static FailureCriteria with_friction_angle(double phi, bool tension, bool shear) {
        FailureCriteria c;
        c.tension = tension;
        c.shear = shear;
        c.sin_phi = std::sin(phi);
        c.cos_phi = std::cos(phi);
        return c;
    }
    [[nodiscard]] double tension_margin(double s_max, double tensile) const {
        return s_max - tensile;
    }
    [[nodiscard]] double shear_margin(double s_max, double s_min, double cohesion) const {
        return 0.5 * (s_max - s_min) + 0.5 * (s_max + s_min) * sin_phi - cohesion * cos_phi;
    }
    // Tension is tested first: a link that meets both is a tensile break.
    [[nodiscard]] FailureMode test(double s_max, double s_min, double tensile,
                                   double cohesion) const {
        if (tension && tension_margin(s_max, tensile) >= 0.0)
            return FailureMode::Tension;
        if (shear && shear_margin(s_max, s_min, cohesion) >= 0.0)
            return FailureMode::Shear;
        return FailureMode::None;
    }
    // Uniaxial compressive strength of the shear criterion, 2 c cos phi / (1 - sin phi).
    [[nodiscard]] double compressive_strength(double cohesion) const {
        return 2.0 * cohesion * cos_phi / (1.0 - sin_phi);
    }
};

// Largest and smallest principal stress (in-plane in 2D).
template <int Dim> std::pair<double, double> principal_extremes(const Mat<Dim> &s) {
    if constexpr (Dim == 2) {
        const double mean = 0.5 * (s(0, 0) + s(1, 1));
        const double radius = std::hypot(0.5 * (s(0, 0) - s(1, 1)), 0.5 * (s(0, 1) + s(1, 0)));
        return {mean + radius, mean - radius};
    } else {
        const Mat<Dim> sym = 0.5 * (s + s.transpose());
        const auto ev = Eigen::SelfAdjointEigenSolver<Mat<Dim>>(sym, Eigen::EigenvaluesOnly)
                            .eigenvalues(); // ascending
        return {ev[Dim - 1], ev[0]};
    }
}

// The normal of the crack plane that a failing link opens, for the contact across it
// (mechanics/link_contact.hpp): in tension the direction of s_max; in shear the normal of the
// Mohr-Coulomb plane, at 45 + phi/2 deg from the most compressive direction e_min towards
// e_max (the plane lies at 45 - phi/2 deg from the load), of the two conjugate planes the one
// the link crosses more squarely (larger |m . link|).
template <int Dim>
Vec<Dim> failure_plane_normal(const Mat<Dim> &s, FailureMode mode, double sin_phi,
                              const Vec<Dim> &link) {
    const Mat<Dim> sym = 0.5 * (s + s.transpose());
    const Eigen::SelfAdjointEigenSolver<Mat<Dim>> eig(sym); // ascending
    const Vec<Dim> e_max = eig.eigenvectors().col(Dim - 1), e_min = eig.eigenvectors().col(0);
    if (mode != FailureMode::Shear)
        return e_max;
    const double c = std::sqrt(0.5 * (1.0 - sin_phi)), sn = std::sqrt(0.5 * (1.0 + sin_phi));
    const Vec<Dim> a = c * e_min + sn * e_max, b = c * e_min - sn * e_max;
    return std::abs(a.dot(link)) >= std::abs(b.dot(link)) ? a : b;
}

} // namespace ehm
