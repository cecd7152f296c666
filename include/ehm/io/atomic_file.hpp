#pragma once
// Every output file is written to "<name>.tmp-<pid>" in the same folder, flushed, and renamed
// over the final name, so a killed run never leaves a truncated file behind.
#include <filesystem>
#include <string>
#include <string_view>

namespace ehm::io {

// Writes `bytes` to `path` atomically; throws RunError on failure.
void write_file_atomic(const std::filesystem::path &path, std::string_view bytes);

} // namespace ehm::io
