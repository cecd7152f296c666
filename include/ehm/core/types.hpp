#pragma once
// Small fixed-size vector and tensor types shared by every module.
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace ehm {

using Index = std::int64_t;

template <int Dim> using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim> using Mat = Eigen::Matrix<double, Dim, Dim>;

// An axis-aligned box [lo, hi].
template <int Dim> struct Box {
    Vec<Dim> lo = Vec<Dim>::Zero();
    Vec<Dim> hi = Vec<Dim>::Zero();

    [[nodiscard]] bool contains(const Vec<Dim> &x, double tol = 0.0) const {
        return ((x.array() >= lo.array() - tol) && (x.array() <= hi.array() + tol)).all();
    }
    [[nodiscard]] Vec<Dim> size() const { return hi - lo; }
};

// Density of water and gravity: head H and pressure p are related by p = rho_w g H
// (guide, "Head and pressure"; the samples ignore elevation).
inline constexpr double water_density = 1000.0;
inline constexpr double gravity = 9.81;
inline constexpr double water_unit_weight = water_density * gravity;

} // namespace ehm
