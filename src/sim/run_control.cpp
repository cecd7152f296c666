#include "ehm/sim/run_control.hpp"

#include "ehm/core/error.hpp"
#include "ehm/io/atomic_file.hpp"
#include "ehm/io/checkpoint_pieces.hpp"
#include "ehm/sim/driver.hpp"
#include "ehm/sim/run_assembly.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>

namespace ehm {
namespace fs = std::filesystem;
namespace {

// Written only by the handler, read by the run loop: the one process-wide state (see header).
// A lock-free atomic, so that the handler may run on any thread.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int s) {
    g_signal = s;
}

// "a.b.c = value" for every leaf of a TOML table, in key order.
void flatten(const toml::table &t, const std::string &prefix,
             std::map<std::string, std::string> &out) {
    for (const auto &[key, node] : t) {
        const std::string path =
            prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
        if (const auto *sub = node.as_table()) {
            flatten(*sub, path, out);
            continue;
        }
        std::ostringstream s;
        node.visit([&](const auto &v) { s << v; });
        out[path] = s.str();
    }
}

std::map<std::string, std::string> flat(const std::string &text) {
    std::map<std::string, std::string> out;
    try {
        flatten(toml::parse(text), "", out);
    } catch (const toml::parse_error &) {
        out["(unreadable)"] = text.substr(0, 40);
    }
    return out;
}

std::string read_text(const fs::path &p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

std::string resolved_text(const Scenario &sc) {
    std::ostringstream s;
    s << "# Every value of " << sc.source << " after defaults and --set overrides, in SI units.\n"
      << sc.resolved << "\n";
    return s.str();
}

StepperOptions stepper_options(const Scenario &sc, const RunOptions &opt, std::string kind,
                               Index particles, std::chrono::steady_clock::time_point built_from) {
    StepperOptions o;
    o.out = opt.out;
    o.comm = opt.comm;
    o.kind = std::move(kind);
    o.scenario_text = resolved_text(sc);
    o.scenario_name = sc.name;
    o.dimension = sc.dimension;
    o.checkpoint_every = sc.output.checkpoint_every;
    o.checkpoint_keep = sc.output.checkpoint_keep;
    o.particles = particles;
    o.quiet = opt.quiet;
    o.scenario_document = sc.document;
    o.scenario_source = sc.source;
    o.setup_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - built_from).count();
    return o;
}

std::vector<std::string> scenario_differences(const std::string &before, const std::string &now) {
    const auto a = flat(before), b = flat(now);
    std::vector<std::string> out;
    for (const auto &[key, value] : a) {
        const auto it = b.find(key);
        if (it == b.end())
            out.push_back(fmt::format("{}: {} -> (not set)", key, value));
        else if (it->second != value)
            out.push_back(fmt::format("{}: {} -> {}", key, value, it->second));
    }
    for (const auto &[key, value] : b)
        if (!a.count(key))
            out.push_back(fmt::format("{}: (not set) -> {}", key, value));
    return out;
}

// What a run writes into its folder: with --force or a rerun only these are removed, so that a
// mistaken --out never deletes anything else.
constexpr const char *run_artefacts[] = {
    "checkpoints", "fields",      "images",     "probes",       "lines",
    "fields.pvd",  "history.csv", "cracks.csv", "summary.json", "scenario.resolved.toml"};

void prepare_output_folder(const fs::path &out, const Scenario &sc, bool force,
                           const Communicator &comm) {
    std::error_code ec;
    const SourcePlace where{"--out " + out.string(), 0, 0};
    if (fs::exists(out, ec) && !fs::is_directory(out, ec))
        throw InputError(where, "the output path exists and is not a folder");
    if (fs::exists(out, ec) && !fs::is_empty(out, ec) && !force) {
        const auto marker = out / "scenario.resolved.toml";
        if (!fs::exists(marker, ec))
            throw InputError(where, "the output folder exists and does not hold an ehmsph run; "
                                    "use --force to write the run into it (only the run's own "
                                    "files are replaced) or --out to choose another");
        const auto diff = scenario_differences(read_text(marker), resolved_text(sc));
        if (!diff.empty())
            throw InputError(
                where,
                fmt::format("the output folder holds a run of another scenario "
                            "({}{}); use --force to overwrite it, --out to "
                            "choose another folder, or --resume to continue it",
                            diff.front(),
                            diff.size() > 1 ? fmt::format(", and {} more", diff.size() - 1) : ""));
        // The same scenario: a rerun, unless the run there can still be continued.
        const auto summary = read_text(out / "summary.json");
        if (fs::exists(out / "checkpoints", ec) &&
            summary.find("\"status\": \"completed\"") == std::string::npos)
            throw InputError(where, "the output folder holds an unfinished run of this scenario "
                                    "with checkpoints; use --resume to continue it or --force "
                                    "to start again");
    }
    // A rerun of the same scenario (or --force) starts without the old run's files. The
    // other ranks of a distributed run check the folder the same way, before rank 0 changes
    // it, and leave the clearing to rank 0.
    comm.barrier();
    if (!io::writes_output())
        return;
    for (const char *name : run_artefacts) {
        fs::remove_all(out / name, ec);
        if (ec)
            throw RunError(fmt::format("cannot clear {}: {}", (out / name).string(), ec.message()));
    }
    fs::create_directories(out, ec);
    if (ec)
        throw RunError(fmt::format("cannot create {}: {}", out.string(), ec.message()));
}

io::CheckpointReader latest_checkpoint(const fs::path &out, std::vector<std::string> *skipped) {
    const auto dir = out / "checkpoints";
    std::vector<fs::path> files;
    std::error_code ec;
    if (fs::is_directory(dir, ec))
        for (const auto &e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".ckpt" &&
                e.path().filename().string().rfind("step_", 0) == 0)
                files.push_back(e.path());
    std::sort(files.rbegin(), files.rend()); // zero-padded step numbers: newest first
    for (const auto &f : files) {
        try {
            return io::CheckpointReader(f);
        } catch (const RunError &e) {
            if (skipped)
                skipped->push_back(e.what());
        }
    }
    throw InputError({"--resume " + out.string(), 0, 0},
                     files.empty() ? "no checkpoint in " + dir.string()
                                   : "no readable checkpoint in " + dir.string());
}

void check_resume_scenario(const io::CheckpointReader &ck, const Scenario &sc) {
    const auto diff = scenario_differences(ck.text("scenario"), resolved_text(sc));
    std::vector<std::string> refused;
    for (const auto &d : diff)
        if (d.rfind("time.", 0) != 0)
            refused.push_back(d);
    if (refused.empty())
        return;
    std::string list;
    for (const auto &d : refused)
        list += "\n    " + d;
    throw InputError(
        {sc.source, 0, 0},
        fmt::format("--resume: the scenario differs from the checkpoint's (only [time] "
                    "may change):{}",
                    list));
}

Scenario scenario_of_run(const fs::path &out) {
    const auto ck = latest_checkpoint(out, nullptr);
    if (!ck.has("scenario_document") || !ck.has("scenario_source"))
        throw InputError({out.string(), 0, 0},
                         "its checkpoint does not keep the scenario it was loaded from (an "
                         "older checkpoint): resume it with ehmsph run FILE --resume " +
                             out.string());
    return load_scenario_text(ck.text("scenario_document"), ck.text("scenario_source"), {});
}

std::optional<io::CheckpointReader> open_output_folder(const RunOptions &opt, const Scenario &sc,
                                                       const std::string &kind) {
    if (!opt.resume) {
        prepare_output_folder(opt.out, sc, opt.force, opt.comm);
        return std::nullopt;
    }
    std::vector<std::string> skipped;
    std::optional<io::CheckpointReader> ck(latest_checkpoint(opt.out, &skipped));
    for (const auto &w : skipped)
        if (!opt.quiet)
            fmt::print(stderr, "warning: skipped {}\n", w);
    check_resume_scenario(*ck, sc);
    if (ck->text("kind") != kind)
        throw InputError({"--resume " + opt.out.string(), 0, 0},
                         fmt::format("the checkpoint is from a {} run, this is a {} run",
                                     ck->text("kind"), kind));
    // Every rank has read the same checkpoint before rank 0 writes into the folder again.
    const long step = ck->value<long>("step");
    if (opt.comm.max(step) != -opt.comm.max(-step))
        throw RunError(fmt::format("--resume {}: the ranks read different checkpoints (is "
                                   "another run writing into the folder?)",
                                   opt.out.string()));
    return ck;
}

CheckpointFiles::CheckpointFiles(fs::path out, long every, long keep)
    : dir_(std::move(out) / "checkpoints"), every_(every), keep_(std::max(1L, keep)) {}

namespace {

// The step of a checkpoint's name (step_NNNNNNNNNNNN.ckpt or .pieces), or -1.
long step_of(const fs::path &p) {
    const auto name = p.filename().string();
    if (name.rfind("step_", 0) != 0 || (p.extension() != ".ckpt" && p.extension() != ".pieces"))
        return -1;
    try {
        return std::stol(name.substr(5, p.stem().string().size() - 5));
    } catch (const std::exception &) {
        return -1;
    }
}

} // namespace

void CheckpointFiles::write(const io::CheckpointWriter &writer, long step) const {
    if (!io::writes_output())
        return;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    const auto path = dir_ / fmt::format("step_{:012d}.ckpt", step);
    writer.write(path);
    fs::remove_all(io::pieces_folder(path), ec); // a killed distributed run's, of this step
    prune(step);
}

void CheckpointFiles::write_pieces(const io::CheckpointWriter &whole,
                                   std::span<const io::DistributedSection> distributed, long step,
                                   const Communicator &comm) const {
    const auto manifest = dir_ / fmt::format("step_{:012d}.ckpt", step);
    std::error_code ec;
    fs::create_directories(io::pieces_folder(manifest), ec); // every rank: any may be first
    // A piece that cannot be written (a full disk) is one rank's failure: it says why, and
    // every rank learns it from the gather below and stops, so none waits for the others.
    double mine = -1.0; // the piece's CRC-32 (exact in a double), or -1: not written
    try {
        mine = io::checkpoint_piece(whole, distributed, comm.rank())
                   .write(io::piece_path(manifest, comm.rank()), true);
    } catch (const RunError &e) {
        fmt::print(stderr, "error: rank {}: {}\n", comm.rank(), e.what());
    }
    // Every piece is in place before the manifest names it.
    const auto all = comm.allgatherv(std::span<const double>(&mine, 1));
    std::vector<std::uint32_t> crcs;
    for (std::size_t r = 0; r < all.size(); ++r) {
        if (all[r] < 0)
            throw RunError(fmt::format("rank {} could not write its checkpoint piece {}", r,
                                       io::piece_path(manifest, static_cast<int>(r)).string()));
        crcs.push_back(static_cast<std::uint32_t>(all[r]));
    }
    if (!io::writes_output())
        return;
    io::checkpoint_manifest(whole, distributed, crcs).write(manifest);
    // Pieces of more ranks that a killed run left in this step's folder.
    for (const auto &e : fs::directory_iterator(io::pieces_folder(manifest), ec)) {
        const auto name = e.path().filename().string();
        int r = -1;
        if (std::sscanf(name.c_str(), "rank_%d.ckpt", &r) == 1 && r >= comm.size())
            fs::remove(e.path(), ec);
    }
    prune(step);
}

void CheckpointFiles::prune(long step) const {
    std::error_code ec;
    std::vector<fs::path> manifests;
    for (const auto &e : fs::directory_iterator(dir_, ec))
        if (e.path().extension() == ".ckpt" && step_of(e.path()) >= 0)
            manifests.push_back(e.path());
    std::sort(manifests.rbegin(), manifests.rend()); // zero-padded: newest first
    for (std::size_t k = static_cast<std::size_t>(keep_); k < manifests.size(); ++k) {
        fs::remove(manifests[k], ec); // the manifest first: its pieces are then unused
        fs::remove_all(io::pieces_folder(manifests[k]), ec);
    }
    // What a killed run left half done: pieces of an earlier step without a manifest (other
    // ranks may already be writing a later step's), and temporaries of writes.
    for (const auto &e : fs::directory_iterator(dir_, ec)) {
        const auto &p = e.path();
        if (p.extension() == ".pieces" && step_of(p) >= 0 && step_of(p) < step &&
            !fs::exists(fs::path(p).replace_extension(".ckpt"), ec))
            fs::remove_all(p, ec);
        else if (p.filename().string().find(".tmp-") != std::string::npos)
            fs::remove(p, ec);
    }
}

void CheckpointFiles::write_named(const io::CheckpointWriter &writer,
                                  const std::string &name) const {
    if (!io::writes_output())
        return;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    writer.write(dir_ / name);
}

InterruptWatch::InterruptWatch() {
    g_signal = 0;
    // sigaction, not signal(): the embedding program's handlers (Python's) come back with
    // their own flags, and ours has no SA_RESTART, so a blocking call sees the signal.
    struct sigaction ours {};
    ours.sa_handler = on_signal;
    sigemptyset(&ours.sa_mask);
    ours.sa_flags = 0;
    sigaction(SIGINT, &ours, &previous_int_);
    sigaction(SIGTERM, &ours, &previous_term_);
}

InterruptWatch::~InterruptWatch() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
}

