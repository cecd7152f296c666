#include "ehm/sim/solid_run.hpp"

#include "ehm/coupling/hydro_coupling.hpp"
#include "ehm/io/curve_plot.hpp"
#include "ehm/parallel/decomposition.hpp"
#include "ehm/parallel/halo.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/edge_tractions.hpp"
#include "ehm/sim/fracture_stage.hpp"
#include "ehm/sim/frame_writer.hpp"
#include "ehm/sim/probe_output.hpp"
#include "ehm/sim/run_assembly.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/sim/seepage_stage.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "ehm/sim/solid_stage.hpp"
#include "ehm/time/stepper.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace ehm {
namespace {

template <int Dim>
FixedSteps fixed_schedule(const Scenario &sc, double dt) {
    const long steps = sc.steps ? *sc.steps : step_for(dt, *sc.end_time);
    std::vector<long> output_steps;
    for (double t : sc.output.times)
        output_steps.push_back(step_for(dt, t));
    long every = sc.output.every_steps.value_or(0);
    if (sc.output.every_time)
        every = std::max<long>(1, static_cast<long>(std::llround(*sc.output.every_time / dt)));
    return {dt, steps, std::move(output_steps), every};
}

// The nominal stress-strain curve with the first crack initiation and the peak marked.
void plot_curve(const Scenario &sc, const std::filesystem::path &path,
                const std::vector<double> &strain, const std::vector<double> &stress,
                std::optional<double> first_crack_strain) {
    const auto curve = summarise_curve(strain, stress);
    io::CurvePlot plot;
    plot.title = fmt::format("{}: nominal stress-strain (red line: peak)", sc.name);
    plot.x_label = "nominal strain (%)";
    plot.y_label = "stress (MPa)";
    plot.x_scale = 100.0;
    plot.y_scale = 1e-6;
    plot.curves.push_back({strain, stress});
    plot.marks_x.push_back(curve.peak_strain);
    if (first_crack_strain) {
        plot.title = fmt::format("{}: nominal stress-strain (lines: first crack initiation, "
                                 "peak)",
                                 sc.name);
        plot.marks_x.push_back(*first_crack_strain);
    }
    io::write_curve_png(path, plot);
}

// A distributed run's parts (the same decomposition on every rank, decomposition.hpp,
// weighted by the links), or an input error for a seepage that cannot run distributed in
// this build.
template <int Dim>
std::unique_ptr<Distribution> solid_distribution(const Scenario &sc, const RunOptions &opt,
                                                 const SolidSetup<Dim> &s, bool coupled) {
    if (coupled)
        check_distributed_seepage(sc, opt.comm.size());
    return distribute_by_links(opt.comm, s.particles, s.links);
}

} // namespace

// A solid or coupled run: the setup, its stages in the order their hooks run within each
// phase (the skeleton, the edge tractions, the seepage join, fracture, then output), the
// schedule and the stepper.
template <int Dim> struct SolidRun final : RunAssembly {
    const Scenario &sc;
    std::filesystem::path out;
    std::unique_ptr<SolidSetup<Dim>> setup;
    std::unique_ptr<HydroCoupling<Dim>> coupling;
    std::unique_ptr<EdgeTractions<Dim>> tractions;
    std::unique_ptr<SolidStage<Dim>> solid;
    std::unique_ptr<TractionStage<Dim>> traction_stage;
    std::unique_ptr<FractureStage<Dim>> fracture;
    std::unique_ptr<ProbeOutput<Dim>> probes;
    std::unique_ptr<FrameWriter<Dim>> frames;
    std::unique_ptr<Distribution> distribution; // a distributed run's

    explicit SolidRun(const Scenario &s) : sc(s) {}

    nlohmann::json finish() override {
        auto j = stepper->finish();
        if (sc.output.images && solid->has_platens()) {
            std::optional<double> first;
            if (fracture)
                if (const auto f = fracture->cracks().first_initiation())
                    first = f->strain;
            plot_curve(sc, out / "images" / "stress_strain.png", solid->curve_strain(),
                       solid->curve_stress(), first);
        }
        return j;
    }
    [[nodiscard]] ParticleValues positions(bool reference) const override {
        if (reference)
            return row_positions<Dim>(rows, [&](Index i) { return setup->particles.position[i]; });
        return row_positions<Dim>(rows, [&](Index i) { return setup->solid->position()[i]; });
    }
    [[nodiscard]] LinkPairs links() const override {
        return row_links(rows, setup->particles.owned, setup->links);
    }
};

