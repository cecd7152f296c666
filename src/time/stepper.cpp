#include "ehm/time/stepper.hpp"

#include "ehm/core/error.hpp"
#include "ehm/io/atomic_file.hpp"
#include "ehm/sim/progress.hpp"
#include "ehm/sim/run_control.hpp"

#include <cmath>
#include <fmt/format.h>
#include <omp.h>

namespace ehm {

Stepper::Stepper(StepperOptions options, Schedule &schedule, FieldStore &store)
    : options_(std::move(options)), schedule_(schedule), store_(store),
      checkpoints_(options_.out, options_.checkpoint_every, options_.checkpoint_keep) {}

double Stepper::seconds_since(std::chrono::steady_clock::time_point t) const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void Stepper::advance() {
    StepWindow w;
    w.step = step_ + 1;
    w.dt = schedule_.dt();
    w.start = time_;
    w.limit = schedule_.limit(time_);
    if (w.dt > 0.0) { // times as multiples of the step, never accumulated
        w.start = (w.step - 1) * w.dt;
        w.end = w.limit = w.step * w.dt;
        w.middle = (w.step - 0.5) * w.dt;
    }
    // One step, in the order of the paper's Fig 13 (docs/model.md, "Coupled step"):
    //  1. the loads of the step: the platens' ramp and the edge tractions at its middle;
    //  2. the seepage up to the step's end, then the pore water's push on the skeleton;
    //  3. the skeleton's first kick, drift and force evaluation;
    //  4. with the Biot source, the seepage read at the new positions, between the kicks;
    //  5. the second kick;
    //  6. the links that break under the new stresses (Eqs 25-27), and every stage that keeps
    //     per-link state follows the new factors (gradients, tractions, permeability, logs).
    for (auto *s : stages_)
        s->begin_step(w);
    for (auto *s : stages_)
        s->seepage(w);
    for (auto *s : stages_)
        s->drift(w);
    for (auto *s : stages_)
        s->midstep(w);
    for (auto *s : stages_)
        s->kick(w);
    LinkBreaks breaks;
    for (auto *s : stages_)
        s->fracture(w, breaks);
    if (!breaks.touched.empty())
        for (auto *s : stages_)
            s->links_changed(w, breaks);
    if (!std::isfinite(w.end))
        throw RunError(fmt::format("stepper: no stage ended step {}", w.step));
    step_ = w.step;
    time_ = w.end;
}

void Stepper::collect() {
    if (!options_.comm.distributed() || collected_ == step_)
        return;
    for (auto *s : stages_)
        s->collect();
    collected_ = step_;
}

void Stepper::guard() {
    collect();
    GuardFailure f;
    for (const auto *s : stages_) {
        s->guard(f);
        if (f.failed())
            break;
    }
    if (!f.failed())
        return;
    // The failed state, for diagnosis: its history row and its frame.
    for (auto *s : stages_)
        s->history(step_, time_);
    history_.row(step_, time_);
    store_.next_frame(steady_solved_);
    for (auto *s : stages_)
        s->frame(step_, time_);
    const auto name = fmt::format("failed_step_{:012d}.ckpt", step_);
    save_checkpoint(name);
    throw RunError(fmt::format("{} diverged at step {} (t = {:.6g} s): {}{}; its frame is "
                               "fields/frame_{:06d}.vtu, its state checkpoints/{}",
                               f.who, step_, time_,
                               f.particle >= 0 ? fmt::format("particle {}: ", f.particle)
                                               : std::string(),
                               f.what, step_, name));
}

void Stepper::output(const StepDue &due, bool guarded) {
    if (!due.history && !due.frame)
        return;
    const auto t0 = std::chrono::steady_clock::now();
    collect();
    if (guarded)
        guard();
    for (auto *s : stages_)
        s->history(step_, time_);
    history_.row(step_, time_);
    if (due.frame) {
        store_.next_frame(steady_solved_);
        for (auto *s : stages_)
            s->frame(step_, time_);
        for (auto *s : stages_)
            s->flush();
        history_.flush();
    }
    output_seconds_ += seconds_since(t0);
}

void Stepper::save_checkpoint(const std::string &name) {
    for (auto *s : stages_)
        s->flush(); // the files on disk agree with the checkpoint
    history_.flush();
    io::CheckpointWriter w;
    w.add_text("kind", options_.kind);
    w.add_text("scenario", options_.scenario_text);
    w.add_text("scenario_document", options_.scenario_document);
    w.add_text("scenario_source", options_.scenario_source);
    w.add_value<long>("step", step_);
    w.add_value<double>("clock_time", time_);
    store_.save(w);
    if (!name.empty()) // a failed state, for diagnosis: whole, from the gathered state
        checkpoints_.write_named(w, name);
    else if (options_.comm.distributed())
        checkpoints_.write_pieces(w, store_.distributed(), step_, options_.comm);
    else
        checkpoints_.write(w, step_);
}

nlohmann::json Stepper::summary(const std::string &status) const {
    const double wall = seconds_since(start_);
    const double loop = options_.comm.max(wall - output_seconds_); // the slowest rank's
    nlohmann::json j;
    j["status"] = status;
    j["version"] = EHM_VERSION;
    j["scenario"] = options_.scenario_name;
    j["dimension"] = options_.dimension;
    j["particles"] = options_.particles;
    j["steps"] = step_;
    j["simulated_time_s"] = time_;
    j["wall_seconds"] = wall;
    j["setup_seconds"] = options_.setup_seconds;
    j["time_loop_seconds"] = loop;
    j["particle_steps_per_second"] =
        loop > 0 ? double(options_.particles) * double(step_ - first_) / loop : 0.0;
    if (first_ > 0)
        j["resumed_from_step"] = first_;
    j["threads"] = omp_get_max_threads();
    j["ranks"] = options_.comm.size();
    for (const auto *s : stages_)
        s->summary(j);
    return j;
}

void Stepper::interrupt(int signal, bool checkpoint_written) {
    if (!checkpoint_written) {
        guard();
        save_checkpoint("");
    }
    io::write_file_atomic(options_.out / "summary.json", summary("interrupted").dump(2) + "\n");
    throw Interrupted(signal, fmt::format("interrupted by signal {} at step {}; continue with "
                                          "--resume {}",
                                          signal, step_, options_.out.string()));
}

void Stepper::begin(const std::optional<io::CheckpointReader> &resume_from) {
    store_.keep_text(
        "history.csv", [this] { return history_.text(); },
        [this](std::string text) { history_.restore(std::move(text)); });
    schedule_.register_fields(store_);
    Registry registry{store_, history_};
    for (auto *s : stages_)
        s->register_fields(registry);
    history_.open(options_.out / "history.csv", schedule_.throttled_history());
    start_ = std::chrono::steady_clock::now();
    if (resume_from) {
        store_.restore(*resume_from);
        step_ = first_ = resume_from->value<long>("step");
        time_ = resume_from->value<double>("clock_time");
        for (auto *s : stages_)
            s->restored();
        if (!options_.quiet)
            fmt::print(stderr, "resuming at step {} (t = {:.6g} s)\n", step_, time_);
    } else {
        for (auto *s : stages_)
            s->start();
        output({true, true, false}, false); // the initial state
    }
    schedule_.resume(step_, time_);
    progress_.emplace(Progress::terminal_wanted(options_.quiet));
    if (schedule_.steady()) { // one solve, written as a frame of step 0
        StepWindow w;
        w.steady = true;
        for (auto *s : stages_)
            s->seepage(w);
        steady_solved_ = true; // its frame has the initial state's step and time
        output({true, true, true});
    }
}

bool Stepper::finished() const {
    return schedule_.steady() || schedule_.finished(step_, time_);
}

void Stepper::step(const InterruptWatch *watch) {
    advance();
    const auto due = schedule_.after_step(step_, time_);
    output(due);
    const bool checkpointing = options_.checkpoint_every > 0;
    const bool checkpoint_due = checkpoints_.due(step_) || (checkpointing && due.last);
    if (checkpoint_due) { // only of a state that passed the guard
        guard();
        save_checkpoint("");
    }
    // Every rank stops at the same step: a signal seen by one is seen by all.
    if (const int sig = static_cast<int>(options_.comm.max(long{watch ? watch->signal() : 0}))) {
        progress_->finish();
        interrupt(sig, checkpoint_due);
    }
    const double elapsed = seconds_since(start_);
    progress_->update(step_, time_, schedule_.fraction(step_, time_),
                      elapsed > 0 ? double(options_.particles) * (step_ - first_) / elapsed
                                  : 0.0);
}

void Stepper::checkpoint() {
    guard();
    save_checkpoint("");
}

nlohmann::json Stepper::finish() {
    progress_->finish();
    for (auto *s : stages_)
        s->finish();
    auto j = summary("completed");
    io::write_file_atomic(options_.out / "summary.json", j.dump(2) + "\n");
    return j;
}

nlohmann::json Stepper::run(const std::optional<io::CheckpointReader> &resume_from) {
    begin(resume_from);
    InterruptWatch watch;
    while (!finished())
        step(&watch);
    return finish();
}

} // namespace ehm
