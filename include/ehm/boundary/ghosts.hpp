#pragma once
// Mirror ghost particles at the sample walls (the paper's type-II ghosts). At a no-flow wall
// a ghost carries its source's head (symmetric image: zero normal gradient on the wall); at
// a fixed-pressure edge it carries 2 H_b - H_source (antisymmetric image: H = H_b on the
// edge line, second-order accurate). Corner ghosts compose the two reflections.
#include "ehm/geom/lattice.hpp"

#include <array>
#include <optional>
#include <span>

namespace ehm {

template <int Dim> struct WallConditions {
    // Per axis, low and high wall: the held head (m) for a pressure edge, nullopt = no-flow.
    std::array<std::array<std::optional<double>, 2>, Dim> head;
};

// Appends ghost images of owned particles within `reach` of a wall.
template <int Dim>
void add_mirror_ghosts(Particles<Dim> &particles, const Box<Dim> &walls,
                       const WallConditions<Dim> &conditions, double reach);

// head_g = sign * head_source + offset
template <int Dim> void update_ghost_heads(const Particles<Dim> &p, std::span<double> head);
// v_g = sign * R v_source, R reflecting the flipped axes: the gradient of the mirrored field.
template <int Dim> void update_ghost_vectors(const Particles<Dim> &p, std::span<Vec<Dim>> v);
// s_g = s_source (material properties: permeability, storage, damage).
template <int Dim> void update_ghost_scalars(const Particles<Dim> &p, std::span<double> s);

} // namespace ehm
