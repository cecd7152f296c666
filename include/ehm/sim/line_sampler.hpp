#pragma once
// Values along a sampling line: SPH (Shepard-normalised) interpolation at each point,
// phi(x) = sum_j V_j W(x - X_j) phi_j / sum_j V_j W(x - X_j), over owned and ghost particles,
// so that points near a wall see the mirrored field. Weights are computed once.
#include "ehm/config/scenario.hpp"
#include "ehm/core/field_store.hpp"
#include "ehm/geom/particles.hpp"

#include <span>
#include <vector>

namespace ehm {

template <int Dim> class LineSampler {
public:
    LineSampler(const LineSpec &line, const Particles<Dim> &particles, double radius);

    [[nodiscard]] int points() const { return static_cast<int>(where_.size()); }
    [[nodiscard]] const Vec<Dim> &point(int k) const { return where_[k]; }
    [[nodiscard]] double distance(int k) const { return distance_[k]; }
    // NaN where no particle is within reach (inside an empty flaw).
    [[nodiscard]] double sample(int k, std::span<const double> field) const;
    [[nodiscard]] Vec<Dim> sample(int k, std::span<const Vec<Dim>> field) const;
    // Component c of a frame field (field_store.hpp).
    [[nodiscard]] double sample(int k, const FrameField &field, int c = 0) const;

private:
    std::vector<Vec<Dim>> where_;
    std::vector<double> distance_;
    std::vector<std::size_t> offset_;
    std::vector<Index> source_;
    std::vector<double> weight_;
};

} // namespace ehm