int InterruptWatch::signal() const {
    return g_signal.load();
}

double memory_bytes(const Scenario &sc, double particles, double links) {
    // Per link of each link list: partner and reverse (32-bit) and f_ij (a byte); the seepage's
    // kernel value when coupled, the implicit operator's entries; the solid's contact slot.
    // Per particle: state and tensors; the seepage's gradient row shift and component-wise
    // Darcy velocity, the solid's row shift and flag. The rows themselves (the seepage's
    // corrected gradients, the solid's gradients and hourglass weights) are stored once per
    // distinct row and left out: 13,692 vectors for 28 M links at 1M particles; a fracture
    // run adds a row per particle whose links broke. Checked against max RSS (bench/README.md
    // "Memory"): estimated 479 bytes per particle where 429 were measured (2D explicit
    // seepage, paper scheme); 906 / 1,011 MiB where 866 / 976 (2D solid of 985,600 particles,
    // bonded and contact platens), 2,841 MiB where 2,956 (3D solid, 1.08M particles).
    const double vec = 8.0 * sc.dimension;
    const double csr = 4 + 4 + 1;
    double per_link = 0.0;
    double per_particle = 200;
    if (sc.has_hydraulics) {
        per_link += csr + (sc.coupled() ? 8 : 0);
        per_particle += 8 + vec;
        if (sc.seepage.integration != Integration::Explicit)
            per_link += (sc.seepage.scheme == SeepageScheme::Paper ? 4.0 : 1.0) * 2 * 12;
    }
    if (sc.has_material) {
        per_link += csr + (sc.damage.enabled || sc.platens.contact ? 4 : 0);
        // + the row shift and flag, the link pass's runs (P, J F^-T, F, x, v, X and a flag
        // component by component), and the work of the loads with the step's power.
        per_particle += 8 * 8.0 * sc.dimension * sc.dimension + 6 * vec + 9 +
                        3 * 8.0 * sc.dimension * sc.dimension + 3 * vec + 8 + 16;
    }
    if (sc.coupled()) // the seepage model's per-particle arrays
        per_particle += 200;
    return particles * per_particle + links * per_link;
}

