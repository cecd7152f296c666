#include "ehm/sim/driver.hpp"

#include "ehm/sim/output_writer.hpp"
#include "ehm/sim/progress.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/sim/solid_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <omp.h>

namespace ehm {
namespace {

const char *scheme_name(SeepageScheme s) {
    return s == SeepageScheme::Paper ? "paper" : "brookshaw";
}
const char *integration_name(Integration i) {
    return i == Integration::Explicit   ? "explicit"
           : i == Integration::Implicit ? "implicit"
                                        : "steady";
}

// Times at which the run stops to write output, ending with end_time.
std::vector<double> output_times(const Scenario &sc) {
    std::vector<double> t = sc.output.times;
    if (sc.output.every_time && sc.end_time)
        for (double s = *sc.output.every_time; s < *sc.end_time * (1 - 1e-12);
             s += *sc.output.every_time)
            t.push_back(s);
    if (sc.end_time)
        t.push_back(*sc.end_time);
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end(),
                        [](double a, double b) { return std::abs(a - b) <= 1e-12 * b; }),
            t.end());
    return t;
}

template <int Dim> nlohmann::json run_dim(const Scenario &sc, const RunOptions &opt) {
    auto model = build_model<Dim>(sc);
    SeepageRun<Dim> run(sc, *model); // refuses an unstable dt before anything is written
    for (const auto &w : model->warnings)
        if (!opt.quiet)
            fmt::print(stderr, "warning: {}\n", w);

    const auto resume_from = open_output_folder(opt, sc, "seepage");
    OutputWriter<Dim> writer(sc, *model, opt.out);
    writer.start();
    const CheckpointFiles checkpoints(opt.out, sc.output.checkpoint_every,
                                      sc.output.checkpoint_keep);
    // Everything the next step depends on, and everything written so far.
    auto save_checkpoint = [&](const std::string &name) {
        io::CheckpointWriter w;
        w.add_text("kind", "seepage");
        w.add_text("scenario", resolved_text(sc));
        run.save(w);
        writer.save(w);
        if (name.empty())
            checkpoints.write(w, run.steps());
        else
            checkpoints.write_named(w, name);
    };
    long first_step = 0;
    if (resume_from) {
        run.restore(*resume_from);
        writer.restore(*resume_from);
        first_step = run.steps();
        if (!opt.quiet)
            fmt::print(stderr, "resuming at step {} (t = {:.6g} s)\n", run.steps(), run.time());
    } else {
        writer.frame(run);
    }
    // Run-time guard: finite heads no larger than 1000 times the largest given head (a
    // diverging explicit step grows without bound). A failure writes the frame and a checkpoint
    // of the state for diagnosis, then stops with exit 1.
    double head_scale = 1.0;
    for (double h : model->initial_head)
        head_scale = std::max(head_scale, std::abs(h));
    auto guard = [&] {
        const auto head = run.head();
        for (Index i = 0; i < model->particles.owned; ++i) {
            const double h = head[i];
            if (std::isfinite(h) && std::abs(h) <= 1e3 * head_scale)
                continue;
            writer.frame(run);
            const auto name = fmt::format("failed_step_{:012d}.ckpt", run.steps());
            save_checkpoint(name);
            throw RunError(fmt::format(
                "seepage diverged at step {} (t = {:.6g} s): particle {}: head {} m (the largest "
                "given is {:.4g} m); its frame is the last in fields.pvd, its state "
                "checkpoints/{}",
                run.steps(), run.time(), i, h, head_scale, name));
        }
    };

    const Index n = model->particles.owned;
    InterruptWatch watch;
    Progress progress(Progress::terminal_wanted(opt.quiet));
    const auto start = std::chrono::steady_clock::now();
    double loop_seconds = 0.0, output_seconds = 0.0; // throughput excludes writing output
    // summary.json; also written by an interrupted run (loop_seconds is then the time so far).
    auto summary_json = [&](const std::string &status) {
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (status != "completed")
            loop_seconds = wall - output_seconds;

        nlohmann::json s;
        s["status"] = status;
        s["version"] = EHM_VERSION;
        s["scenario"] = sc.name;
        s["dimension"] = Dim;
        s["particles"] = n;
        s["ghost_particles"] = model->particles.ghosts();
        s["links"] = model->links.size();
        s["reservoir_particles"] = model->reservoirs;
        s["cut_links"] = std::count(model->links.factor.begin(), model->links.factor.end(), 0.0);
        s["steps"] = run.steps();
        s["simulated_time_s"] = run.time();
        s["wall_seconds"] = wall;
        s["time_loop_seconds"] = loop_seconds;
        s["particle_steps_per_second"] =
            loop_seconds > 0 ? double(n) * (run.steps() - first_step) / loop_seconds : 0.0;
        if (first_step > 0)
            s["resumed_from_step"] = first_step;
        s["threads"] = omp_get_max_threads();
        s["seepage"] = {{"scheme", scheme_name(sc.seepage.scheme)},
                        {"integration", integration_name(sc.seepage.integration)},
                        {"dt_s", run.planned_dt()},
                        {"smallest_dt_s", run.smallest_dt()},
                        {"largest_dt_s", run.largest_dt()},
                        {"explicit_stable_dt_s", run.stable_dt()},
                        {"linear_iterations", run.linear_iterations()}};
        s["stored_water_m3"] = run.stored_water();
        s["output_frames"] = writer.frames();
        if (std::find(sc.output.fields.begin(), sc.output.fields.end(), "osmotic_force") !=
            sc.output.fields.end()) {
            s["osmotic_force_peak_N_per_m3"] = writer.osmotic_peak();
            s["osmotic_force_max_N_per_m3"] = writer.osmotic_max();
            const auto &at = writer.osmotic_max_at();
            s["osmotic_force_max_at_m"] = std::vector<double>(at.data(), at.data() + Dim);
        }
        return s;
    };
    if (sc.seepage.integration == Integration::Steady) {
        run.solve_steady();
        guard();
        loop_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        writer.frame(run);
    } else {
        const auto stops = output_times(sc);
        std::size_t next = 0;
        while (next < stops.size() && stops[next] <= run.time() * (1 + 1e-12) && run.time() > 0)
            ++next;
        const double end = sc.end_time.value_or(std::numeric_limits<double>::infinity());
        while (true) {
            if (sc.steps && run.steps() >= *sc.steps)
                break;
            if (!sc.steps && run.time() >= end)
                break;
            const double limit = next < stops.size() ? stops[next] : end;
            run.step(limit);
            bool write = false;
            if (next < stops.size() && run.time() >= stops[next])
                write = true, ++next;
            if (sc.output.every_steps && run.steps() % *sc.output.every_steps == 0)
                write = true;
            const bool last = sc.steps ? run.steps() >= *sc.steps : run.time() >= end;
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double fraction =
                sc.steps ? double(run.steps()) / double(*sc.steps) : run.time() / end;
            progress.update(run.steps(), run.time(), fraction,
                            elapsed > 0 ? double(n) * (run.steps() - first_step) / elapsed : 0.0);
            if (write || last) {
                guard();
                const auto before = std::chrono::steady_clock::now();
                writer.frame(run);
                output_seconds +=
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - before)
                        .count();
            }
            const bool checkpointing = sc.output.checkpoint_every > 0;
            const bool due = checkpoints.due(run.steps()) || (checkpointing && last);
            if (due) { // only of a state that passed the guard
                guard();
                save_checkpoint("");
            }
            if (const int sig = watch.signal()) {
                if (!due) {
                    guard();
                    save_checkpoint("");
                }
                progress.finish();
                writer.finish(summary_json("interrupted"));
                throw Interrupted(sig,
                                  fmt::format("interrupted by signal {} at step {}; continue with "
                                              "--resume {}",
                                              sig, run.steps(), opt.out.string()));
            }
            if (last)
                break;
        }
        progress.finish();
        loop_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
            output_seconds;
    }
    auto s = summary_json("completed");
    writer.finish(s);
    return s;
}

