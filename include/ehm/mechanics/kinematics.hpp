#pragma once
// Total-Lagrangian kinematics on the reference links (paper Eqs 10-12, 14, 27).
//
// The mechanical sums run over real partners only (ghost particles are seepage mirrors) and
// over intact links (f_ij, Eq 27). Their corrected gradient is therefore its own array:
//     g_ij = B_i grad_i W_ij,  B_i = [sum_j f_ij V_j grad_i W_ij (x) (X_j - X_i)]^-1,
// so that F = I exactly in the reference configuration, free surfaces included (guide).
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"

#include <span>
#include <vector>

namespace ehm {

// A particle whose correction matrix has a smallest-to-largest singular value ratio below
// this is treated as detached: zero gradients, so F = 0 and it carries no stress. A pristine
// lattice particle has a ratio of 0.3 or more (corners included); one whose intact links all
// lie in a narrow cone falls below it.
inline constexpr double regular_ratio = 1e-2;

// The mechanical corrected gradients of particle i's links (zero for ghost partners and broken
// links). Returns false when its matrix is near-singular (then all its gradients are zero).
template <int Dim>
bool mechanical_gradient_of(const Particles<Dim> &particles, const LinkList<Dim> &links, Index i,
                            std::span<Vec<Dim>> gradient);

// All particles' mechanical gradients. Returns how many particles are detached.
template <int Dim>
Index mechanical_gradients(const Particles<Dim> &particles, const LinkList<Dim> &links,
                           std::span<Vec<Dim>> gradient);

// F_i = sum_j f_ij V_j (x_j - x_i) (x) g_ij  (Eq 10/27; with g = B grad W, F(X) = I).
template <int Dim>
void deformation_gradient(const Particles<Dim> &particles, const LinkList<Dim> &links,
                          std::span<const Vec<Dim>> gradient, std::span<const Vec<Dim>> position,
                          std::span<Mat<Dim>> deformation);

// Green-Lagrange strain E = (F^T F - I)/2 = (L + L^T + L^T L)/2 (Eq 11, guide: the 1/2).
template <int Dim> Mat<Dim> green_lagrange(const Mat<Dim> &f) {
    return 0.5 * (f.transpose() * f - Mat<Dim>::Identity());
}

// Almansi (Euler) strain e = F^-T E F^-1 (Eq 12, guide: the paper prints F^T).
template <int Dim> Mat<Dim> almansi(const Mat<Dim> &f) {
    const Mat<Dim> f_inv = f.inverse();
    return f_inv.transpose() * green_lagrange<Dim>(f) * f_inv;
}

// First Piola-Kirchhoff stress P = J sigma F^-T (Eq 14).
template <int Dim> Mat<Dim> first_piola(const Mat<Dim> &f, const Mat<Dim> &cauchy) {
    return f.determinant() * cauchy * f.inverse().transpose();
}

} // namespace ehm
