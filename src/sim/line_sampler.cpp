#include "ehm/sim/line_sampler.hpp"

#include "ehm/links/cell_list.hpp"
#include "ehm/links/kernel.hpp"

#include <cmath>
#include <limits>

namespace ehm {

template <int Dim>
LineSampler<Dim>::LineSampler(const LineSpec &line, const Particles<Dim> &p, double radius) {
    const CellList<Dim> cells(p.position, radius);
    const CubicSpline<Dim> kernel(radius);
    Vec<Dim> a, b;
    for (int d = 0; d < Dim; ++d)
        a[d] = line.from[d], b[d] = line.to[d];
    offset_.push_back(0);
    for (int k = 0; k < line.points; ++k) {
        const double t =
            line.points > 1 ? static_cast<double>(k) / (line.points - 1) : 0.0; // 1 point: a probe
        const Vec<Dim> x = a + t * (b - a);
        where_.push_back(x);
        distance_.push_back(t * (b - a).norm());
        double total = 0.0;
        const std::size_t first = source_.size();
        cells.for_each_near(x, [&](Index j, double r) {
            const double w = p.volume[j] * kernel.value(r);
            if (w <= 0)
                return;
            source_.push_back(j);
            weight_.push_back(w);
            total += w;
        });
        for (std::size_t e = first; e < weight_.size(); ++e)
            weight_[e] /= total;
        offset_.push_back(source_.size());
    }
}

template <int Dim> double LineSampler<Dim>::sample(int k, std::span<const double> field) const {
    if (offset_[k] == offset_[k + 1])
        return std::numeric_limits<double>::quiet_NaN();
    double v = 0.0;
    for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e)
        v += weight_[e] * field[source_[e]];
    return v;
}

template <int Dim> Vec<Dim> LineSampler<Dim>::sample(int k, std::span<const Vec<Dim>> field) const {
    if (offset_[k] == offset_[k + 1])
        return Vec<Dim>::Constant(std::numeric_limits<double>::quiet_NaN());
    Vec<Dim> v = Vec<Dim>::Zero();
    for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e)
        v += weight_[e] * field[source_[e]];
    return v;
}

template <int Dim>
double LineSampler<Dim>::sample(int k, const FrameField &field, int c) const {
    if (offset_[k] == offset_[k + 1])
        return std::numeric_limits<double>::quiet_NaN();
    double v = 0.0;
    for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e)
        v += weight_[e] * field.at(source_[e], c);
    return v;
}

template class LineSampler<2>;
template class LineSampler<3>;

} // namespace ehm
