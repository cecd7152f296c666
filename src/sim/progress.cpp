#include "ehm/sim/progress.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <unistd.h>

namespace ehm {

bool Progress::terminal_wanted(bool quiet) {
    if (quiet || !isatty(STDERR_FILENO))
        return false;
    const char *ci = std::getenv("CI");
    return !(ci && std::strcmp(ci, "true") == 0);
}

Progress::Progress(bool enabled)
    : enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
    finish();
}

void Progress::update(long step, double time_s, double fraction, double throughput) {
    if (!enabled_)
        return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(200))
        return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = fraction > 1e-9 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    fmt::print(
        stderr,
        "\r  step {:>9}  t = {:<10.4g} s  {:5.1f} %  ETA {:>7.1f} s  {:8.3g} particle-steps/s ",
        step, time_s, 100.0 * fraction, eta, throughput);
    std::fflush(stderr);
    drawn_ = true;
}

void Progress::finish() {
    if (enabled_ && drawn_)
        fmt::print(stderr, "\n");
    drawn_ = false;
}

} // namespace ehm
