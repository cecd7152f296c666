// PNG output: an in-memory libpng encoder (so the file can be written atomically) and the
// colour-map picture of a grid field with a title and a labelled colour bar.
#include "ehm/io/png_writer.hpp"

#include "ehm/core/error.hpp"
#include "ehm/io/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <png.h>

namespace ehm::io {

namespace {

// --- PNG encoding ---------------------------------------------------------------------------

struct PngSink {
    std::string bytes;
    std::string error; // libpng's message when it gives up
};

void sink_write(png_structp png, png_bytep data, png_size_t length) {
    auto *sink = static_cast<PngSink *>(png_get_io_ptr(png));
    // libpng is C: an exception must not unwind through it, so report failure with png_error
    // (a longjmp) once the catch block is left.
    bool failed = false;
    try {
        sink->bytes.append(reinterpret_cast<const char *>(data), length);
    } catch (...) {
        failed = true;
    }
    if (failed)
        png_error(png, "out of memory");
}

void sink_flush(png_structp /*png*/) {}

void sink_error(png_structp png, png_const_charp message) {
    auto *sink = static_cast<PngSink *>(png_get_error_ptr(png));
    if (sink != nullptr && sink->error.empty()) {
        try {
            sink->error = message;
        } catch (...) { // keep the longjmp below reachable whatever happens
        }
    }
    png_longjmp(png, 1);
}

void sink_warning(png_structp /*png*/, png_const_charp /*message*/) {}

// Holds only trivially destructible locals, because a longjmp out of it skips destructors.
bool run_encoder(png_structp png, png_infop info, int width, int height, png_bytepp rows,
                 PngSink *sink) {
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_set_write_fn(png, sink, sink_write, sink_flush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    return true;
}

std::string encode_png(const std::filesystem::path &path, int width, int height,
                       const std::vector<unsigned char> &rgb) {
    PngSink sink;
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, sink_error, sink_warning);
    png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        throw RunError(
            fmt::format("cannot write '{}': libpng initialisation failed", path.string()));
    }
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    const std::size_t stride = 3 * static_cast<std::size_t>(width);
    for (std::size_t y = 0; y < rows.size(); ++y) {
        // libpng only reads the rows; its API just lacks the const.
        rows[y] = const_cast<png_bytep>(rgb.data() + y * stride);
    }
    const bool ok = run_encoder(png, info, width, height, rows.data(), &sink);
    png_destroy_write_struct(&png, &info);
    if (!ok) {
        throw RunError(fmt::format("cannot write '{}': PNG encoding failed: {}", path.string(),
                                   sink.error.empty() ? "unknown libpng error" : sink.error));
    }
    return std::move(sink.bytes);
}

// --- colour map -----------------------------------------------------------------------------

struct Rgb {
    unsigned char r, g, b;
};

// matplotlib's viridis sampled at t = 0, 1/8, ..., 1: perceptually uniform and readable
// by colour-blind users and in greyscale print.
constexpr std::array<Rgb, 9> viridis_anchors{{{68, 1, 84},
                                              {71, 44, 122},
                                              {59, 81, 139},
                                              {44, 113, 142},
                                              {33, 144, 141},
                                              {39, 173, 129},
                                              {92, 200, 99},
                                              {170, 220, 50},
                                              {253, 231, 37}}};

constexpr Rgb nan_colour{160, 160, 160};
constexpr Rgb black{0, 0, 0};

Rgb viridis(double t) {
    t = std::clamp(t, 0.0, 1.0);
    const double x = t * static_cast<double>(viridis_anchors.size() - 1);
    const auto k = std::min(static_cast<std::size_t>(x), viridis_anchors.size() - 2);
    const double f = x - static_cast<double>(k);
    const Rgb &a = viridis_anchors[k];
    const Rgb &b = viridis_anchors[k + 1];
    auto mix = [f](unsigned char u, unsigned char v) {
        return static_cast<unsigned char>(std::lround(u + f * (v - u)));
    };
    return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

// --- drawing helpers ------------------------------------------------------------------------

struct Canvas {
    int width, height;
    std::vector<unsigned char> rgb;

    // Starts white: the background of the margins.
    Canvas(int w, int h) : width(w), height(h), rgb(3 * static_cast<std::size_t>(w) * h, 255) {}

    void put(int x, int y, Rgb c) {
        if (x < 0 || y < 0 || x >= width || y >= height)
            return;
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * width + x);
        rgb[k] = c.r;
        rgb[k + 1] = c.g;
        rgb[k + 2] = c.b;
    }
    void fill(int x0, int y0, int w, int h, Rgb c) {
        for (int y = y0; y < y0 + h; ++y) {
            for (int x = x0; x < x0 + w; ++x)
                put(x, y, c);
        }
    }
    // A one-pixel frame just outside the rectangle, so it never hides data.
    void frame(int x0, int y0, int w, int h, Rgb c) {
        fill(x0 - 1, y0 - 1, w + 2, 1, c);
        fill(x0 - 1, y0 + h, w + 2, 1, c);
        fill(x0 - 1, y0, 1, h, c);
        fill(x0 + w, y0, 1, h, c);
    }
    void text(int x, int y, const std::string &s, int scale, Rgb c) {
        draw_text(rgb, width, height, x, y, s, scale, c.r, c.g, c.b);
    }
};

std::string format_g(double value, int precision) {
    std::array<char, 64> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%.*g", precision, value);
    return buffer.data();
}

// "%.3g" labels, with more digits only when a narrow range would make neighbours identical.
std::vector<std::string> tick_labels(double lo, double hi, int count, double unit_scale) {
    std::vector<std::string> labels(static_cast<std::size_t>(count));
    for (int precision = 3; precision <= 12; ++precision) {
        for (int k = 0; k < count; ++k) {
            const double v = lo + (hi - lo) * k / (count - 1);
            labels[static_cast<std::size_t>(k)] = format_g(v * unit_scale, precision);
        }
        if (std::adjacent_find(labels.begin(), labels.end()) == labels.end())
            break;
    }
    return labels;
}

// --- map pictures -------------------------------------------------------------------------

// The pixel geometry both kinds of map share: cell size, font metrics and the map's place.
struct MapLayout {
    int cell;
    int map_w, map_h;
    int ts; // font dot size in pixels
    int char_w, char_h;
    int margin;
    int map_x, map_y;
};

// Integer pixels per cell keep every cell the same size; the height cap keeps tall grids from
// producing pictures that no screen shows whole.
MapLayout map_layout(int nx, int ny, int target_width) {
    constexpr int max_map_height = 1000;
    MapLayout l{};
    l.cell = std::max(1, std::max(target_width, 1) / nx);
    l.cell = std::min(l.cell, std::max(1, max_map_height / ny));
    l.map_w = nx * l.cell;
    l.map_h = ny * l.cell;
    l.ts = target_width >= 400 ? 2 : 1;
    l.char_w = 6 * l.ts;
    l.char_h = 7 * l.ts;
    l.margin = 6 * l.ts;
    l.map_x = l.margin;
    l.map_y = l.margin + l.char_h + 2 * l.margin;
    return l;
}

// The picture is as wide as its content or its title, whichever is wider.
int picture_width(const MapLayout &l, int content_w, const std::string &title) {
    const int title_w = 2 * l.margin + static_cast<int>(title.size()) * l.char_w;
    return std::max(content_w, title_w);
}

void draw_title(Canvas &canvas, const MapLayout &l, const std::string &title) {
    canvas.text(l.margin, l.margin, title, l.ts, black);
}

// Paints every grid cell with colour_of(value) and frames the map.
template <class ColourOf>
void draw_cells(Canvas &canvas, const MapLayout &l, const GridImage &image, ColourOf colour_of) {
    const int nx = image.nx;
    const int ny = image.ny;
    for (int py = 0; py < l.map_h; ++py) {
        const int j = ny - 1 - py / l.cell; // row 0 of the grid at the bottom of the picture
        for (int px = 0; px < l.map_w; ++px) {
            const double v = image.values[static_cast<std::size_t>(j) * nx + px / l.cell];
            canvas.put(l.map_x + px, l.map_y + py, colour_of(v));
        }
    }
    canvas.frame(l.map_x, l.map_y, l.map_w, l.map_h, black);
}

// The categorical legend: a framed swatch and a label per category, one row each.
struct Legend {
    int key_x, key_w, row_h;
};

void draw_legend(Canvas &canvas, const MapLayout &l, const Legend &legend,
                 const std::vector<GridImage::Category> &categories) {
    for (std::size_t k = 0; k < categories.size(); ++k) {
        const auto &c = categories[k];
        const int y = l.map_y + static_cast<int>(k) * legend.row_h;
        canvas.fill(legend.key_x, y, legend.key_w, l.char_h, Rgb{c.r, c.g, c.b});
        canvas.frame(legend.key_x, y, legend.key_w, l.char_h, black);
        canvas.text(legend.key_x + legend.key_w + 3 * l.ts, y, c.label, l.ts, black);
    }
}

// The categorical variant of write_png_map: same layout, a legend instead of the bar.
void write_category_map(const std::filesystem::path &path, const GridImage &image,
                        int target_width) {
    const MapLayout l = map_layout(image.nx, image.ny, target_width);
    std::size_t label_chars = 0;
    for (const auto &c : image.categories)
        label_chars = std::max(label_chars, c.label.size());
    const Legend legend{l.map_x + l.map_w + 3 * l.margin, 10 * l.ts, l.char_h + 4 * l.ts};
    const int content_w = legend.key_x + legend.key_w + 2 * l.ts +
                          static_cast<int>(label_chars) * l.char_w + l.margin;
    const int width = picture_width(l, content_w, image.title);
    const int legend_h = static_cast<int>(image.categories.size()) * legend.row_h;
    const int height = l.map_y + std::max(l.map_h, legend_h) + l.margin + 1;

    Canvas canvas(width, height);
    draw_title(canvas, l, image.title);
    const auto count = static_cast<double>(image.categories.size());
    draw_cells(canvas, l, image, [&](double v) {
        if (std::isnan(v) || v < 0 || v >= count)
            return nan_colour;
        const auto &c = image.categories[static_cast<std::size_t>(v)];
        return Rgb{c.r, c.g, c.b};
    });
    draw_legend(canvas, l, legend, image.categories);
    write_png_rgb(path, width, height, canvas.rgb);
}

// Colour range: the finite data range unless the caller fixed it (e.g. the same range for
// every frame of a run).
std::pair<double, double> colour_range(const GridImage &image) {
    double lo = 0.0, hi = 0.0;
    bool any_finite = false;
    for (double v : image.values) {
        if (!std::isfinite(v))
            continue;
        lo = any_finite ? std::min(lo, v) : v;
        hi = any_finite ? std::max(hi, v) : v;
        any_finite = true;
    }
    if (image.min)
        lo = *image.min;
    if (image.max)
        hi = *image.max;
    if (lo > hi)
        std::swap(lo, hi);
    if (!(hi > lo)) { // a uniform field: still a valid picture, no division by zero
        lo -= 1.0;
        hi += 1.0;
    }
    return {lo, hi};
}

constexpr int tick_count = 5;

// The vertical colour bar beside the map, with its ticks and their labels.
struct ColourBar {
    int x, y, w, h;
    int tick_len;
    int label_x;
};

ColourBar colour_bar(const MapLayout &l) {
    ColourBar bar{};
    bar.x = l.map_x + l.map_w + 3 * l.margin;
    bar.y = l.map_y;
    bar.w = 10 * l.ts;
    // A short map still gets a bar tall enough to separate its five labels.
    bar.h = std::max(l.map_h, tick_count * (l.char_h + 2 * l.ts) * 2);
    bar.tick_len = 2 * l.ts;
    bar.label_x = bar.x + bar.w + bar.tick_len + 2 * l.ts;
    return bar;
}

void draw_colour_bar(Canvas &canvas, const ColourBar &bar) {
    for (int py = 0; py < bar.h; ++py) {
        const double t = bar.h > 1 ? 1.0 - static_cast<double>(py) / (bar.h - 1) : 0.5;
        canvas.fill(bar.x, bar.y + py, bar.w, 1, viridis(t));
    }
    canvas.frame(bar.x, bar.y, bar.w, bar.h, black);
}

void draw_ticks(Canvas &canvas, const MapLayout &l, const ColourBar &bar,
                const std::vector<std::string> &labels) {
    for (int k = 0; k < tick_count; ++k) {
        // Tick 0 is the minimum, at the bottom of the bar.
        const double up = static_cast<double>(k) / (tick_count - 1);
        const int ty = bar.y + static_cast<int>(std::lround((bar.h - 1) * (1.0 - up)));
        canvas.fill(bar.x + bar.w, ty, bar.tick_len, std::max(1, l.ts / 2), black);
        canvas.text(bar.label_x, ty - l.char_h / 2, labels[static_cast<std::size_t>(k)], l.ts,
                    black);
    }
}

} // namespace

