#pragma once
// Weibull heterogeneity of the rock (paper Eq 28) and the counter-based random numbers that
// draw it.
//
// Each particle's draw is a pure function of (seed, the particle's lattice cell, the quantity
// drawn): no generator state is shared or advanced, so the sample is the same on any number
// of threads and, with the global lattice index, on any number of MPI ranks; a restart needs
// only the seed.
#include <cstdint>

namespace ehm {

// SplitMix64 finaliser (Steele, Lea and Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// A uniform number in the open interval (0, 1) for the key (seed, cell, stream).
double uniform_open(std::uint64_t seed, std::uint64_t cell, std::uint64_t stream);

// Eq 28: W(x) = (omega / x0) (x / x0)^(omega - 1) exp(-(x / x0)^omega), shape omega, scale x0.
struct Weibull {
    double shape = 1.0, scale = 1.0;

    // The distribution with this mean: x0 = mean / Gamma(1 + 1/omega). The paper calls x0 "the
    // mean"; the two differ by 5 % at omega = 10 (Gamma(1.1) = 0.951), and the scenario's
    // strengths are means, so that a heterogeneous sample keeps the requested mean strength.
    static Weibull with_mean(double mean, double shape);
    [[nodiscard]] double mean() const;
    // Inverse of the cumulative distribution 1 - exp(-(x/x0)^omega).
    [[nodiscard]] double quantile(double u) const;
};

} // namespace ehm
