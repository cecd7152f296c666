#include "ehm/sim/driver.hpp"

#include "ehm/parallel/decomposition.hpp"
#include "ehm/parallel/halo.hpp"
#include "ehm/sim/frame_writer.hpp"
#include "ehm/sim/line_output.hpp"
#include "ehm/sim/run_assembly.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/sim/seepage_stage.hpp"
#include "ehm/sim/solid_run.hpp"
#include "ehm/time/stepper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <omp.h>

namespace ehm {
namespace {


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

// A seepage run: the sample, its stages (the seepage, line samples, frames), the schedule of
// output times and the stepper.
template <int Dim> struct SeepageRun final : RunAssembly {
    std::unique_ptr<SeepageSample<Dim>> model;
    std::unique_ptr<SeepageStepper<Dim>> stepping;
    std::unique_ptr<SeepageStage<Dim>> seepage;
    std::unique_ptr<LineOutput<Dim>> lines;
    std::unique_ptr<FrameWriter<Dim>> frames;
    std::unique_ptr<Distribution> distribution; // a distributed run's

    [[nodiscard]] ParticleValues positions(bool /*reference*/) const override {
        return row_positions<Dim>(rows, [&](Index i) { return model->particles.position[i]; });
    }
    [[nodiscard]] LinkPairs links() const override {
        return row_links(rows, model->particles.owned, model->links);
    }
};

} // namespace

template <int Dim>
std::unique_ptr<RunAssembly> assemble_seepage_run(const Scenario &sc, const RunOptions &opt) {
    const auto t0 = std::chrono::steady_clock::now();
    auto run = std::make_unique<SeepageRun<Dim>>();
    auto &r = *run;
    r.model = build_seepage_sample<Dim>(sc);
    auto &model = *r.model;
    // Refuses an unstable dt before anything is written.
    r.stepping = std::make_unique<SeepageStepper<Dim>>(sc, model);
    if (opt.comm.distributed()) {
        // The same decomposition on every rank (decomposition.hpp), after the seepage's
        // stable step, which every rank computes whole (the solid's is shared: solid_run.cpp).
        r.distribution = distribute_by_links(opt.comm, model.particles, model.links);
        r.stepping->distribute(*r.distribution);
    }
    for (const auto &w : model.warnings)
        if (!opt.quiet)
            fmt::print(stderr, "warning: {}\n", w);
    const auto resume_from = open_output_folder(opt, sc, "seepage");
    make_run_folders(opt.out, sc, {"fields", "images", "lines"});
    for (Index i = 0; i < model.particles.owned; ++i)
        r.rows.push_back(i);

    const bool steady = sc.seepage.integration == Integration::Steady;
    r.seepage = std::make_unique<SeepageStage<Dim>>(sc, model, *r.stepping);
    r.lines = std::make_unique<LineOutput<Dim>>(sc, model.particles, r.store, opt.out);
    r.frames = std::make_unique<FrameWriter<Dim>>(
        FrameWriterOptions{opt.out, sc.output.fields, sc.output.images, false, steady}, r.store,
        model.lattice, model.particles,
        [&model] { return std::span<const Vec<Dim>>(model.particles.position); });
    if (r.distribution)
        r.frames->distribute(*r.distribution);
    r.seepage->add_maps(*r.frames);
    r.schedule = std::make_unique<TimeStops>(output_times(sc), sc.end_time, sc.steps,
                                             sc.output.every_steps, steady);
    r.stepper = std::make_unique<Stepper>(
        stepper_options(sc, opt, "seepage", model.particles.owned, t0), *r.schedule, r.store);
    r.stepper->add(*r.seepage);
    r.stepper->add(*r.lines);
    r.stepper->add(*r.frames);
    r.stepper->begin(resume_from);
    return run;
}

template std::unique_ptr<RunAssembly> assemble_seepage_run<2>(const Scenario &, const RunOptions &);
template std::unique_ptr<RunAssembly> assemble_seepage_run<3>(const Scenario &, const RunOptions &);

namespace {

template <int Dim> std::string check_seepage(const Scenario &sc, int ranks) {
    auto model = build_seepage_sample<Dim>(sc);
    SeepageStepper<Dim> run(sc, *model);
    const double mib =
        memory_bytes(sc, double(model->particles.size()), double(model->links.size())) /
        (1 << 20);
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
    if (ranks > 1)
        out += decomposition_report(model->particles, model->links, ranks);
    return out;
}

} // namespace

nlohmann::json run_scenario(const Scenario &sc, const RunOptions &opt) {
    InterruptWatch watch; // from the start: a steady solve is done while the run is built
    Simulation run(sc, opt);
    return run.run_to_end(&watch);
}

std::string check_scenario(const Scenario &sc, int ranks) {
    try {
        check_memory(sc, memory_estimate(sc));
        if (sc.has_material)
            return sc.dimension == 3 ? check_solid<3>(sc, ranks) : check_solid<2>(sc, ranks);
        return sc.dimension == 3 ? check_seepage<3>(sc, ranks) : check_seepage<2>(sc, ranks);
    } catch (const InputError &e) {
        throw locate_override_error(e, sc.source, sc.overrides);
    }
}

} // namespace ehm
