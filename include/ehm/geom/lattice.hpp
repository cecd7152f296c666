#pragma once
// The square (cubic) lattice that fills the sample.
#include "ehm/geom/flaw.hpp"
#include "ehm/geom/particles.hpp"

#include <array>
#include <vector>

namespace ehm {

template <int Dim> struct Lattice {
    Box<Dim> box; // the sample as discretised: lo + n dx on each axis
    double spacing = 0.0;
    std::array<int, Dim> count{}; // cells per axis
};

// Cells per axis: floor(L / dx + 1e-6). A box that is not a whole number of spacings is
// shortened to the last whole cell (the upper wall moves to lo + n dx); `trimmed` reports it.
template <int Dim>
Lattice<Dim> make_lattice(const Box<Dim> &box, double spacing, bool *trimmed = nullptr);

// Owned particles at lo + (i + 1/2) dx, less those inside empty (dry) slots.
template <int Dim>
Particles<Dim> fill_lattice(const Lattice<Dim> &lattice, const std::vector<Slot<Dim>> &slots);

} // namespace ehm