template <int Dim> std::string check_dim(const Scenario &sc) {
    auto model = build_model<Dim>(sc);
    SeepageRun<Dim> run(sc, *model);
    const double mib =
        double(model_bytes(*model, sc.seepage.integration != Integration::Explicit)) / (1 << 20);
    std::string out = fmt::format("scenario '{}' ({}D) is valid\n", sc.name, Dim);
    for (const auto &w : model->warnings)
        out += fmt::format("  warning: {}\n", w);
    out += fmt::format("  particles          {} owned, {} ghosts, {} reservoirs\n",
                       model->particles.owned, model->particles.ghosts(), model->reservoirs);
    out += fmt::format("  links              {} ({:.1f} per particle), {} cut by flaws\n",
                       model->links.size(), double(model->links.size()) / model->particles.owned,
                       std::count(model->links.factor.begin(), model->links.factor.end(), 0.0));
    const double k_max = *std::max_element(model->seepage->permeability().begin(),
                                           model->seepage->permeability().end());
    out += fmt::format("  seepage            scheme {}, integration {}\n",
                       scheme_name(sc.seepage.scheme), integration_name(sc.seepage.integration));
    out += fmt::format(
        "  stable explicit dt {:.4g} s  (= {:.3g} dx^2 S / kappa_max)\n", run.stable_dt(),
        run.stable_dt() * k_max / (sc.spacing * sc.spacing * sc.hydraulics.specific_storage));
    if (sc.seepage.integration != Integration::Steady)
        out += fmt::format("  step used          {:.4g} s\n", run.planned_dt());
    out += fmt::format("  memory estimate    {:.1f} MiB\n", mib);
    if (model->singular_corrections > 0)
        out += fmt::format(
            "  note               {} particles have too few links for a gradient correction\n",
            model->singular_corrections);
    return out;
}

} // namespace

nlohmann::json run_scenario(const Scenario &sc, const RunOptions &opt) {
    if (opt.threads > 0)
        omp_set_num_threads(opt.threads);
    try {
        check_memory(sc, memory_estimate(sc)); // before anything is allocated
        if (sc.has_material)
            return sc.dimension == 3 ? run_solid<3>(sc, opt) : run_solid<2>(sc, opt);
        return sc.dimension == 3 ? run_dim<3>(sc, opt) : run_dim<2>(sc, opt);
    } catch (const InputError &e) {
        throw locate_override_error(e, sc.source, sc.overrides);
    }
}

std::string check_scenario(const Scenario &sc) {
    try {
        check_memory(sc, memory_estimate(sc));
        if (sc.has_material)
            return sc.dimension == 3 ? check_solid<3>(sc) : check_solid<2>(sc);
        return sc.dimension == 3 ? check_dim<3>(sc) : check_dim<2>(sc);
    } catch (const InputError &e) {
        throw locate_override_error(e, sc.source, sc.overrides);
    }
}

} // namespace ehm
