#pragma once
// Runs and checks of scenarios with a [material] table (the solid alone, no water).
#include "ehm/mechanics/solid_model.hpp"
#include "ehm/sim/driver.hpp"

#include <utility>

namespace ehm {

// The mechanical step and the stable step: mechanics.dt if given (InputError above the stable
// step), else half of it. With coupling.biot_source the stable step is that of the undrained
// skeleton (the pore water stiffens it).
template <int Dim>
std::pair<double, double> mechanical_step(const Scenario &sc, const SolidModel<Dim> &solid);

template <int Dim> nlohmann::json run_solid(const Scenario &sc, const RunOptions &options);
template <int Dim> std::string check_solid(const Scenario &sc);

// Nominal stress-strain curve analysis (docs/model.md): the peak, and the elastic modulus as
// the least-squares slope of the points whose stress lies between 10 % and 50 % of the peak.
struct CurveSummary {
    double peak_stress = 0.0, peak_strain = 0.0, modulus = 0.0;
};
CurveSummary summarise_curve(const std::vector<double> &strain, const std::vector<double> &stress);

} // namespace ehm
