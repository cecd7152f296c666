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

} // namespace ehm
