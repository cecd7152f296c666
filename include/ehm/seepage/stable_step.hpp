#pragma once
// Stable step of explicit (forward Euler) seepage integration: dt < 2 / lambda_max, with
// lambda_max the largest magnitude eigenvalue of the linear seepage operator (dH/dt = A H),
// estimated by power iteration on the real operator (ghosts, reservoirs, varying
// permeability included).
#include "ehm/seepage/seepage_model.hpp"

namespace ehm {

struct StableStep {
    double dt = 0.0;         // 2 / lambda_max
    double lambda_max = 0.0; // 1/s
    int iterations = 0;
};

template <int Dim>
StableStep explicit_stable_step(const SeepageModel<Dim> &model, int max_iterations = 200);

// The same limit's scaling, cheap enough to follow every permeability change: the Gershgorin
// bound max_i sum_j kappa_ij |w_ij| / S_i of the operator's spectral radius (w the Brookshaw
// weights; for the paper scheme the same sum with |W'_ij| / r_ij V_j), exact in its scaling
// for uniform changes and monotone in every kappa. A coupled run keeps the product of the
// power iteration's step and this rate, and divides it by the rate as cracks open
// (hydro_coupling.cpp): the two estimators serve one limit, one exact once, one as its scale.
template <int Dim>
double gershgorin_rate(const SeepageModel<Dim> &model, const Particles<Dim> &particles,
                       const LinkList<Dim> &links);

} // namespace ehm
