#pragma once
// One run of a scenario as an object: built, then stepped. The command line runs it to the
// end (run_scenario); the Python module steps it, reads its fields between steps and
// checkpoints it. Both take the same steps through the same Stepper, so their output folders
// are the same.
#include "ehm/config/scenario.hpp"
#include "ehm/sim/driver.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ehm {

class InterruptWatch;
struct RunAssembly;

// Per-particle values: one row per output particle (rock particles in solid runs, every
// owned particle in seepage runs), `components` values per row, SI units named by `name`.
struct ParticleValues {
    std::string name;
    int components = 1;
    std::vector<double> values; // row-major: rows x components
};

// The links between output particles: rows of ParticleValues, the interaction factor f_ij
// (1 intact, 0 cut or broken; paper Eq 27), each pair once (first < second).
struct LinkPairs {
    std::vector<std::int64_t> first, second;
    std::vector<double> factor;
};

class Simulation {
public:
    // Builds the model and checks the steps; then (only then) opens the output folder: a
    // fresh one, or with options.resume the latest checkpoint in it. Throws InputError.
    Simulation(const Scenario &sc, const RunOptions &options);
    ~Simulation();
    Simulation(const Simulation &) = delete;
    Simulation &operator=(const Simulation &) = delete;

    // Takes up to n steps, fewer where the schedule ends (then the run is finished and
    // summary.json written); returns the steps taken. `watch`: see Stepper::step.
    long step(long n, const InterruptWatch *watch = nullptr);
    // Steps to the schedule's end and returns summary.json's content.
    nlohmann::json run_to_end(const InterruptWatch *watch = nullptr);

    [[nodiscard]] bool finished() const;
    [[nodiscard]] long steps() const;
    [[nodiscard]] double time() const;
    [[nodiscard]] int dimension() const { return dimension_; }
    [[nodiscard]] const std::filesystem::path &out() const { return out_; }
    // summary.json's content: the written one once finished, else as it would read now
    // (status "running").
    [[nodiscard]] nlohmann::json summary() const;
    // A checkpoint of the current state in out/checkpoints, whatever the scenario asks.
    void checkpoint();
    // A signal the caller's watch saw after the last step it took: an unfinished run is
    // checkpointed and marked "interrupted" (as between steps); either way Interrupted.
    [[noreturn]] void interrupted(int signal);
    // Makes this run's thread count the process's OpenMP setting (it is process-wide, and
    // another Simulation may have changed it); every stepping call does this first.
    void use_threads() const;

    // The frame field of this output key ("pressure", "stress") or array name ("stress_Pa"),
    // computed from the current state. Throws std::invalid_argument naming the known fields.
    [[nodiscard]] ParticleValues field(std::string_view name);
    [[nodiscard]] std::vector<std::string> field_names() const;
    [[nodiscard]] ParticleValues positions() const;           // current, x y z (m)
    [[nodiscard]] ParticleValues reference_positions() const; // as built, x y z (m)
    [[nodiscard]] LinkPairs links() const;
    // history.csv as written so far (the rows in memory, header first).
    [[nodiscard]] std::string history_text() const;

private:
    std::unique_ptr<const Scenario> scenario_; // a copy: the stages refer to it
    std::unique_ptr<RunAssembly> run_;
    std::optional<nlohmann::json> completed_;
    std::filesystem::path out_;
    int dimension_ = 2;
    int threads_ = 1;
};

} // namespace ehm
