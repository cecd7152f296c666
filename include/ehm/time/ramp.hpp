#pragma once
// The smooth start of every ramped load (platen speed, flaw water pressure, edge traction):
// (1 - cos(pi t / ramp)) / 2 until the ramp's end, then 1; zero acceleration at both ends, so
// the start sends no impact wave.
#include <cmath>

namespace ehm {

[[nodiscard]] inline double cosine_ramp(double t, double ramp) {
    return t >= ramp ? 1.0 : 0.5 * (1.0 - std::cos(M_PI * t / ramp));
}

} // namespace ehm
