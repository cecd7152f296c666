#pragma once
// Output files rewritten whole at each change, so that a killed run leaves complete files:
// a CSV log kept in memory and the .pvd collection of the frames.
#include "ehm/io/atomic_file.hpp"
#include "ehm/io/vtu_writer.hpp"

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace ehm {

// A CSV file kept in memory and rewritten whole (atomically) at each append, so that a
// killed run leaves a complete file.
class CsvLog {
public:
    CsvLog(std::filesystem::path path, std::string header)
        : path_(std::move(path)), text_(std::move(header) + "\n") {}
    void append(const std::string &rows) {
        text_ += rows;
        io::write_file_atomic(path_, text_);
    }
    // For logs with many rows (the crack log): append in memory, write at flush().
    void append_later(const std::string &rows) { text_ += rows; }
    void flush() {
        io::write_file_atomic(path_, text_);
        last_write_ = std::chrono::steady_clock::now();
    }
    // For frequent rows (the solid history): written at most every two seconds, and at each
    // flush(); a killed run's rows since then come back from its last checkpoint on --resume.
    void append_throttled(const std::string &rows) {
        text_ += rows;
        if (std::chrono::steady_clock::now() - last_write_ > std::chrono::seconds(2))
            flush();
    }
    // For checkpoints: the whole text, header included, and its restoration.
    [[nodiscard]] const std::string &text() const { return text_; }
    void restore(std::string text) {
        text_ = std::move(text);
        flush();
    }

private:
    std::filesystem::path path_;
    std::string text_;
    std::chrono::steady_clock::time_point last_write_{};
};

// The .pvd collection of every frame written so far.
class FrameList {
public:
    explicit FrameList(std::filesystem::path pvd) : pvd_(std::move(pvd)) {}
    void add(double time, const std::string &file, bool steady = false) {
        entries_.push_back({time, file, steady});
        io::write_pvd(pvd_, entries_);
    }
    [[nodiscard]] int size() const { return static_cast<int>(entries_.size()); }
    // For checkpoints: "time file" lines ("time file steady" for a steady result), and their
    // restoration.
    [[nodiscard]] std::string text() const;
    void restore(const std::string &text);

private:
    std::filesystem::path pvd_;
    std::vector<io::PvdEntry> entries_;
};

} // namespace ehm