template <int Dim>
std::unique_ptr<RunAssembly> assemble_solid_run(const Scenario &sc, const RunOptions &opt) {
    const auto t0 = std::chrono::steady_clock::now();
    auto run = std::make_unique<SolidRun<Dim>>(sc);
    auto &r = *run;
    r.setup = build_solid<Dim>(sc);
    auto &s = *r.setup;
    if (auto w = paper_scheme_warning(sc); w && sc.coupled())
        s.warnings.push_back(*w);
    // A distributed run's parts first: each rank then evaluates its own particles in the
    // stable step's probe too.
    if (opt.comm.distributed()) {
        r.distribution = solid_distribution(sc, opt, s, sc.coupled());
        s.solid->distribute(*r.distribution);
    }
    const auto [dt, stable] = mechanical_step(sc, *s.solid);
    // Coupled: the seepage model of the same sample (refuses an unstable seepage step here,
    // before anything is written).
    if (sc.coupled())
        r.coupling = std::make_unique<HydroCoupling<Dim>>(sc, s, dt);
    r.tractions = std::make_unique<EdgeTractions<Dim>>(sc, s); // refuses an edge without rock
    const char *kind = r.coupling ? "coupled" : "solid";
    for (const auto &w : s.warnings)
        if (!opt.quiet)
            fmt::print(stderr, "warning: {}\n", w);
    // Output folder, only now that the input is known to be good; on --resume the checkpoint
    // is read (and the scenario compared with its) before anything is written.
    const auto resume_from = open_output_folder(opt, sc, kind);
    make_run_folders(opt.out, sc, {"fields", "images", "probes"});
    r.out = opt.out;
    for (Index i = 0; i < s.particles.owned; ++i)
        if (s.kind[i] == SolidKind::Rock)
            r.rows.push_back(i);

    r.solid = std::make_unique<SolidStage<Dim>>(sc, s, r.store, dt, stable);
    r.traction_stage = std::make_unique<TractionStage<Dim>>(*r.tractions, *s.solid);
    if (s.fracture)
        r.fracture = std::make_unique<FractureStage<Dim>>(sc, s, *r.solid, r.store, opt.out);
    if (r.distribution) {
        r.solid->distribute(*r.distribution);
        if (r.fracture)
            r.fracture->distribute(*r.distribution);
        if (r.coupling)
            r.coupling->distribute(*r.distribution);
    }
    r.probes = std::make_unique<ProbeOutput<Dim>>(sc, s.particles, r.store, opt.out,
                                                  r.coupling != nullptr);
    r.frames = std::make_unique<FrameWriter<Dim>>(
        FrameWriterOptions{opt.out, sc.output.fields, sc.output.images, true}, r.store, s.lattice,
        s.particles, [&s] { return std::span<const Vec<Dim>>(s.solid->position()); });
    if (r.distribution)
        r.frames->distribute(*r.distribution);
    r.solid->add_maps(*r.frames);
    if (r.coupling)
        r.coupling->add_maps(*r.frames);

    r.schedule = std::make_unique<FixedSteps>(fixed_schedule<Dim>(sc, dt));
    r.stepper = std::make_unique<Stepper>(stepper_options(sc, opt, kind, s.particles.owned, t0),
                                          *r.schedule, r.store);
    auto &stepper = *r.stepper;
    stepper.add(*r.solid);
    stepper.add(*r.traction_stage);
    if (r.coupling)
        stepper.add(*r.coupling);
    if (r.fracture)
        stepper.add(*r.fracture);
    stepper.add(*r.probes);
    stepper.add(*r.frames);
    stepper.begin(resume_from);
    return run;
}

