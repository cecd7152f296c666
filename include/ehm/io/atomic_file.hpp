#pragma once
// Every output file is written to "<name>.tmp-<pid>" in the same folder, flushed, and renamed
// over the final name, so a killed run never leaves a truncated file behind.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace ehm::io {

// Writes `bytes` to `path` atomically; throws RunError on failure.
void write_file_atomic(const std::filesystem::path &path, std::string_view bytes);

// The same for a file written in pieces: `produce` passes each piece, in order, to the sink it
// is given, so a large file need not be held in memory whole.
using ByteSink = std::function<void(std::string_view)>;
void write_file_atomic(const std::filesystem::path &path,
                       const std::function<void(const ByteSink &)> &produce);

} // namespace ehm::io
