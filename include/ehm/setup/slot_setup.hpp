#pragma once
// From a scenario's flaw to the geometry's slot (geom/flaw.hpp): centre, axes, half sizes,
// circle or box, the water's head.
#include "ehm/config/scenario.hpp"
#include "ehm/geom/flaw.hpp"

namespace ehm {

template <int Dim> Slot<Dim> make_slot(const FlawSpec &f, const Box<Dim> &sample);

} // namespace ehm
