#pragma once
// The one writer of frames: fields/frame_<step>.vtu (a distributed run: .pvtu of pieces) with the
// store's frame fields of the requested output keys (then those written always), the fields.pvd
// collection, and the colour maps images/<stem>_<step>.png that the stages register, each drawn
// from a frame field by name. Registered as the last stage, so the stages' frame hooks (logs,
// damage) run first.
#include "ehm/core/field_store.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/io/csv_log.hpp"
#include "ehm/io/vtu_writer.hpp"
#include "ehm/parallel/halo.hpp"
#include "ehm/time/stage.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ehm {

// A colour map of one component of a frame field, or of its magnitude (component -1).
struct MapSpec {
    std::string key;   // drawn when this output key is requested
    std::string stem;  // images/<stem>_<step>.png
    std::string title; // "pore pressure (MPa)"
    std::string field; // frame field name
    int component = 0; // -1: the magnitude of a 3-component field
    double scale = 1.0;
};

struct FrameWriterOptions {
    std::filesystem::path out;
    std::vector<std::string> keys; // output.fields, in order
    bool images = false;
    bool step_in_title = false; // "title, step N, t = T" (mechanical runs) or "title, t = T"
    // seepage.integration = "steady": the initial state and the result share step 0; the
    // result keeps the step's file names, the initial state's end in "_initial".
    bool steady = false;
};

template <int Dim> class FrameWriter final : public Stage {
public:
    // `points` gives the positions the frame is drawn at (reference or current), `count`
    // particles of `particles` (the lattice's maps index them).
    FrameWriter(FrameWriterOptions options, FieldStore &store, const Lattice<Dim> &lattice,
                const Particles<Dim> &particles, std::function<std::span<const Vec<Dim>>()> points);

    void add_map(MapSpec map) { maps_.push_back(std::move(map)); }
    // A distributed run: each frame is fields/frame_<step>.pvtu, joining one piece per rank
    // (fields/frame_<step>_rank<r>.vtu, the rank's own particles in index order), which each
    // rank writes itself; the pictures stay rank 0's.
    void distribute(const Distribution &distribution) { distribution_ = &distribution; }
    void register_fields(Registry &registry) override;
    void frame(long step, double time) override;
    void summary(nlohmann::json &j) const override { j["output_frames"] = frames_.size(); }

private:
    void write_maps(long step, double time);
    // This rank's piece of the frame `stem` (a path below the output folder without its
    // extension), then, once every rank has written its own, rank 0's .pvtu.
    void write_pieces(const std::string &stem, std::span<const io::PointArray> arrays,
                      std::span<const double> coordinates);
    // "_initial" for the initial state of a steady run (FrameWriterOptions::steady), else "".
    [[nodiscard]] std::string suffix() const;

    FrameWriterOptions options_;
    FieldStore &store_;
    const Lattice<Dim> &lattice_;
    const Particles<Dim> &particles_;
    std::function<std::span<const Vec<Dim>>()> points_;
    std::vector<MapSpec> maps_;
    FrameList frames_;
    const Distribution *distribution_ = nullptr;
};

// Short human time: "0.1 d", "12 ms", "3.5 h".
std::string human_time(double seconds);

} // namespace ehm
