#pragma once
// The one-dimensional seepage column of the column and guard tests: length 1 m and three
// spacings wide (and deep in 3D), its left edge held at `left_pressure`, its right one at 0,
// kappa = S = 1e-6 (D = 1 m^2/s), to t = 0.05 s; implicit steps of dx^2 S / (4 kappa).
// `left_where` replaces the left edge by another held region (a box at the left end).
#include "ehm/core/types.hpp"

#include <fmt/format.h>
#include <string>

namespace ehm::testing {

constexpr double column_length = 1.0, column_kappa = 1e-6, column_storage = 1e-6,
                 column_end = 0.05;

inline std::string column_scenario(int cells, const std::string &scheme,
                                   const std::string &integration, int dimension,
                                   double left_pressure,
                                   const std::string &left_where = R"({ edge = "left" })") {
    const double length = column_length, dx = length / cells;
    const std::string box = dimension == 2
                                ? fmt::format("[[0, 0], [{}, {}]]", length, 3 * dx)
                                : fmt::format("[[0, 0, 0], [{}, {}, {}]]", length, 3 * dx, 3 * dx);
    return fmt::format(
        R"(name = "column"
dimension = {}
[domain]
box = {}
spacing = {}
[hydraulics]
permeability = {}
specific_storage = {}
[[hydraulics.boundaries]]
where = {}
pressure = {}
[[hydraulics.boundaries]]
where = {{ edge = "right" }}
pressure = 0
[seepage]
scheme = "{}"
integration = "{}"
{}
[time]
end_time = {}
)",
        dimension, box, dx, column_kappa, column_storage, left_where, left_pressure, scheme,
        integration,
        integration == "implicit"
            ? fmt::format("dt = {}", 0.25 * dx * dx * column_storage / column_kappa)
            : "",
        column_end);
}

} // namespace ehm::testing
