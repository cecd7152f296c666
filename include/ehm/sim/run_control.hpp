#pragma once
// What every run loop shares to survive (docs/reliability.md): the output folder's safety
// check, the checkpoint schedule and files, the search for the latest valid checkpoint, the
// scenario comparison of --resume, SIGINT/SIGTERM handling and the memory check.
#include "ehm/config/scenario.hpp"
#include "ehm/io/checkpoint.hpp"
#include "ehm/io/checkpoint_pieces.hpp"
#include "ehm/parallel/communicator.hpp"

#include <csignal>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <signal.h> // sigaction (POSIX)
#include <span>
#include <string>
#include <vector>

namespace ehm {

struct RunOptions;

// The resolved scenario as the checkpoint and the output folder record it (SI, defaults in).
std::string resolved_text(const Scenario &sc);

// Keys whose values differ between two resolved scenarios: "key: A -> B", in key order.
std::vector<std::string> scenario_differences(const std::string &before, const std::string &now);

// Makes the output folder ready for a fresh run: creates it, or removes the run files of a
// finished run of the same scenario. A folder with a run of another scenario, an unfinished
// run with checkpoints (--resume continues it), or files that are not a run is refused
// (InputError naming the folder and the first differing key) unless `force`; even then only
// the files a run writes are removed. In a distributed run every rank checks the folder,
// then (after all have) rank 0 alone clears it.
void prepare_output_folder(const std::filesystem::path &out, const Scenario &sc, bool force,
                           const Communicator &comm = Communicator{});

// The newest checkpoint in out/checkpoints that reads back whole (a manifest with its
// pieces), as read; damaged ones are skipped and named in `skipped`. Throws InputError when
// there is none.
io::CheckpointReader latest_checkpoint(const std::filesystem::path &out,
                                       std::vector<std::string> *skipped);

// The scenario of the run in `out`, as loaded for it (overrides applied), from its latest
// checkpoint: resuming needs the folder alone. Throws InputError when there is no checkpoint,
// or one without the scenario's document (written before it was kept).
Scenario scenario_of_run(const std::filesystem::path &out);

// Checks that the scenario matches the checkpoint's: only [time] may differ (a run may be
// extended). Throws InputError listing what differs.
void check_resume_scenario(const io::CheckpointReader &ck, const Scenario &sc);

// The start of every run: with --resume, the latest valid checkpoint of the output folder
// (skipped damaged ones are warned about), checked against the scenario and the kind of run
// ("seepage", "solid"); otherwise the folder prepared for a fresh run (nullopt).
std::optional<io::CheckpointReader> open_output_folder(const RunOptions &opt, const Scenario &sc,
                                                       const std::string &kind);

// A fresh or resumed run's folders (InputError-free: a RunError when one cannot be made) and
// scenario.resolved.toml.
void make_run_folders(const std::filesystem::path &out, const Scenario &sc,
                      std::initializer_list<const char *> subfolders);

// Writes checkpoints/step_NNNNNNNNNNNN.ckpt and keeps the newest `keep`.
class CheckpointFiles {
public:
    CheckpointFiles(std::filesystem::path out, long every, long keep);
    [[nodiscard]] bool due(long step) const { return every_ > 0 && step % every_ == 0; }
    void write(const io::CheckpointWriter &writer, long step) const;
    // A distributed run's: every rank writes its piece of `whole`, then rank 0 the manifest
    // (io/checkpoint_pieces.hpp). Collective.
    void write_pieces(const io::CheckpointWriter &whole,
                      std::span<const io::DistributedSection> distributed, long step,
                      const Communicator &comm) const;
    // A checkpoint outside the schedule under its own name (failed_step_N.ckpt), never pruned
    // and never picked by --resume.
    void write_named(const io::CheckpointWriter &writer, const std::string &name) const;

private:
    // Keeps the newest `keep` checkpoints (with their pieces) and removes what a killed run
    // left half written before `step`.
    void prune(long step) const;

    std::filesystem::path dir_;
    long every_, keep_;
};

// SIGINT and SIGTERM set a flag (the handler does nothing else) while this object lives; the
// run loop polls it once per step. The flag is the process's only global state: a signal
// handler can reach nothing else.
class InterruptWatch {
public:
    InterruptWatch();
    ~InterruptWatch();
    InterruptWatch(const InterruptWatch &) = delete;
    InterruptWatch &operator=(const InterruptWatch &) = delete;
    [[nodiscard]] int signal() const; // 0 while none arrived

private:
    struct sigaction previous_int_ {}; // restored on destruction, flags and all
    struct sigaction previous_term_ {};
};

// Refuses (InputError at domain.spacing) a scenario whose memory estimate exceeds the
// machine's available memory. `bytes` is the estimate.
void check_memory(const Scenario &sc, double bytes);

// The bytes of a run with these counts of particles (ghosts included) and directed links: the
// per-particle and per-link arrays of the models the scenario uses. The one memory model of
// the program: the check before allocation and `ehmsph check` both use it.
double memory_bytes(const Scenario &sc, double particles, double links);

// Memory estimate before anything is allocated, from the lattice size: particles, links
// within the horizon, and the per-particle and per-link arrays of the models the scenario uses.
double memory_estimate(const Scenario &sc);

} // namespace ehm
