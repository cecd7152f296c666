#include "ehm/setup/slot_setup.hpp"

#include <cmath>

namespace ehm {

template <int Dim> Slot<Dim> make_slot(const FlawSpec &f, const Box<Dim> &sample) {
    Slot<Dim> s;
    for (int d = 0; d < Dim; ++d)
        s.center[d] = f.center[d];
    s.circle = f.circle;
    const double c = std::cos(f.angle), n = std::sin(f.angle);
    s.axes.setZero();
    s.half.setZero();
    // The flaw plane lies in x-y (2D) or x-z (3D, z vertical); in 3D it extends along y.
    const int up = Dim == 3 ? 2 : 1;
    s.axes(0, 0) = c;
    s.axes(up, 0) = n;
    s.axes(0, 1) = -n;
    s.axes(up, 1) = c;
    s.half[0] = f.circle ? f.radius : 0.5 * f.length;
    s.half[1] = f.circle ? f.radius : 0.5 * f.width;
    if constexpr (Dim == 3) {
        s.axes(1, 2) = 1.0;
        s.half[2] = f.depth ? 0.5 * *f.depth : sample.size()[1]; // through the sample
    }
    if (f.water_pressure) {
        s.has_water = true;
        s.head = *f.water_pressure / water_unit_weight;
    }
    return s;
}

template Slot<2> make_slot(const FlawSpec &, const Box<2> &);
template Slot<3> make_slot(const FlawSpec &, const Box<3> &);

} // namespace ehm
