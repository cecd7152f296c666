#pragma once
// Every output file is written to "<name>.tmp-<pid>" in the same folder, flushed, and renamed
// over the final name, so a killed run never leaves a truncated file behind.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace ehm::io {

// Whether this process writes the run's files. In a distributed run every rank computes the
// same outputs and only rank 0 writes them: the command line turns writing off on the other
// ranks once, after MPI starts, before any run is built. The one process-wide setting of the
// library, as the rank is a property of the process; every file of a run is written through
// write_file_atomic, and the output folder is made and cleared only where this is true.
void set_writes_output(bool writes);
[[nodiscard]] bool writes_output();

// Writes `bytes` to `path` atomically; throws RunError on failure. Does nothing where
// writes_output() is false.
void write_file_atomic(const std::filesystem::path &path, std::string_view bytes);

// The same for a file written in pieces: `produce` passes each piece, in order, to the sink it
// is given, so a large file need not be held in memory whole.
using ByteSink = std::function<void(std::string_view)>;
void write_file_atomic(const std::filesystem::path &path,
                       const std::function<void(const ByteSink &)> &produce);

// The same, written by this process whatever writes_output() says: a file that is this
// rank's own (its piece of a distributed frame), which no other rank could write.
void write_own_file_atomic(const std::filesystem::path &path,
                           const std::function<void(const ByteSink &)> &produce);

} // namespace ehm::io
