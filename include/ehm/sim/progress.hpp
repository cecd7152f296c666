#pragma once
// One updating status line on a terminal: step, simulated time, percent, ETA, throughput.
// Silent when stderr is not a terminal, under CI=true, or with --quiet.
#include <chrono>

namespace ehm {

class Progress {
public:
    explicit Progress(bool enabled);
    ~Progress();
    // fraction in [0, 1]; throughput in particle-steps per second.
    void update(long step, double time_s, double fraction, double throughput);
    void finish();
    static bool terminal_wanted(bool quiet);

private:
    bool enabled_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_, last_;
};

} // namespace ehm
