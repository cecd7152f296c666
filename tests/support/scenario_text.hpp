#pragma once
// Helpers shared by the tests: scenarios written inline as TOML text.
#include "ehm/config/document.hpp"
#include "ehm/config/scenario.hpp"

#include <string>

namespace ehm::testing {

inline Scenario scenario_from(const std::string &text) {
    return read_scenario(parse_document(text, "test.toml"), "test.toml");
}

// A closed box of nx x ny particles at 1 m (or nx x ny x nz in 3D), uniform properties.
inline std::string box_scenario(int nx, int ny, int nz = 0, const std::string &extra = "") {
    const bool three = nz > 0;
    std::string box = three ? "[[0, 0, 0], [" + std::to_string(nx) + ", " + std::to_string(ny) +
                                  ", " + std::to_string(nz) + "]]"
                            : "[[0, 0], [" + std::to_string(nx) + ", " + std::to_string(ny) + "]]";
    return "name = \"box\"\ndimension = " + std::string(three ? "3" : "2") +
           "\n[domain]\nbox = " + box +
           "\nspacing = 1.0\n[hydraulics]\npermeability = 1e-6\n"
           "specific_storage = 1e-5\n" +
           extra + "\n[time]\nsteps = 1\n";
}

} // namespace ehm::testing
