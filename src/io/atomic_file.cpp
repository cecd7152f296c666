// Atomic file output: write a temporary file next to the target, make it durable, then rename.
// rename() within one folder is atomic on POSIX, so readers see either the old file or the
// complete new one, never a partial write from a killed or failing run.
#include "ehm/io/atomic_file.hpp"

#include "ehm/core/error.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <unistd.h>

namespace ehm::io {

namespace {

// Closes the FILE on scope exit and removes the temporary unless the rename succeeded, so
// every early throw cleans up after itself.
class TempFile {
public:
    explicit TempFile(std::filesystem::path path) : path_(std::move(path)) {}
    TempFile(const TempFile &) = delete;
    TempFile &operator=(const TempFile &) = delete;
    ~TempFile() {
        if (file_ != nullptr)
            std::fclose(file_);
        if (!committed_) {
            std::error_code ignored;
            std::filesystem::remove(path_, ignored);
        }
    }

    [[nodiscard]] const std::filesystem::path &path() const { return path_; }
    std::FILE *&file() { return file_; }
    void commit() { committed_ = true; }

private:
    std::filesystem::path path_;
    std::FILE *file_ = nullptr;
    bool committed_ = false;
};

[[noreturn]] void fail(const std::filesystem::path &path, const char *what,
                       const std::string &reason) {
    throw RunError(fmt::format("cannot write '{}': {} failed: {}", path.string(), what, reason));
}

[[noreturn]] void fail(const std::filesystem::path &path, const char *what, int err) {
    fail(path, what, std::string(std::strerror(err)));
}

} // namespace

namespace {
std::atomic<bool> g_writes_output{true};
} // namespace

void set_writes_output(bool writes) {
    g_writes_output = writes;
}
bool writes_output() {
    return g_writes_output;
}

void write_file_atomic(const std::filesystem::path &path, std::string_view bytes) {
    write_file_atomic(path, [bytes](const ByteSink &sink) { sink(bytes); });
}

void write_file_atomic(const std::filesystem::path &path,
                       const std::function<void(const ByteSink &)> &produce) {
    if (writes_output())
        write_own_file_atomic(path, produce);
}

void write_own_file_atomic(const std::filesystem::path &path,
                           const std::function<void(const ByteSink &)> &produce) {
    // The pid keeps two runs writing the same output folder from clobbering each other's
    // temporaries; the same folder keeps the final rename on one file system.
    std::filesystem::path tmp = path;
    tmp += ".tmp-" + std::to_string(static_cast<long long>(::getpid()));

    TempFile temp(tmp);
    temp.file() = std::fopen(tmp.c_str(), "wb");
    if (temp.file() == nullptr)
        fail(path, "open", errno);

    produce([&](std::string_view bytes) {
        if (!bytes.empty() &&
            std::fwrite(bytes.data(), 1, bytes.size(), temp.file()) != bytes.size())
            fail(path, "write", errno != 0 ? errno : EIO);
    });
    if (std::fflush(temp.file()) != 0)
        fail(path, "flush", errno);
    // fsync before rename: otherwise a crash after the rename could leave an empty file
    // under the final name on file systems that reorder metadata and data.
    if (::fsync(::fileno(temp.file())) != 0)
        fail(path, "fsync", errno);

    std::FILE *f = temp.file();
    temp.file() = nullptr;
    if (std::fclose(f) != 0)
        fail(path, "close", errno);

    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec)
        fail(path, "rename", ec.message());
    temp.commit();
}

} // namespace ehm::io