template <int Dim> std::string check_solid(const Scenario &sc, int ranks) {
    auto setup = build_solid<Dim>(sc);
    if (auto w = paper_scheme_warning(sc); w && sc.coupled())
        setup->warnings.push_back(*w);
    const auto [dt, stable] = mechanical_step(sc, *setup->solid);
    const auto &law = setup->solid->parameters().law;
    const double cp = std::sqrt(law.p_wave_modulus() / sc.material.density);
    std::unique_ptr<HydroCoupling<Dim>> coupling; // refuses an unstable seepage step
    if (sc.coupled())
        coupling = std::make_unique<HydroCoupling<Dim>>(sc, *setup, dt);
    const EdgeTractions<Dim> tractions(sc, *setup);
    std::string out = fmt::format("scenario '{}' ({}D, {}) is valid\n", sc.name, Dim,
                                  coupling ? "coupled" : "solid");
    for (const auto &w : setup->warnings)
        out += fmt::format("  warning: {}\n", w);
    out += fmt::format("  particles          {} rock, {} platen\n", setup->rock_particles,
                       setup->particles.owned - setup->rock_particles);
    out += fmt::format("  links              {} ({:.1f} per particle), {} cut by flaws\n",
                       setup->links.size(), double(setup->links.size()) / setup->particles.owned,
                       std::count(setup->links.factor.begin(), setup->links.factor.end(), 0.0));
    out += fmt::format("  P-wave speed       {:.4g} m/s\n", cp);
    out += fmt::format("  stable step        {:.4g} s  (= {:.3g} dx / c_p)\n", stable,
                       stable * cp / sc.spacing);
    out += fmt::format("  step used          {:.4g} s\n", dt);
    if (const auto *fr = setup->fracture.get()) {
        const auto &m = sc.material;
        std::string criteria = sc.damage.tension ? "tension" : "";
        if (sc.damage.shear)
            criteria += criteria.empty() ? "shear" : " + shear";
        out += fmt::format("  fracture           {}, {} links breakable\n", criteria,
                           sc.damage.nearest ? "nearest-ring" : "all");
        const std::string spread = m.weibull_shape ? fmt::format(" (Weibull omega {}, seed {})",
                                                                 *m.weibull_shape, m.weibull_seed)
                                                   : " (homogeneous)";
        if (m.tensile_strength)
            out += fmt::format("  tensile strength   {:.4g} MPa mean{}\n",
                               *m.tensile_strength * 1e-6, spread);
        if (m.cohesion)
            out += fmt::format(
                "  cohesion           {:.4g} MPa mean, friction angle {:.4g} deg: intact uniaxial "
                "strength 2 c cos(phi) / (1 - sin(phi)) = {:.4g} MPa\n",
                *m.cohesion * 1e-6, m.friction_angle * 180.0 / M_PI,
                fr->criteria().compressive_strength(*m.cohesion) * 1e-6);
    }
    for (std::size_t k = 0; k < sc.tractions.size(); ++k) {
        const auto &t = sc.tractions[k];
        out += fmt::format("  traction           {:.4g} MPa on the {} edge ({} particles){}\n",
                           t.pressure * 1e-6, edge_name(t.edge), tractions.loaded_particles(k),
                           t.ramp > 0.0 ? fmt::format(", ramp {:.4g} s", t.ramp) : "");
    }
    if (coupling) {
        const auto &m = coupling->model();
        out += fmt::format("  seepage            {} particles, {} of them flaw water{}\n",
                           m.particles.owned, m.reservoirs,
                           sc.coupling.biot_source ? "; Biot source on" : "");
        if (coupling->run().is_implicit())
            out += fmt::format("  seepage step       {:.4g} s, implicit (stable explicit step "
                               "{:.4g} s at the initial permeability)\n",
                               coupling->seepage_dt(), coupling->run().stable_dt());
        else if (std::isfinite(coupling->seepage_dt()))
            out += fmt::format("  seepage step       {:.4g} s (stable {:.4g} s at the initial "
                               "permeability; shortened as cracks raise it)\n",
                               coupling->seepage_dt(), coupling->run().stable_dt());
        else
            out += "  seepage step       none: no permeability anywhere (the flaw water only "
                   "pushes)\n";
    }
    const double bytes = memory_bytes(sc, double(setup->particles.size()),
                                      double(setup->links.size()));
    out += fmt::format("  memory estimate    {:.1f} MiB\n", bytes / (1 << 20));
    if (ranks > 1) // the skeleton's links (a coupled run's seepage links are its neighbours too)
        out += decomposition_report(setup->particles, setup->links, ranks);
    return out;
}

template std::unique_ptr<RunAssembly> assemble_solid_run<2>(const Scenario &, const RunOptions &);
template std::unique_ptr<RunAssembly> assemble_solid_run<3>(const Scenario &, const RunOptions &);
template std::string check_solid<2>(const Scenario &, int);
template std::string check_solid<3>(const Scenario &, int);

} // namespace ehm
