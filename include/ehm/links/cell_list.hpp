#pragma once
// A uniform-grid cell list of cell size >= the search radius: neighbours within the radius
// are found in the 3^Dim surrounding cells, O(N) for the lattice.
#include "ehm/core/types.hpp"

#include <span>
#include <vector>

namespace ehm {

template <int Dim> class CellList {
public:
    CellList(std::span<const Vec<Dim>> points, double radius);

    // Calls visit(j, r) for every point j with |x_j - x| <= radius_, in increasing j.
    template <class Visit> void for_each_near(const Vec<Dim> &x, Visit &&visit) const;

private:
    [[nodiscard]] Index cell_of(const Vec<Dim> &x, int axis) const;

    std::span<const Vec<Dim>> points_;
    double radius_;
    Vec<Dim> origin_;
    std::array<Index, Dim> cells_{};
    std::vector<Index> start_;  // CSR over cells
    std::vector<Index> member_; // point indices sorted by cell, increasing within a cell
};

template <int Dim>
template <class Visit>
void CellList<Dim>::for_each_near(const Vec<Dim> &x, Visit &&visit) const {
    std::array<Index, Dim> lo{}, hi{};
    for (int d = 0; d < Dim; ++d) {
        const Index c = cell_of(x, d);
        lo[d] = std::max<Index>(0, c - 1);
        hi[d] = std::min<Index>(cells_[d] - 1, c + 1);
        if (lo[d] > hi[d])
            return;
    }
    // Gather candidates from the neighbouring cells, then visit in index order so that the
    // link order (and every sum over links) is independent of the cell layout.
    thread_local std::vector<Index> found;
    found.clear();
    std::array<Index, Dim> c = lo;
    while (true) {
        Index flat = 0;
        for (int d = Dim - 1; d >= 0; --d)
            flat = flat * cells_[d] + c[d];
        for (Index k = start_[flat]; k < start_[flat + 1]; ++k) {
            const Index j = member_[k];
            if ((points_[j] - x).squaredNorm() <= radius_ * radius_)
                found.push_back(j);
        }
        int d = 0;
        while (d < Dim && ++c[d] > hi[d])
            c[d] = lo[d], ++d;
        if (d == Dim)
            break;
    }
    std::sort(found.begin(), found.end());
    for (Index j : found)
        visit(j, (points_[j] - x).norm());
}

} // namespace ehm
