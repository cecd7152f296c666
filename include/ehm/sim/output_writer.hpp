#pragma once
// Everything a run writes to its output folder: scenario.resolved.toml, history.csv,
// lines/<name>.csv, fields.pvd + fields/*.vtu, images/<field>_<step>.png and summary.json.
// Every file is written whole and atomically (tmp + rename); CSVs are rewritten at each
// output from rows kept in memory, so a killed run leaves complete files.
#include "ehm/sim/frame_helpers.hpp"
#include "ehm/sim/line_sampler.hpp"
#include "ehm/sim/seepage_run.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ehm {

template <int Dim> class OutputWriter {
public:
    OutputWriter(const Scenario &sc, const Model<Dim> &model, std::filesystem::path folder);

    void start(); // creates folders, writes scenario.resolved.toml
    // The logs and the frame list written so far, for checkpoints.
    void save(io::CheckpointWriter &w) const;
    void restore(const io::CheckpointReader &r);
    void frame(SeepageRun<Dim> &run); // one output time
    void finish(const nlohmann::json &summary);

    [[nodiscard]] const std::filesystem::path &folder() const { return folder_; }
    [[nodiscard]] int frames() const { return frames_.size(); }
    // With the osmotic_force field: the largest seepage force (Eq 16, N/m^3) over the output
    // frames after t = 0 on rock particles within two spacings of flaw water.
    [[nodiscard]] double osmotic_peak() const { return osmotic_peak_; }
    // The same over every rock particle, and where it was.
    [[nodiscard]] double osmotic_max() const { return osmotic_max_; }
    [[nodiscard]] const Vec<Dim> &osmotic_max_at() const { return osmotic_max_at_; }

private:
    void write_vtu(SeepageRun<Dim> &run, const std::string &file);
    void write_images(SeepageRun<Dim> &run);
    void write_lines(SeepageRun<Dim> &run);
    void write_history(SeepageRun<Dim> &run);
    // Eq 16 for the current heads (a still skeleton), per owned particle.
    [[nodiscard]] std::vector<Vec<Dim>> osmotic(SeepageRun<Dim> &run) const;

    const Scenario &sc_;
    const Model<Dim> &model_;
    std::filesystem::path folder_;
    std::vector<LineSampler<Dim>> samplers_;
    std::vector<CsvLog> lines_;
    std::optional<CsvLog> history_;
    FrameList frames_;
    std::vector<Index> near_water_; // rock particles within two spacings of flaw water
    double osmotic_peak_ = 0.0, osmotic_max_ = 0.0;
    Vec<Dim> osmotic_max_at_ = Vec<Dim>::Zero();
};

// Short human time: "0.1 d", "12 ms", "3.5 h".
std::string human_time(double seconds);

} // namespace ehm
