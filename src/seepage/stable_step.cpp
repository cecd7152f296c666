#include "ehm/seepage/stable_step.hpp"

#include <cmath>

namespace ehm {

template <int Dim>
StableStep explicit_stable_step(const SeepageModel<Dim> &model, int max_iterations) {
    const auto &p = model.particles();
    const Index n = p.owned;
    std::vector<double> x(p.size(), 0.0), y(n, 0.0);
    std::vector<Vec<Dim>> darcy(p.size(), Vec<Dim>::Zero());
    // A deterministic rough start with content at every wavelength, checkerboard included.
    for (Index i = 0; i < n; ++i) {
        const auto u = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull;
        x[i] = static_cast<double>((u >> 11) % 1000003) / 1000003.0 - 0.5;
    }
    auto norm = [&](const std::vector<double> &v) {
        double s = 0.0;
        for (Index i = 0; i < n; ++i)
            s += v[i] * v[i];
        return std::sqrt(s);
    };
    StableStep out;
    double lambda = 0.0;
    double nx = norm(x);
    for (int it = 0; it < max_iterations; ++it) {
        for (Index i = 0; i < n; ++i)
            x[i] /= nx;
        model.head_rate(x, darcy, y, true);
        const double ny = norm(y);
        out.iterations = it + 1;
        if (ny == 0.0)
            break;
        const double prev = lambda;
        lambda = ny;
        for (Index i = 0; i < n; ++i)
            x[i] = y[i];
        nx = ny;
        if (it > 20 && std::abs(lambda - prev) < 1e-4 * lambda)
            break;
    }
    out.lambda_max = lambda;
    out.dt = lambda > 0 ? 2.0 / lambda : std::numeric_limits<double>::infinity();
    return out;
}

template <int Dim>
double gershgorin_rate(const SeepageModel<Dim> &m, const Particles<Dim> &particles,
                       const LinkList<Dim> &links) {
    const auto &kappa = m.permeability();
    const auto &weight = m.laplacian_weight();
    const bool brookshaw = m.scheme() == SeepageScheme::Brookshaw;
    double largest = 0.0;
    for (Index i = 0; i < particles.owned; ++i) {
        if (m.fixed()[i])
            continue;
        double sum = 0.0;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            double w = 0.0;
            if (brookshaw) {
                w = std::abs(weight[k]);
            } else {
                const double r = reference_vector(particles, links, i, k).norm();
                w = std::abs(links.kernel_slope(r)) / r * particles.volume[links.partner[k]];
            }
            sum += 0.5 * (kappa[i] + kappa[links.partner[k]]) * w;
        }
        largest = std::max(largest, sum / m.storage()[i]);
    }
    return largest;
}

template double gershgorin_rate(const SeepageModel<2> &, const Particles<2> &,
                                const LinkList<2> &);
template double gershgorin_rate(const SeepageModel<3> &, const Particles<3> &,
                                const LinkList<3> &);
template StableStep explicit_stable_step(const SeepageModel<2> &, int);
template StableStep explicit_stable_step(const SeepageModel<3> &, int);

} // namespace ehm
