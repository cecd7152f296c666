#include "ehm/time/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehm {

long step_for(double dt, double t) {
    return static_cast<long>(std::ceil(t / dt - 1e-9));
}

FixedSteps::FixedSteps(double dt, long steps, std::vector<long> output_steps, long every)
    : dt_(dt), steps_(steps), output_steps_(std::move(output_steps)), every_(every),
      history_every_(std::max<long>(1, steps / 2000)) {}

void FixedSteps::resume(long steps_done, double) {
    while (next_ < output_steps_.size() && output_steps_[next_] < steps_done + 1)
        ++next_;
}

StepDue FixedSteps::after_step(long step, double) {
    // One output time per step: two times within one step are written at consecutive steps.
    const bool at_time = next_ < output_steps_.size() && step >= output_steps_[next_];
    if (at_time)
        ++next_;
    StepDue due;
    due.last = step == steps_;
    due.frame = at_time || (every_ > 0 && step % every_ == 0) || due.last;
    due.history = step % history_every_ == 0 || due.frame;
    return due;
}

TimeStops::TimeStops(std::vector<double> stops, std::optional<double> end,
                     std::optional<long> max_steps, std::optional<long> every_steps, bool steady)
    : stops_(std::move(stops)), end_(end.value_or(std::numeric_limits<double>::infinity())),
      max_steps_(max_steps), every_steps_(every_steps), steady_(steady) {}

void TimeStops::resume(long, double time) {
    while (next_ < stops_.size() && stops_[next_] <= time * (1 + 1e-12) && time > 0)
        ++next_;
}

bool TimeStops::finished(long steps_done, double time) const {
    return max_steps_ ? steps_done >= *max_steps_ : time >= end_;
}

double TimeStops::limit(double) const {
    return next_ < stops_.size() ? stops_[next_] : end_;
}

StepDue TimeStops::after_step(long steps_done, double time) {
    StepDue due;
    if (next_ < stops_.size() && time >= stops_[next_])
        due.frame = true, ++next_;
    if (every_steps_ && steps_done % *every_steps_ == 0)
        due.frame = true;
    due.last = finished(steps_done, time);
    due.frame = due.frame || due.last;
    due.history = due.frame;
    return due;
}

double TimeStops::fraction(long steps_done, double time) const {
    return max_steps_ ? double(steps_done) / double(*max_steps_) : time / end_;
}

} // namespace ehm