void write_png_rgb(const std::filesystem::path &path, int width, int height,
                   const std::vector<unsigned char> &rgb) {
    if (width <= 0 || height <= 0 ||
        rgb.size() < 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
        throw std::invalid_argument(fmt::format("write_png_rgb '{}': bad size {} x {} for {} bytes",
                                                path.string(), width, height, rgb.size()));
    }
    write_file_atomic(path, encode_png(path, width, height, rgb));
}

void write_png_map(const std::filesystem::path &path, const GridImage &image, int target_width) {
    const int nx = image.nx;
    const int ny = image.ny;
    if (nx <= 0 || ny <= 0 || image.values.size() != static_cast<std::size_t>(nx) * ny) {
        throw std::invalid_argument(fmt::format("write_png_map '{}': {} values for a {} x {} grid",
                                                path.string(), image.values.size(), nx, ny));
    }

    if (!image.categories.empty()) {
        write_category_map(path, image, target_width);
        return;
    }
    const auto [lo, hi] = colour_range(image);
    const MapLayout l = map_layout(nx, ny, target_width);
    const std::vector<std::string> labels = tick_labels(lo, hi, tick_count, image.unit_scale);
    std::size_t label_chars = 0;
    for (const auto &s : labels)
        label_chars = std::max(label_chars, s.size());
    const ColourBar bar = colour_bar(l);
    const int content_w = bar.label_x + static_cast<int>(label_chars) * l.char_w + l.margin;
    const int width = picture_width(l, content_w, image.title);
    const int height = l.map_y + bar.h + l.char_h / 2 + l.margin + 1;

    Canvas canvas(width, height);
    draw_title(canvas, l, image.title);
    const double span = hi - lo;
    draw_cells(canvas, l, image, [lo = lo, span](double v) {
        return std::isnan(v) ? nan_colour : viridis((v - lo) / span);
    });
    draw_colour_bar(canvas, bar);
    draw_ticks(canvas, l, bar, labels);
    write_png_rgb(path, width, height, canvas.rgb);
}

} // namespace ehm::io
