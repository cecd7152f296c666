#pragma once
// Runs and checks of scenarios with a [material] table: the solid, dry or coupled with the
// seepage (both [hydraulics] and [material]).
#include "ehm/sim/driver.hpp"

namespace ehm {

template <int Dim> std::string check_solid(const Scenario &sc, int ranks);

} // namespace ehm
