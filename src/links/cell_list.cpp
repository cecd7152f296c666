#include "ehm/links/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace ehm {

template <int Dim>
CellList<Dim>::CellList(std::span<const Vec<Dim>> points, double radius)
    : points_(points), radius_(radius) {
    Vec<Dim> lo = Vec<Dim>::Constant(0.0), hi = Vec<Dim>::Constant(0.0);
    if (!points.empty())
        lo = hi = points[0];
    for (const auto &x : points)
        lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    origin_ = lo;
    Index total = 1;
    for (int d = 0; d < Dim; ++d) {
        cells_[d] =
            std::max<Index>(1, static_cast<Index>(std::floor((hi[d] - lo[d]) / radius)) + 1);
        total *= cells_[d];
    }
    std::vector<Index> cell(points.size());
    start_.assign(static_cast<std::size_t>(total) + 1, 0);
    for (std::size_t j = 0; j < points.size(); ++j) {
        Index flat = 0;
        for (int d = Dim - 1; d >= 0; --d)
            flat = flat * cells_[d] + cell_of(points[j], d);
        cell[j] = flat;
        ++start_[flat + 1];
    }
    for (Index c = 0; c < total; ++c)
        start_[c + 1] += start_[c];
    member_.resize(points.size());
    std::vector<Index> fill(start_.begin(), start_.end() - 1);
    for (std::size_t j = 0; j < points.size(); ++j)
        member_[fill[cell[j]]++] = static_cast<Index>(j);
}

template <int Dim> Index CellList<Dim>::cell_of(const Vec<Dim> &x, int axis) const {
    const auto c = static_cast<Index>(std::floor((x[axis] - origin_[axis]) / radius_));
    return std::clamp<Index>(c, 0, cells_[axis] - 1);
}

template class CellList<2>;
template class CellList<3>;

} // namespace ehm
