#pragma once
// Linear elastic law in terms of the Almansi strain with a Biot pore-pressure term
// (paper Eq 13 with the guide's sign: tension positive, p >= 0 pushes apart):
//     sigma = 2 G e + (lambda tr(e) - alpha p) I.
// In 2D, plane strain uses the 3D Lame constants on the in-plane components; plane stress
// replaces lambda by 2 lambda G / (lambda + 2 G) (sigma_zz = 0).
#include "ehm/core/types.hpp"

namespace ehm {

enum class Plane { Strain, Stress };

struct LinearElastic {
    double lambda = 0.0; // Lame's first constant (Pa), as used in-plane
    double shear = 0.0;  // G (Pa)
    double biot = 1.0;   // alpha, effective-stress coefficient

    // From Young's modulus and Poisson's ratio; `plane` matters in 2D only.
    static LinearElastic from_young(double young, double poisson, int dimension, Plane plane);

    template <int Dim>
    [[nodiscard]] Mat<Dim> cauchy(const Mat<Dim> &almansi, double pressure) const {
        return 2.0 * shear * almansi +
               (lambda * almansi.trace() - biot * pressure) * Mat<Dim>::Identity();
    }
    // P-wave modulus lambda + 2G: the stable step uses c_p = sqrt((lambda + 2G) / rho0) (guide).
    [[nodiscard]] double p_wave_modulus() const { return lambda + 2.0 * shear; }
};

inline LinearElastic LinearElastic::from_young(double young, double poisson, int dimension,
                                               Plane plane) {
    LinearElastic law;
    law.shear = young / (2.0 * (1.0 + poisson));
    law.lambda = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
    if (dimension == 2 && plane == Plane::Stress)
        law.lambda = 2.0 * law.lambda * law.shear / (law.lambda + 2.0 * law.shear);
    return law;
}

} // namespace ehm
