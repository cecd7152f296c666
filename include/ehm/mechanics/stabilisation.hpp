#pragma once
// Two numerical terms of the TLSPH momentum equation, each per unit reference volume and
// pairwise antisymmetric (momentum is conserved); they are evaluated inside the one link pass
// of link_forces() (internal_force.hpp):
//
// Artificial viscosity (paper Eq 19, Monaghan): for approaching pairs (v_ij . x_ij < 0),
//     mu_ij = h v_ij . x_ij / (|x_ij|^2 + eps h^2),  q_ij = rho0 (-alpha c mu_ij + beta mu_ij^2),
//     f_i  -= sum_j f_ij V_j q_ij (J_i F_i^-T g_ij - J_j F_j^-T g_ji) / 2,
// with c = sqrt(4G / (3 rho0)) as in the paper (viscosity only; the stable step uses c_p),
// h = delta / 2, eps = 0.01. (P_av = J Pi F^-T of Eq 18, with the pair average.)
//
// Hourglass control (Ganzenmueller 2015): the link's deviation from the motion its two
// deformation gradients predict, delta_ij = ((F_i + F_j) X_ij - 2 x_ij) . x_ij / |x_ij|
// (X_ij = X_j - X_i, x_ij = x_j - x_i), pulls it back:
//     f_i -= (C / 2) sum_j f_ij V_j (W_ij / W(0)) E delta_ij / |X_ij|^2 x_ij / |x_ij|.
// Zero for any affine motion, so it only acts on zero-energy (hourglass) modes. Links to a
// detached particle (F = 0, see kinematics.hpp) carry no hourglass force.

namespace ehm {

struct ViscosityParameters {
    double alpha = 1.0, beta = 1.0, epsilon = 0.01;
    double smoothing = 0.0;   // h
    double sound_speed = 0.0; // c = sqrt(4G / (3 rho0))
    double density = 0.0;     // rho0
};

// The hourglass weight of a link, (C/2) f_ij V_j (W_ij / W(0)) E / |X_ij|^2; zero for ghost
// partners and broken links (the caller passes f_ij = 0). Made with the link's gradient
// (kinematics.hpp, MechanicalLink).
struct HourglassWeight {
    double coefficient = 0.0; // C; 0: no hourglass term
    double young = 0.0;       // E
    double kernel_at_zero = 1.0;

    [[nodiscard]] double operator()(double fij, double vj, double w, double r2) const {
        return 0.5 * coefficient * fij * vj * (w / kernel_at_zero) * young / r2;
    }
};

} // namespace ehm