double memory_estimate(const Scenario &sc) {
    double particles = 1.0, cross = 1.0;
    const int up = sc.dimension - 1;
    for (int d = 0; d < sc.dimension; ++d) {
        const double n = std::floor((sc.box_hi[d] - sc.box_lo[d]) / sc.spacing + 1e-9);
        particles *= n;
        if (d != up)
            cross *= n;
    }
    particles += (double(sc.platens.top.has_value()) + double(sc.platens.bottom.has_value())) *
                 std::ceil(sc.horizon) * cross;
    const double h = sc.horizon;
    const double links = sc.dimension == 2 ? M_PI * h * h : 4.0 / 3.0 * M_PI * h * h * h;
    return memory_bytes(sc, particles, particles * links);
}

void check_memory(const Scenario &sc, double bytes) {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:")
            break;
    if (key != "MemAvailable:" || kib <= 0)
        return; // not Linux, or unreadable: no check
    const double available = kib * 1024.0;
    if (bytes > available)
        throw InputError(sc.spacing_place,
                         fmt::format("key 'domain.spacing': the run needs about {:.3g} GiB, more "
                                     "than the {:.3g} GiB of memory available; use a coarser "
                                     "spacing or a smaller domain",
                                     bytes / (1u << 30), available / (1u << 30)));
}

void make_run_folders(const std::filesystem::path &out, const Scenario &sc,
                      std::initializer_list<const char *> subfolders) {
    if (!io::writes_output())
        return;
    std::error_code ec;
    for (const char *sub : subfolders) {
        std::filesystem::create_directories(out / sub, ec);
        if (ec)
            throw RunError(
                fmt::format("cannot create {}: {}", (out / sub).string(), ec.message()));
    }
    io::write_file_atomic(out / "scenario.resolved.toml", resolved_text(sc));
}

} // namespace ehm
