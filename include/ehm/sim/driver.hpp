#pragma once
// The top of the program: one switch on the dimension, then everything is template <Dim>.
#include "ehm/config/scenario.hpp"
#include "ehm/parallel/communicator.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace ehm {

struct RunOptions {
    std::filesystem::path out; // output folder
    bool quiet = false;
    int threads = 0;     // 0 = OpenMP default
    bool force = false;  // overwrite an output folder that holds another run
    bool resume = false; // continue the run in `out` from its latest checkpoint
    // The ranks of the run (mpirun); one rank by default. A distributed run is an explicit
    // seepage run so far (docs/developer.md, "Distributed runs").
    Communicator comm;
};

// Builds the model, checks the steps, then (and only then) creates the output folder and
// runs. Returns summary.json's content. Throws InputError (exit 2) or RunError (exit 1).
nlohmann::json run_scenario(const Scenario &sc, const RunOptions &options);

// `ehmsph check`: counts, stable steps and memory estimate, as printable text; with ranks > 1
// also the decomposition of the reference lattice into that many parts
// (parallel/decomposition.hpp): particles, halo, links and links cut per rank.
std::string check_scenario(const Scenario &sc, int ranks = 1);

} // namespace ehm
