// ehmsph: the command line. It parses arguments, loads the scenario and hands over to the
// library; exit codes: 0 success, 2 bad input, 1 a run that failed.
#include "ehm/config/scenario.hpp"
#include "ehm/config/schema.hpp"
#include "ehm/core/error.hpp"
#include "ehm/io/atomic_file.hpp"
#include "ehm/parallel/communicator.hpp"
#include "ehm/seepage/petsc_solver.hpp"
#include "ehm/sim/driver.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>

namespace {

// What the command line asked for; the subcommands' options write into it.
struct Arguments {
    std::string file;
    std::string out;
    std::vector<std::string> sets;
    int threads = 0;
    bool quiet = false;
    bool force = false;
    std::string resume;
    int ranks = 1;
};

void add_run_command(CLI::App &app, Arguments &args) {
    auto *run = app.add_subcommand("run", "Run a scenario and write its output folder");
    run->add_option("FILE", args.file, "Scenario file (TOML)")->required();
    run->add_option("--out", args.out, "Output folder (default: out/<scenario name>)");
    run->add_option("--set", args.sets, "Override a value: key.path=value (TOML, or a string)")
        ->take_all();
    run->add_option("--threads", args.threads, "OpenMP threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    run->add_flag("--quiet", args.quiet, "No progress line or warnings");
    run->add_flag("--force", args.force, "Overwrite an output folder that holds another run");
    run->add_option("--resume", args.resume,
                    "Continue the run in this output folder from its latest checkpoint")
        ->excludes("--out");
}

void add_check_command(CLI::App &app, Arguments &args) {
    auto *check =
        app.add_subcommand("check", "Validate a scenario and print counts, steps and memory");
    check->add_option("FILE", args.file, "Scenario file (TOML)")->required();
    check->add_option("--set", args.sets, "Override a value: key.path=value")->take_all();
    check
        ->add_option("--ranks", args.ranks,
                     "Also print the decomposition into this many MPI ranks (particles, halo, "
                     "links cut per rank)")
        ->check(CLI::Range(1, 1 << 20));
}

void add_schema_command(CLI::App &app) {
    app.add_subcommand("schema", "Print the reference of every scenario key (Markdown)");
}

ehm::RunOptions run_options(const Arguments &args, const ehm::Scenario &sc) {
    ehm::RunOptions opt;
    opt.out = !args.resume.empty() ? std::filesystem::path(args.resume)
              : args.out.empty()   ? std::filesystem::path("out") / sc.name
                                   : std::filesystem::path(args.out);
    opt.resume = !args.resume.empty();
    opt.force = args.force;
    opt.quiet = args.quiet;
    opt.threads = args.threads;
    opt.comm = ehm::Communicator::world();
    opt.quiet = opt.quiet || !opt.comm.root(); // one progress line, from rank 0
    return opt;
}

// The subcommand the parse chose; library errors propagate to the caller.
int run_subcommand(const CLI::App &app, const Arguments &args) {
    const bool root = ehm::Communicator::world().root();
    if (app.got_subcommand("schema")) {
        if (root)
            fmt::print("{}", ehm::schema_markdown());
        return 0;
    }
    const auto sc = ehm::load_scenario(args.file, args.sets);
    if (app.got_subcommand("check")) {
        const auto report = ehm::check_scenario(sc, args.ranks);
        if (root)
            fmt::print("{}", report);
        return 0;
    }
    const ehm::RunOptions opt = run_options(args, sc);
    const auto summary = ehm::run_scenario(sc, opt);
    if (!opt.quiet)
        fmt::print(
            "{}: {} particles, {} steps to t = {:.6g} s in {:.2f} s ({:.3g} particle-steps/s); "
            "output in {}\n",
            sc.name, summary["particles"].get<long>(), summary["steps"].get<long>(),
            summary["simulated_time_s"].get<double>(), summary["wall_seconds"].get<double>(),
            summary["particle_steps_per_second"].get<double>(), opt.out.string());
    return 0;
}

// Under mpirun every rank meets the same input error, failed guard or signal (they compute
// the same state): rank 0 reports it.
int report_input_error(const ehm::InputError &e) {
    if (ehm::Communicator::world().root())
        fmt::print(stderr, "error: {}\n", e.formatted());
    return 2;
}

} // namespace

int main(int argc, char **argv) {
    const ehm::MpiSession mpi(argc, argv);
    const ehm::PetscSession petsc; // ends PETSc, if a solve started it, before MPI ends
    const auto world = ehm::Communicator::world();
    ehm::io::set_writes_output(world.root()); // rank 0 writes a distributed run's files
    CLI::App app{
        "ehmsph: hydro-mechanical fracture of rock with total-Lagrangian SPH (EHM-TLF-SPH)"};
    app.set_version_flag("--version",
                         std::string("ehmsph ") + EHM_VERSION +
                             (ehm::built_with_mpi() && ehm::built_with_petsc() ? " (MPI, PETSc)"
                              : ehm::built_with_mpi()                          ? " (MPI)"
                                                                               : ""));
    app.require_subcommand(1);

    Arguments args;
    add_run_command(app, args);
    add_check_command(app, args);
    add_schema_command(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    try {
        return run_subcommand(app, args);
    } catch (const ehm::InputError &e) {
        return report_input_error(e);
    } catch (const ehm::Interrupted &e) {
        if (world.root())
            fmt::print(stderr, "{}\n", e.what());
        return 128 + e.signal();
    } catch (const ehm::RunError &e) {
        // A failed guard or checkpoint is every rank's, a failed write of the run's files
        // rank 0's alone (a rank whose checkpoint piece failed said why): end them all.
        if (world.root())
            fmt::print(stderr, "error: run failed: {}\n", e.what());
        if (world.distributed())
            ehm::MpiSession::abort(1);
        return 1;
    } catch (const std::exception &e) {
        // Not one of the errors every rank meets together: the other ranks may be waiting.
        fmt::print(stderr, "error: {}{}\n",
                   world.distributed() ? fmt::format("rank {}: ", world.rank()) : "", e.what());
        if (world.distributed())
            ehm::MpiSession::abort(1);
        return 1;
    }
}
