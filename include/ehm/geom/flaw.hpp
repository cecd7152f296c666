#pragma once
// A flaw is a slot: an oriented box of length x width (x depth in 3D). Width 0 gives a cut
// line (a cut plane in 3D) that has no interior and only cuts the links crossing it. A
// circular hole is a flaw too: a disc (a cylinder along y in 3D) of radius half[0].
#include "ehm/core/types.hpp"

namespace ehm {

template <int Dim> struct Slot {
    Vec<Dim> center;
    Mat<Dim> axes; // columns: along the flaw, normal to it (in-plane), and y in 3D
    Vec<Dim> half; // half-length, half-width (, half-depth)
    bool circle = false;
    bool has_water = false;
    double head = 0.0; // reservoir head when has_water

    // Interior test in local coordinates, |s_k| <= half_k (strict on the width so that a
    // zero-width slot has no interior).
    [[nodiscard]] bool contains(const Vec<Dim> &x) const;
    // Does the segment a-b pass through the slot (its interior, or its line when width = 0)?
    [[nodiscard]] bool crosses(const Vec<Dim> &a, const Vec<Dim> &b) const;
    // Distance from x to the flaw's surface, inside or outside (a circle: to its cylinder in
    // the plane of the hole, 3D ends included; a slot: to its box, whose faces are the
    // surface of a zero-width cut line too).
    [[nodiscard]] double surface_distance(const Vec<Dim> &x) const;
    // The slot mirrored across the plane x_axis = wall.
    [[nodiscard]] Slot mirrored(int axis, double wall) const;
};

} // namespace ehm
