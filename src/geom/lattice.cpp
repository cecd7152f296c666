#include "ehm/geom/lattice.hpp"

#include <cmath>

namespace ehm {

template <int Dim> Lattice<Dim> make_lattice(const Box<Dim> &box, double spacing, bool *trimmed) {
    Lattice<Dim> lat;
    lat.spacing = spacing;
    lat.box.lo = box.lo;
    bool cut = false;
    for (int d = 0; d < Dim; ++d) {
        const double cells = (box.hi[d] - box.lo[d]) / spacing;
        lat.count[d] = static_cast<int>(std::floor(cells + 1e-6));
        if (std::abs(cells - lat.count[d]) > 1e-6)
            cut = true;
        lat.box.hi[d] = box.lo[d] + lat.count[d] * spacing;
    }
    if (trimmed)
        *trimmed = cut;
    return lat;
}

template <int Dim>
Particles<Dim> fill_lattice(const Lattice<Dim> &lat, const std::vector<Slot<Dim>> &slots) {
    Particles<Dim> p;
    const double volume = std::pow(lat.spacing, Dim);
    std::array<int, Dim> idx{};
    Index total = 1;
    for (int d = 0; d < Dim; ++d)
        total *= lat.count[d];
    p.position.reserve(static_cast<std::size_t>(total));
    for (Index n = 0; n < total; ++n) {
        Index rest = n;
        for (int d = 0; d < Dim; ++d) { // x fastest
            idx[d] = static_cast<int>(rest % lat.count[d]);
            rest /= lat.count[d];
        }
        Vec<Dim> x;
        for (int d = 0; d < Dim; ++d)
            x[d] = lat.box.lo[d] + (idx[d] + 0.5) * lat.spacing;
        bool empty_slot = false;
        for (const auto &s : slots)
            if (!s.has_water && s.contains(x))
                empty_slot = true;
        if (empty_slot)
            continue;
        p.position.push_back(x);
        p.volume.push_back(volume);
        p.cell.push_back(idx);
    }
    p.owned = p.size();
    return p;
}

template Lattice<2> make_lattice(const Box<2> &, double, bool *);
template Lattice<3> make_lattice(const Box<3> &, double, bool *);
template Particles<2> fill_lattice(const Lattice<2> &, const std::vector<Slot<2>> &);
template Particles<3> fill_lattice(const Lattice<3> &, const std::vector<Slot<3>> &);

} // namespace ehm
