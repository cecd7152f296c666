#include "ehm/sim/frame_writer.hpp"

#include "ehm/io/vtu_writer.hpp"
#include "ehm/sim/frame_helpers.hpp"

#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <stdexcept>

namespace ehm {

namespace {

// fields/frame_<step>_rank<r>.vtu for the frame `stem` (fields/frame_<step>).
std::filesystem::path piece_name(const std::string &stem, int rank) {
    return fmt::format("{}_rank{}.vtu", stem, rank);
}

// A resumed run may write a frame again in the other form, or with fewer pieces, than the
// run before it did: rank 0 removes the files of that frame that the new one does not name
// (`pieces` = 0: a single .vtu), so the folder holds one form of each frame.
void remove_other_form(const std::filesystem::path &stem, int pieces) {
    if (!io::writes_output())
        return;
    std::error_code ec;
    std::filesystem::remove(stem.string() + (pieces == 0 ? ".pvtu" : ".vtu"), ec);
    for (int r = pieces;; ++r) {
        const auto piece = piece_name(stem.string(), r);
        if (!std::filesystem::exists(piece, ec))
            break;
        std::filesystem::remove(piece, ec);
    }
}

} // namespace

std::string human_time(double s) {
    if (s == 0)
        return "0 s";
    if (s >= 86400.0 * 0.1)
        return fmt::format("{:.4g} d", s / 86400.0);
    if (s >= 3600.0)
        return fmt::format("{:.4g} h", s / 3600.0);
    if (s >= 1.0)
        return fmt::format("{:.4g} s", s);
    if (s >= 1e-3)
        return fmt::format("{:.4g} ms", s * 1e3);
    return fmt::format("{:.4g} us", s * 1e6);
}

template <int Dim>
FrameWriter<Dim>::FrameWriter(FrameWriterOptions options, FieldStore &store,
                              const Lattice<Dim> &lattice, const Particles<Dim> &particles,
                              std::function<std::span<const Vec<Dim>>()> points)
    : options_(std::move(options)), store_(store), lattice_(lattice), particles_(particles),
      points_(std::move(points)), frames_(options_.out / "fields.pvd") {}

template <int Dim> void FrameWriter<Dim>::register_fields(Registry &registry) {
    registry.fields.keep_text(
        "frames", [this] { return frames_.text(); },
        [this](std::string text) { frames_.restore(text); });
}

template <int Dim> void FrameWriter<Dim>::frame(long step, double time) {
    const Index n = particles_.owned;
    const auto n_values = [&](const FrameField &f) {
        return static_cast<std::size_t>(n) * static_cast<std::size_t>(f.components);
    };
    // Views of the store's values (its deque keeps their addresses, and nothing recomputes a
    // field within the frame): a copy would cost the frame's whole size again (208 bytes per
    // particle for a solid's six usual fields, bench/README.md "Memory").
    std::vector<io::PointArray> arrays;
    auto add = [&](const std::string &name) {
        const auto &f = store_.field(name);
        if (f.values.size() < n_values(f))
            throw std::logic_error(fmt::format("frame: field '{}' holds {} values, fewer than the "
                                               "{} of {} particles x {} components",
                                               f.name, f.values.size(), n_values(f), n,
                                               f.components));
        arrays.push_back(
            {f.name, f.components, std::span<const double>(f.values).first(n_values(f))});
    };
    for (const auto &key : options_.keys)
        for (const auto &name : store_.fields_of(key))
            add(name);
    for (const auto &name : store_.fields_of(""))
        add(name);
    const auto stem = fmt::format("fields/frame_{:06d}{}", step, suffix());
    // Vec<Dim> is Dim packed doubles (Eigen's fixed-size vectors have no padding).
    static_assert(sizeof(Vec<Dim>) == Dim * sizeof(double));
    const auto points = points_();
    const std::span<const double> coordinates(reinterpret_cast<const double *>(points.data()),
                                              Dim * static_cast<std::size_t>(n));
    const bool pieces = distribution_ != nullptr && distribution_->comm().distributed();
    remove_other_form(options_.out / stem, pieces ? distribution_->comm().size() : 0);
    if (pieces) {
        write_pieces(stem, arrays, coordinates);
        frames_.add(time, stem + ".pvtu", store_.steady_frame());
    } else {
        io::write_vtu(options_.out / (stem + ".vtu"), coordinates, Dim, arrays);
        frames_.add(time, stem + ".vtu", store_.steady_frame());
    }
    if (options_.images)
        write_maps(step, time);
}

template <int Dim>
void FrameWriter<Dim>::write_pieces(const std::string &stem, std::span<const io::PointArray> arrays,
                                    std::span<const double> coordinates) {
    const auto &comm = distribution_->comm();
    const auto mine = distribution_->plan().mine();
    const std::size_t m = mine.size();
    // Copies of this rank's rows only: 1/ranks of the frame.
    std::vector<std::vector<double>> values(arrays.size());
    std::vector<io::PointArray> own;
    for (std::size_t a = 0; a < arrays.size(); ++a) {
        const auto c = static_cast<std::size_t>(arrays[a].components);
        values[a].resize(m * c);
        for (std::size_t k = 0; k < m; ++k)
            for (std::size_t d = 0; d < c; ++d)
                values[a][k * c + d] = arrays[a].values[static_cast<std::size_t>(mine[k]) * c + d];
        own.push_back({arrays[a].name, arrays[a].components, values[a]});
    }
    std::vector<double> xyz(m * Dim);
    std::vector<std::int64_t> ids(m);
    for (std::size_t k = 0; k < m; ++k) {
        ids[k] = mine[k];
        for (std::size_t d = 0; d < Dim; ++d)
            xyz[k * Dim + d] = coordinates[static_cast<std::size_t>(mine[k]) * Dim + d];
    }
    io::write_vtu_piece(options_.out / piece_name(stem, comm.rank()), xyz, Dim, own, ids);
    // The .pvtu (and the .pvd after it) name only pieces that are already on disk.
    comm.barrier();
    std::vector<std::string> sources;
    for (int r = 0; r < comm.size(); ++r)
        sources.push_back(piece_name(stem, r).filename().string());
    io::write_pvtu(options_.out / (stem + ".pvtu"), arrays, sources);
}

template <int Dim> std::string FrameWriter<Dim>::suffix() const {
    return options_.steady && !store_.steady_frame() ? "_initial" : "";
}

template <int Dim> void FrameWriter<Dim>::write_maps(long step, double time) {
    const std::string when = options_.step_in_title
                                 ? fmt::format("step {}, t = {}", step, human_time(time))
                                 : fmt::format("t = {}", human_time(time));
    // The fields first (the store computes them on first use), then the pictures, each on
    // its own thread: encoding them is most of an output frame's time.
    std::vector<std::pair<const MapSpec *, const FrameField *>> pictures;
    for (const auto &key : options_.keys)
        for (const auto &m : maps_)
            if (m.key == key)
                pictures.emplace_back(&m, &store_.field(m.field));
    std::vector<std::exception_ptr> failed(pictures.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t k = 0; k < pictures.size(); ++k) {
        const auto &[m, f] = pictures[k];
        const std::function<double(Index)> value = [&](Index i) {
            if (m->component >= 0)
                return f->at(i, m->component);
            double sum = 0.0;
            for (int c = 0; c < f->components; ++c)
                sum += f->at(i, c) * f->at(i, c);
            return std::sqrt(sum);
        };
        try {
            write_field_image(
                options_.out / "images" / fmt::format("{}_{:06d}{}.png", m->stem, step, suffix()),
                lattice_, particles_, fmt::format("{}, {}", m->title, when), m->scale, value);
        } catch (...) {
            failed[k] = std::current_exception();
        }
    }
    for (const auto &e : failed)
        if (e)
            std::rethrow_exception(e);
}

template class FrameWriter<2>;
template class FrameWriter<3>;

} // namespace ehm
