#include "ehm/io/curve_plot.hpp"

#include "ehm/io/png_writer.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace ehm::io {
namespace {

// Round tick spacing: 1, 2 or 5 times a power of ten, about `count` ticks over the range.
double tick_step(double range, int count) {
    const double raw = range / count;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (raw <= m * power)
            return m * power;
    return 10.0 * power;
}

void put(std::vector<unsigned char> &rgb, int w, int h, int x, int y, unsigned char r,
         unsigned char g, unsigned char b) {
    if (x < 0 || y < 0 || x >= w || y >= h)
        return;
    const auto k = 3 * (static_cast<std::size_t>(y) * w + x);
    rgb[k] = r, rgb[k + 1] = g, rgb[k + 2] = b;
}

void line(std::vector<unsigned char> &rgb, int w, int h, double x0, double y0, double x1, double y1,
          unsigned char r, unsigned char g, unsigned char b, int thick) {
    const int steps = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int s = 0; s <= steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0))),
                  y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
        for (int dx = 0; dx < thick; ++dx)
            for (int dy = 0; dy < thick; ++dy)
                put(rgb, w, h, x + dx, y + dy, r, g, b);
    }
}

} // namespace

void write_curve_png(const std::filesystem::path &path, const CurvePlot &plot, int w, int h) {
    std::vector<unsigned char> rgb(3 * static_cast<std::size_t>(w) * h, 255);
    double x_lo = 0, x_hi = -std::numeric_limits<double>::infinity(), y_lo = 0, y_hi = x_hi;
    for (const auto &c : plot.curves)
        for (std::size_t k = 0; k < c.x.size(); ++k) {
            if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k]))
                continue;
            x_lo = std::min(x_lo, c.x[k]), x_hi = std::max(x_hi, c.x[k]);
            y_lo = std::min(y_lo, c.y[k]), y_hi = std::max(y_hi, c.y[k]);
        }
    if (!(x_hi > x_lo))
        x_hi = x_lo + 1;
    if (!(y_hi > y_lo))
        y_hi = y_lo + 1;
    y_hi += 0.05 * (y_hi - y_lo);
    const int left = 90, right = 20, top = 44, bottom = 60;
    const int pw = w - left - right, ph = h - top - bottom;
    auto px = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * pw; };
    auto py = [&](double y) { return top + ph - (y - y_lo) / (y_hi - y_lo) * ph; };

    const double xs = tick_step(x_hi - x_lo, 6), ys = tick_step(y_hi - y_lo, 6);
    for (double t = std::ceil(x_lo / xs) * xs; t <= x_hi + 1e-12 * xs; t += xs) {
        line(rgb, w, h, px(t), top, px(t), top + ph, 225, 225, 225, 1);
        const auto label = fmt::format("{:.4g}", t * plot.x_scale);
        draw_text(rgb, w, h, static_cast<int>(px(t)) - 6 * static_cast<int>(label.size()),
                  top + ph + 8, label, 2, 0, 0, 0);
    }
    for (double t = std::ceil(y_lo / ys) * ys; t <= y_hi + 1e-12 * ys; t += ys) {
        line(rgb, w, h, left, py(t), left + pw, py(t), 225, 225, 225, 1);
        const auto label = fmt::format("{:.4g}", t * plot.y_scale);
        draw_text(rgb, w, h, left - 8 - 12 * static_cast<int>(label.size()),
                  static_cast<int>(py(t)) - 7, label, 2, 0, 0, 0);
    }
    for (double m : plot.marks_x)
        line(rgb, w, h, px(m), top, px(m), top + ph, 200, 60, 60, 1);
    line(rgb, w, h, left, top, left, top + ph, 0, 0, 0, 1);
    line(rgb, w, h, left, top + ph, left + pw, top + ph, 0, 0, 0, 1);
    for (const auto &c : plot.curves)
        for (std::size_t k = 1; k < c.x.size(); ++k)
            line(rgb, w, h, px(c.x[k - 1]), py(c.y[k - 1]), px(c.x[k]), py(c.y[k]), c.r, c.g, c.b,
                 2);
    draw_text(rgb, w, h, left, 4, plot.title, 2, 0, 0, 0);
    draw_text(rgb, w, h, left + pw / 2 - 6 * static_cast<int>(plot.x_label.size()), h - 24,
              plot.x_label, 2, 0, 0, 0);
    draw_text(rgb, w, h, 4, top - 16, plot.y_label, 2, 0, 0, 0);
    write_png_rgb(path, w, h, rgb);
}

} // namespace ehm::io
