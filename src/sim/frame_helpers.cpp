#include "ehm/sim/frame_helpers.hpp"

#include "ehm/io/png_writer.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

namespace ehm {

template <int Dim>
void write_field_image(const std::filesystem::path &path, const Lattice<Dim> &lat,
                       const Particles<Dim> &p, const std::string &title, double unit_scale,
                       const std::function<double(Index)> &value) {
    const int up = Dim == 3 ? 2 : 1;
    const int slice = Dim == 3 ? lat.count[1] / 2 : 0;
    io::GridImage img;
    img.nx = lat.count[0];
    img.ny = lat.count[up];
    img.values.assign(static_cast<std::size_t>(img.nx) * img.ny, std::nan(""));
    img.unit_scale = unit_scale;
    img.title = title;
    for (Index i = 0; i < p.owned; ++i) {
        const auto &c = p.cell[i];
        if (Dim == 3 && c[1] != slice)
            continue;
        img.values[static_cast<std::size_t>(c[up]) * img.nx + c[0]] = value(i);
    }
    io::write_png_map(path, img);
}

template void write_field_image(const std::filesystem::path &, const Lattice<2> &,
                                const Particles<2> &, const std::string &, double,
                                const std::function<double(Index)> &);
template void write_field_image(const std::filesystem::path &, const Lattice<3> &,
                                const Particles<3> &, const std::string &, double,
                                const std::function<double(Index)> &);

} // namespace ehm
