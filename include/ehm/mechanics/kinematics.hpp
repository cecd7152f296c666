#pragma once
// Total-Lagrangian kinematics on the reference links (paper Eqs 10-12, 14, 27).
//
// The mechanical sums run over real partners only (ghost particles are seepage mirrors) and
// over intact links (f_ij, Eq 27). Their corrected gradient is therefore the skeleton's own:
//     g_ij = B_i grad_i W_ij,  B_i = [sum_j f_ij V_j grad_i W_ij (x) (X_j - X_i)]^-1,
// so that F = I exactly in the reference configuration, free surfaces included (guide).
#include "ehm/geom/particles.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/mechanics/stabilisation.hpp"

#include <span>
#include <vector>

namespace ehm {

// A particle whose correction matrix has a smallest-to-largest singular value ratio below
// this is treated as detached: zero gradients, so F = 0 and it carries no stress. A pristine
// lattice particle has a ratio of 0.48 or more (corners: singular values 0.235 and 0.491 in
// 2D); one whose intact links all lie in a narrow cone falls below it. Why not smaller: the
// inverse amplifies a motion across the cone by 1 / sigma_min, so such a particle is stiffer
// across its links than along them by about the square of the inverse ratio, 10^4 at a ratio
// of 0.01, far beyond what the step, set by the intact lattice, holds. With 0.01, particles
// that lost most links flung their neighbours off at 10^4 m/s (examples/two_flaws.toml with
// both flaws at 8 MPa and the implicit solve's round-off changed); with 0.05 or 0.1 the same
// run reaches its end (docs/developer.md).
inline constexpr double regular_ratio = 0.1;

// One link of a particle's mechanical row: its corrected gradient g_ij and its hourglass
// weight (stabilisation.hpp). Rows are stored once per distinct row (LinkRows, link_rows.hpp):
// particles with the same neighbourhood on the lattice share one, and the reverse gradient
// g_ji of link k of i is read from the partner's row, rows.row(j)[reverse[k]].gradient.
// Unaligned, so that the link is Dim + 1 doubles without padding (24 bytes in 2D, not 32):
// rows are compared by their bytes (link_rows.hpp).
template <int Dim> struct MechanicalLink {
    Eigen::Matrix<double, Dim, 1, Eigen::DontAlign> gradient =
        Eigen::Matrix<double, Dim, 1, Eigen::DontAlign>::Zero();
    double hourglass = 0.0;
};
static_assert(sizeof(MechanicalLink<2>) == 3 * sizeof(double));
static_assert(sizeof(MechanicalLink<3>) == 4 * sizeof(double));
template <int Dim> using MechanicalRows = LinkRows<MechanicalLink<Dim>>;

// What a row is made from besides the links: the lattice spacing (> 0: the vectors to owned
// partners are lattice offsets, gradient_offset in link_list.hpp, so rows recur bit for bit
// and are shared; 0: X_j - X_i) and the hourglass weight (coefficient 0: none).
struct MechanicalRowInputs {
    double spacing = 0.0;
    HourglassWeight hourglass;
};

// Particle i's row (zero gradients and weights for ghost partners and broken links) into
// out[k - offset[i]]. Returns false when its matrix is near-singular (then all its gradients
// are zero).
template <int Dim>
bool mechanical_row(const Particles<Dim> &particles, const LinkList<Dim> &links,
                    const MechanicalRowInputs &in, Index i, MechanicalLink<Dim> *out);

// All particles' rows, equal rows stored once. Returns how many particles are detached.
template <int Dim>
Index mechanical_rows(const Particles<Dim> &particles, const LinkList<Dim> &links,
                      const MechanicalRowInputs &in, MechanicalRows<Dim> &rows);

// The rows of the touched particles (links broke) made again, each then a row of its own
// (`alone`, per particle; renew_rows in link_rows.hpp). Returns how many are now detached.
template <int Dim>
Index renew_mechanical_rows(const Particles<Dim> &particles, const LinkList<Dim> &links,
                            const MechanicalRowInputs &in, std::span<const Index> touched,
                            MechanicalRows<Dim> &rows, std::vector<std::uint8_t> &alone);

// F_i = sum_j f_ij V_j (x_j - x_i) (x) g_ij  (Eq 10/27; with g = B grad W, F(X) = I), for
// the particles `only` (ascending; empty: every owned particle).
template <int Dim>
void deformation_gradient(const Particles<Dim> &particles, const LinkList<Dim> &links,
                          const MechanicalRows<Dim> &rows, std::span<const Vec<Dim>> position,
                          std::span<Mat<Dim>> deformation, std::span<const Index> only = {});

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
