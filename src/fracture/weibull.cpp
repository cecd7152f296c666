#include "ehm/fracture/weibull.hpp"

#include <cmath>

namespace ehm {

double uniform_open(std::uint64_t seed, std::uint64_t cell, std::uint64_t stream) {
    const std::uint64_t h = mix64(mix64(mix64(seed) ^ cell) ^ (stream * 0xD6E8FEB86659FD93ull));
    // 52 random bits, shifted by half a unit: (k + 1/2) / 2^52 with k < 2^52 is exact in a
    // double (53 bits), so neither 0 nor 1 is possible. (With 53 bits, k + 1/2 needs 54 and
    // the largest k would round to 1.)
    return (static_cast<double>(h >> 12) + 0.5) * 0x1.0p-52;
}

Weibull Weibull::with_mean(double mean, double shape) {
    return {shape, mean / std::tgamma(1.0 + 1.0 / shape)};
}

double Weibull::mean() const {
    return scale * std::tgamma(1.0 + 1.0 / shape);
}

double Weibull::quantile(double u) const {
    return scale * std::pow(-std::log1p(-u), 1.0 / shape);
}

} // namespace ehm
