#pragma once
// Errors that reach the user. InputError carries the place in the scenario that is wrong,
// so the command line can print "error: FILE:LINE:COL: message" and exit 2.
#include <stdexcept>
#include <string>

namespace ehm {

struct SourcePlace {
    std::string file; // scenario path, or "--set key=value" for a command-line override
    int line = 0;     // 1-based; 0 when unknown
    int column = 0;

    [[nodiscard]] std::string str() const;
};

class InputError : public std::runtime_error {
public:
    InputError(SourcePlace place, const std::string &message)
        : std::runtime_error(message), place_(std::move(place)) {}
    [[nodiscard]] const SourcePlace &place() const { return place_; }
    // "FILE:LINE:COL: message"
    [[nodiscard]] std::string formatted() const { return place_.str() + ": " + what(); }

private:
    SourcePlace place_;
};

// A run that started but could not finish (diverged, disk full, solver failure): exit 1.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// SIGINT or SIGTERM arrived; the run wrote a checkpoint and an "interrupted" summary. The
// command line exits 128 + signal (130, 143).
class Interrupted : public std::runtime_error {
public:
    Interrupted(int signal, const std::string &message)
        : std::runtime_error(message), signal_(signal) {}
    [[nodiscard]] int signal() const { return signal_; }

private:
    int signal_;
};

inline std::string SourcePlace::str() const {
    if (line <= 0)
        return file;
    if (file.rfind("--set", 0) == 0)
        return file; // an override has no useful line
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

} // namespace ehm
