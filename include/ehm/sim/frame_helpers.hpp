#pragma once
// Pieces shared by the seepage and solid output writers.
#include "ehm/geom/lattice.hpp"
#include "ehm/io/csv_log.hpp"
#include "ehm/io/atomic_file.hpp"
#include "ehm/io/vtu_writer.hpp"

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ehm {

// A colour map of a per-particle value on the lattice (3D: the x-z plane through the middle).
template <int Dim>
void write_field_image(const std::filesystem::path &path, const Lattice<Dim> &lattice,
                       const Particles<Dim> &particles, const std::string &title, double unit_scale,
                       const std::function<double(Index)> &value);

} // namespace ehm
