#pragma once
// Colour maps of a field on the lattice, with a titled colour scale bar, written with libpng,
// so that a user sees a result without ParaView.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ehm::io {

// A field on a regular nx x ny grid of cells, row 0 at the bottom (y up). Cells with no
// particle (an empty flaw) hold NaN and are drawn grey.
struct GridImage {
    int nx = 0, ny = 0;
    std::vector<double> values;     // size nx * ny, index = j * nx + i
    std::string title;              // e.g. "pressure (MPa) at t = 1 d"
    double unit_scale = 1.0;        // values are multiplied by this for the scale labels
    std::optional<double> min, max; // colour range; default: data range
    // Categorical map instead of a colour scale: values are indices into this list (NaN: no
    // particle), drawn in the category's colour, with a legend in place of the colour bar.
    struct Category {
        std::string label;
        unsigned char r, g, b;
    };
    std::vector<Category> categories;
};

// Writes a PNG: the map scaled to about `target_width` pixels wide, the title above and a
// colour bar with labelled ticks on the right (viridis-like colour map).
void write_png_map(const std::filesystem::path &path, const GridImage &image,
                   int target_width = 800);

// Draws text into an RGB buffer with the built-in 5x7 bitmap font (ASCII 32-126).
// scale = pixel size of one font dot. Used by the maps and by plots.
void draw_text(std::vector<unsigned char> &rgb, int width, int height, int x, int y,
               const std::string &text, int scale, unsigned char r, unsigned char g,
               unsigned char b);

// Writes an RGB buffer (row 0 at the top) as PNG.
void write_png_rgb(const std::filesystem::path &path, int width, int height,
                   const std::vector<unsigned char> &rgb);

} // namespace ehm::io
