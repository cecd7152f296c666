#pragma once
// Runs and checks of scenarios with a [material] table (the solid alone, no water).
#include "ehm/sim/driver.hpp"

namespace ehm {

template <int Dim> nlohmann::json run_solid(const Scenario &sc, const RunOptions &options);
template <int Dim> std::string check_solid(const Scenario &sc);

// Nominal stress-strain curve analysis (docs/model.md): the peak, and the elastic modulus as
// the least-squares slope of the points whose stress lies between 10 % and 50 % of the peak.
struct CurveSummary {
    double peak_stress = 0.0, peak_strain = 0.0, modulus = 0.0;
};
CurveSummary summarise_curve(const std::vector<double> &strain, const std::vector<double> &stress);

} // namespace ehm
