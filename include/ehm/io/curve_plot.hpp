#pragma once
// A line plot (one or more curves on shared axes) drawn into a PNG with the built-in font:
// the stress-strain curve of a run, without a plotting stack.
#include <filesystem>
#include <string>
#include <vector>

namespace ehm::io {

struct Curve {
    std::vector<double> x, y;
    unsigned char r = 30, g = 80, b = 200;
};

struct CurvePlot {
    std::string title, x_label, y_label;
    std::vector<Curve> curves;
    double x_scale = 1.0, y_scale = 1.0; // applied to the tick labels
    std::vector<double> marks_x;         // vertical marker lines (e.g. initiation, peak)
};

void write_curve_png(const std::filesystem::path &path, const CurvePlot &plot, int width = 800,
                     int height = 500);

} // namespace ehm::io
