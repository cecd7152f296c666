#pragma once
// When a run steps, stops and writes: the clock of the stepper. Two kinds:
//   - FixedSteps: a mechanical (solid or coupled) run, steps of one length dt, frames at
//     given steps or every N steps, history rows every few steps (about 2000 in a run);
//   - TimeStops: a seepage run, whose steps (explicit, implicit with growth) are shortened to
//     land on the output times; frames and history rows at those times or every N steps;
//     `steady` solves once.
#include "ehm/core/field_store.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace ehm {

struct StepDue {
    bool history = false;
    bool frame = false;
    bool last = false;
};

class Schedule {
public:
    virtual ~Schedule() = default;
    // Skips the output stops a resumed run has passed.
    virtual void resume(long steps_done, double time) = 0;
    [[nodiscard]] virtual bool finished(long steps_done, double time) const = 0;
    // Fixed-step runs: the step's length; 0 when the stepping stage decides it.
    [[nodiscard]] virtual double dt() const = 0;
    // The next time the step must not pass.
    [[nodiscard]] virtual double limit(double time) const = 0;
    // After a step: which outputs are due (advances the stops).
    virtual StepDue after_step(long steps_done, double time) = 0;
    [[nodiscard]] virtual double fraction(long steps_done, double time) const = 0;
    // History rows kept in memory and written every two seconds (many rows) or each at once.
    [[nodiscard]] virtual bool throttled_history() const = 0;
    [[nodiscard]] virtual bool steady() const { return false; }
    virtual void register_fields(FieldStore & /*store*/) {}
};

class FixedSteps final : public Schedule {
public:
    // `output_steps` sorted; `every` 0 = none.
    FixedSteps(double dt, long steps, std::vector<long> output_steps, long every);
    void resume(long steps_done, double time) override;
    [[nodiscard]] bool finished(long steps_done, double) const override {
        return steps_done >= steps_;
    }
    [[nodiscard]] double dt() const override { return dt_; }
    [[nodiscard]] double limit(double time) const override { return time + dt_; }
    StepDue after_step(long steps_done, double time) override;
    [[nodiscard]] double fraction(long steps_done, double) const override {
        return double(steps_done) / double(steps_);
    }
    [[nodiscard]] bool throttled_history() const override { return true; }
    // The history sampling is kept in checkpoints, so an extended run keeps one sampling.
    void register_fields(FieldStore &store) override {
        store.keep_value("history_every", history_every_);
    }
    [[nodiscard]] long steps() const { return steps_; }

private:
    double dt_;
    long steps_;
    std::vector<long> output_steps_;
    long every_;
    long history_every_;
    std::size_t next_ = 0;
};

class TimeStops final : public Schedule {
public:
    // `stops` sorted, ending with `end` when given; `max_steps` or `end` ends the run.
    TimeStops(std::vector<double> stops, std::optional<double> end, std::optional<long> max_steps,
              std::optional<long> every_steps, bool steady);
    void resume(long steps_done, double time) override;
    [[nodiscard]] bool finished(long steps_done, double time) const override;
    [[nodiscard]] double dt() const override { return 0.0; }
    [[nodiscard]] double limit(double time) const override;
    StepDue after_step(long steps_done, double time) override;
    [[nodiscard]] double fraction(long steps_done, double time) const override;
    [[nodiscard]] bool throttled_history() const override { return false; }
    [[nodiscard]] bool steady() const override { return steady_; }

private:
    std::vector<double> stops_;
    double end_;
    std::optional<long> max_steps_, every_steps_;
    bool steady_;
    std::size_t next_ = 0;
};

// The first step at or after time t, for steps of dt.
long step_for(double dt, double t);

} // namespace ehm
