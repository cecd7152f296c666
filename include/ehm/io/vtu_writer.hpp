#pragma once
// ParaView output: an unstructured grid of vertices (one per particle) with point data, in
// VTK XML (.vtu) with raw appended binary data; and the .pvd collection that lists the frames.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ehm::io {

struct PointArray {
    std::string name;           // e.g. "pressure_Pa"; units in the name
    int components = 1;         // 1 or 3 (vectors are padded to 3 components for ParaView)
    std::span<const double> values; // size = points * components; a view, not a copy: the
                                    // caller's arrays are streamed into the file as they are
};

// points: size n, always 3 coordinates (z = 0 in 2D).
void write_vtu(const std::filesystem::path &path, std::span<const std::array<double, 3>> points,
               std::span<const PointArray> arrays);
// The same from `dimension` (2 or 3) coordinates per point, padded with z = 0 as the file is
// streamed (no padded copy of the positions is made).
void write_vtu(const std::filesystem::path &path, std::span<const double> coordinates,
               int dimension, std::span<const PointArray> arrays);

// One rank's piece of a distributed frame: its particles, with an Int64 point array
// "particle_id" (each particle's index in the whole frame, so the pieces can be put back in
// the one-rank order), written by this rank (io::write_own_file_atomic).
void write_vtu_piece(const std::filesystem::path &path, std::span<const double> coordinates,
                     int dimension, std::span<const PointArray> arrays,
                     std::span<const std::int64_t> particle_ids);

// The .pvtu that joins the pieces `sources` (file names relative to the .pvtu's folder, in
// rank order); `arrays` gives the names and components of the pieces' arrays (their values are
// not read), "particle_id" and the points are added.
void write_pvtu(const std::filesystem::path &path, std::span<const PointArray> arrays,
                std::span<const std::string> sources);

struct PvdEntry {
    double time = 0.0;
    std::string file; // relative to the .pvd
    bool steady = false; // a steady solve's result, at the initial state's time: name="steady"
};
void write_pvd(const std::filesystem::path &path, std::span<const PvdEntry> entries);

} // namespace ehm::io
