#pragma once
// The run loop, written once for every kind of run (as LAMMPS' Verlet::run or CabanaPD's
// Solver): it knows no physics. It owns the schedule, the field store and history.csv,
// calls the stages' phases in the order of the paper's Fig 13, guards the state before every
// output and checkpoint, writes checkpoints from the store, answers SIGINT/SIGTERM with a
// checkpoint and an "interrupted" summary, draws the progress line and assembles
// summary.json from its own counters and the stages' parts (docs/developer.md).
#include "ehm/core/field_store.hpp"
#include "ehm/io/checkpoint.hpp"
#include "ehm/parallel/communicator.hpp"
#include "ehm/sim/progress.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/time/history_log.hpp"
#include "ehm/time/schedule.hpp"
#include "ehm/time/stage.hpp"

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ehm {

struct StepperOptions {
    std::filesystem::path out;
    std::string kind;          // "seepage", "solid", "coupled": checked on --resume
    std::string scenario_text; // the resolved scenario, kept in every checkpoint
    std::string scenario_name;
    int dimension = 2;
    long checkpoint_every = 0, checkpoint_keep = 2;
    Index particles = 0; // for the throughput
    bool quiet = false;
    std::string scenario_document; // the scenario as loaded (Scenario::document)
    std::string scenario_source;   // its file
    // Wall time spent building the run before its loop (links, models, stable steps, the
    // output folder; on --resume reading the checkpoint), for summary.json's setup_seconds.
    double setup_seconds = 0.0;
    // The ranks of a distributed run: they agree on signals, and the slowest one's loop time
    // gives the throughput; only rank 0 writes (io::writes_output).
    Communicator comm;
};

class Stepper {
public:
    Stepper(StepperOptions options, Schedule &schedule, FieldStore &store);

    // Stages in the order their hooks run within each phase; the frame writer last.
    void add(Stage &stage) { stages_.push_back(&stage); }
    // Runs to the schedule's end, fresh or from a checkpoint; returns summary.json's content
    // (also written). Throws RunError (a guard failed) or Interrupted. The same as begin(),
    // step() until finished(), then finish(): the command line and the Python module take
    // the same steps.
    nlohmann::json run(const std::optional<io::CheckpointReader> &resume_from);

    // Registers the stages' fields, then restores the checkpoint or starts the stages and
    // writes the initial state (a steady solve is done here, whole).
    void begin(const std::optional<io::CheckpointReader> &resume_from);
    // One step with its history row, frame and due checkpoint. When `watch` saw SIGINT or
    // SIGTERM: a checkpoint (unless one was just written), an "interrupted" summary.json,
    // then Interrupted is thrown.
    void step(const InterruptWatch *watch = nullptr);
    [[nodiscard]] bool finished() const;
    // The stages' last hooks and summary.json ("completed"); returns its content.
    nlohmann::json finish();
    // A checkpoint of the current state now (guarded first), whatever the schedule says.
    void checkpoint();
    // SIGINT or SIGTERM arrived between steps: a checkpoint (unless one was just written), an
    // "interrupted" summary.json, then Interrupted is thrown.
    [[noreturn]] void interrupt(int signal, bool checkpoint_written);
    // summary.json's content as it would read now, with this status.
    [[nodiscard]] nlohmann::json summary(const std::string &status) const;

    [[nodiscard]] HistoryLog &history() { return history_; }
    [[nodiscard]] long steps() const { return step_; }
    [[nodiscard]] double time() const { return time_; }

private:
    void advance();
    void output(const StepDue &due, bool guarded = true);
    void guard();
    void collect();
    void save_checkpoint(const std::string &name);
    [[nodiscard]] double seconds_since(std::chrono::steady_clock::time_point t) const;

    StepperOptions options_;
    Schedule &schedule_;
    FieldStore &store_;
    CheckpointFiles checkpoints_;
    HistoryLog history_;
    std::vector<Stage *> stages_;
    long step_ = 0;      // steps done
    double time_ = 0.0;  // simulated time
    long first_ = 0;     // steps done when this process started
    bool steady_solved_ = false; // the frames from now on are a steady solve's result
    long collected_ = -1;        // the step whose state every rank last received whole
    std::optional<Progress> progress_;
    std::chrono::steady_clock::time_point start_;
    double output_seconds_ = 0.0;
};

} // namespace ehm
