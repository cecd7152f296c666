#include "ehm/sim/solid_driver.hpp"

#include "ehm/io/curve_plot.hpp"
#include "ehm/io/png_writer.hpp"
#include "ehm/mechanics/kinematics.hpp"
#include "ehm/sim/crack_analysis.hpp"
#include "ehm/sim/edge_tractions.hpp"
#include "ehm/sim/frame_helpers.hpp"
#include "ehm/sim/hydro_coupling.hpp"
#include "ehm/sim/line_sampler.hpp"
#include "ehm/sim/output_writer.hpp"
#include "ehm/sim/progress.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/sim/solid_setup.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <omp.h>
#include <sstream>

namespace ehm {
namespace {

// The full 3 x 3 Cauchy stress: in 2D plane strain sigma_zz = lambda tr(e), plane stress 0.
template <int Dim>
Eigen::Matrix3d full_stress(const Mat<Dim> &sigma, const Mat<Dim> &f, const Scenario &sc,
                            const LinearElastic &law) {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    s.topLeftCorner<Dim, Dim>() = sigma;
    if (Dim == 2 && !sc.mechanics.plane_stress && f.determinant() > 0)
        s(2, 2) = law.lambda * almansi<Dim>(f).trace();
    return s;
}

double von_mises(const Eigen::Matrix3d &s) {
    const Eigen::Matrix3d dev = s - s.trace() / 3.0 * Eigen::Matrix3d::Identity();
    return std::sqrt(1.5 * dev.cwiseProduct(dev).sum());
}

template <int Dim> struct Gauges {
    std::vector<Index> top, bottom;
    double width = 1.0; // sample width (2D, per unit thickness) or cross-section area (3D)
    double separation0 = 0.0;
};

template <int Dim> double mean_up(const SolidSetup<Dim> &s, const std::vector<Index> &set) {
    double sum = 0.0;
    for (Index i : set)
        sum += s.solid->position()[i][SolidSetup<Dim>::up()];
    return set.empty() ? 0.0 : sum / static_cast<double>(set.size());
}

// The first step at or after time t.
long step_for(double dt, double t) {
    return static_cast<long>(std::ceil(t / dt - 1e-9));
}

} // namespace

// The step to use: mechanics.dt if given (refused above the stable step), else half of it.
template <int Dim>
std::pair<double, double> mechanical_step(const Scenario &sc, const SolidModel<Dim> &solid) {
    double stable = solid.stable_step();
    if (sc.coupled() && sc.coupling.biot_source) {
        // The Biot source makes the pore water a spring on the skeleton's volume change: the
        // undrained P-wave modulus M_d + alpha^2 rho_w g / S sets the wave speed.
        const double md = solid.parameters().law.p_wave_modulus();
        const double a = sc.hydraulics.biot;
        stable *= std::sqrt(md / (md + a * a * water_unit_weight / sc.hydraulics.specific_storage));
    }
    if (sc.mechanics.dt && *sc.mechanics.dt > stable)
        throw InputError(
            sc.mechanics.dt_place,
            fmt::format("key 'mechanics.dt': {:.4g} s is above the stable step {:.4g} s{}",
                        *sc.mechanics.dt, stable,
                        sc.coupled() && sc.coupling.biot_source
                            ? " (of the undrained skeleton: coupling.biot_source)"
                            : ""));
    return {sc.mechanics.dt.value_or(0.5 * stable), stable};
}

CurveSummary summarise_curve(const std::vector<double> &strain, const std::vector<double> &stress) {
    CurveSummary c;
    for (std::size_t k = 0; k < stress.size(); ++k)
        if (stress[k] > c.peak_stress)
            c.peak_stress = stress[k], c.peak_strain = strain[k];
    double n = 0, mx = 0, my = 0;
    for (std::size_t k = 0; k < stress.size(); ++k)
        if (stress[k] >= 0.1 * c.peak_stress && stress[k] <= 0.5 * c.peak_stress)
            ++n, mx += strain[k], my += stress[k];
    if (n < 2)
        return c;
    mx /= n, my /= n;
    double sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < stress.size(); ++k)
        if (stress[k] >= 0.1 * c.peak_stress && stress[k] <= 0.5 * c.peak_stress)
            sxy += (strain[k] - mx) * (stress[k] - my), sxx += (strain[k] - mx) * (strain[k] - mx);
    c.modulus = sxx > 0 ? sxy / sxx : 0.0;
    return c;
}

template <int Dim> nlohmann::json run_solid(const Scenario &sc, const RunOptions &opt) {
    constexpr int up = SolidSetup<Dim>::up();
    auto setup = build_solid<Dim>(sc);
    auto &s = *setup;
    auto &solid = *s.solid;
    const auto [dt, stable] = mechanical_step(sc, solid);
    // Coupled: the seepage model of the same sample (refuses an unstable seepage step here,
    // before anything is written).
    std::unique_ptr<HydroCoupling<Dim>> coupling;
    if (sc.coupled())
        coupling = std::make_unique<HydroCoupling<Dim>>(sc, s, dt);
    EdgeTractions<Dim> tractions(sc, s); // refuses an edge without rock
    const char *run_kind = coupling ? "coupled" : "solid";
    const long steps = sc.steps ? *sc.steps : step_for(dt, *sc.end_time);
    std::vector<long> output_steps;
    for (double t : sc.output.times)
        output_steps.push_back(step_for(dt, t));
    long every = sc.output.every_steps.value_or(0);
    if (sc.output.every_time)
        every = std::max<long>(1, static_cast<long>(std::llround(*sc.output.every_time / dt)));
    for (const auto &w : s.warnings)
        if (!opt.quiet)
            fmt::print(stderr, "warning: {}\n", w);

    // Output folder, only now that the input is known to be good; on --resume the checkpoint
    // is read (and the scenario compared with its) before anything is written.
    const auto resume_from = open_output_folder(opt, sc, run_kind);
    namespace fs = std::filesystem;
    std::error_code ec;
    for (const char *sub : {"fields", "images", "probes"}) {
        fs::create_directories(opt.out / sub, ec);
        if (ec)
            throw RunError(
                fmt::format("cannot create {}: {}", (opt.out / sub).string(), ec.message()));
    }
    io::write_file_atomic(opt.out / "scenario.resolved.toml", resolved_text(sc));
    const CheckpointFiles checkpoints(opt.out, sc.output.checkpoint_every,
                                      sc.output.checkpoint_keep);

    Gauges<Dim> g;
    for (Index i = 0; i < s.particles.owned; ++i) {
        if (s.kind[i] == SolidKind::TopPlaten)
            g.top.push_back(i);
        if (s.kind[i] == SolidKind::BottomPlaten)
            g.bottom.push_back(i);
    }
    g.width = 1.0;
    for (int d = 0; d < Dim; ++d)
        if (d != up)
            g.width *= s.sample.size()[d];
    g.separation0 = mean_up(s, g.top) - mean_up(s, g.bottom);
    const double height = s.sample.size()[up];

    std::string history_header =
        "step,time_s,strain,stress_Pa,kinetic_energy_J,strain_energy_J,external_work_J";
    for (const auto &name : tractions.column_names())
        history_header += "," + name;
    CsvLog history(opt.out / "history.csv", history_header);
    FrameList frames(opt.out / "fields.pvd");
    std::vector<LineSampler<Dim>> probes;
    std::vector<CsvLog> probe_logs;
    for (const auto &pr : sc.output.probes) {
        LineSpec at{pr.name, pr.at, pr.at, 1};
        probes.emplace_back(at, s.particles, sc.horizon * sc.spacing);
        // Total stress; a coupled run adds the pore pressure and the largest effective principal
        // stress (the criteria's), s1 + alpha p.
        probe_logs.emplace_back(
            opt.out / "probes" / (pr.name + ".csv"),
            std::string(Dim == 2 ? "time_s,sxx_Pa,syy_Pa,sxy_Pa,szz_Pa,s1_Pa,s2_Pa,s3_Pa"
                                 : "time_s,sxx_Pa,syy_Pa,szz_Pa,sxy_Pa,syz_Pa,sxz_Pa,s1_Pa,s2_Pa,"
                                   "s3_Pa") +
                (coupling ? ",pressure_Pa,s1_effective_Pa" : ""));
    }
    // Fracture: the crack log, per-particle break counts by mode, the tip analysis.
    auto *fracture = s.fracture.get();
    std::optional<CsvLog> crack_log;
    if (fracture)
        crack_log.emplace(opt.out / "cracks.csv",
                          Dim == 2 ? "step,time_s,x_m,y_m,mode,i,j,s_max_Pa,s_min_Pa"
                                   : "step,time_s,x_m,y_m,z_m,mode,i,j,s_max_Pa,s_min_Pa");
    std::vector<std::uint16_t> tension_breaks(s.particles.owned, 0),
        shear_breaks(s.particles.owned, 0);
    CrackAnalysis<Dim> cracks(flaw_tips(s.slots), sc.spacing, sc.damage.tip_radius,
                              sc.damage.initiation_links);
    double fracture_seconds = 0.0;
    std::vector<double> curve_strain, curve_stress;
    double external_work = 0.0;
    const auto &law = solid.parameters().law;
    const Index n = s.particles.owned;

    auto nominal = [&] {
        double top = 0.0, bottom = 0.0;
        for (Index i : g.top)
            top += s.particles.volume[i] * solid.force()[i][up];
        for (Index i : g.bottom)
            bottom += s.particles.volume[i] * solid.force()[i][up];
        // Compression positive, the mean of the platens' forces (one platen: its own).
        const double platens = double(!g.top.empty()) + double(!g.bottom.empty());
        const double stress = g.top.empty() ? 0.0 : (top - bottom) / (platens * g.width);
        const double strain =
            g.top.empty() ? 0.0
                          : (g.separation0 - (mean_up(s, g.top) - mean_up(s, g.bottom))) / height;
        return std::pair{strain, stress};
    };
    // 0 intact (D < 0.25), else 1 or 2: most of the particle's broken links broke in tension or
    // shear. The threshold keeps the maps to the cracks: a particle next to a straight crack has
    // D of about 0.5, one a horizon away from it a few per cent.
    auto crack_mode = [&](Index i) {
        if (tension_breaks[i] + shear_breaks[i] == 0 || s.damage[i] < 0.25)
            return 0.0;
        return tension_breaks[i] >= shear_breaks[i] ? 1.0 : 2.0;
    };
    auto write_frame = [&](long step) {
        const double time = step * dt;
        if (fracture)
            link_damage(s.particles, s.links, std::span<double>(s.damage), s.damage_length);
        // The skeleton's stress is the effective stress; the total stress of Eq 13 subtracts
        // alpha p (coupled runs).
        std::vector<double> pore(n, 0.0); // once per frame: the stress, fields and probes read it
        if (coupling)
            for (Index i = 0; i < n; ++i)
                pore[i] = coupling->pressure(i);
        std::vector<Eigen::Matrix3d> effective(n), sig(n);
        for (Index i = 0; i < n; ++i) {
            effective[i] = full_stress<Dim>(solid.cauchy()[i], solid.deformation()[i], sc, law);
            sig[i] = effective[i];
            if (coupling)
                sig[i] -= coupling->biot() * pore[i] * Eigen::Matrix3d::Identity();
        }
        std::vector<io::PointArray> arrays;
        auto vector_array = [&](const std::string &name, auto &&value) {
            io::PointArray a{name, 3, std::vector<double>(3 * n, 0.0)};
            for (Index i = 0; i < n; ++i) {
                const Vec<Dim> v = value(i);
                for (int d = 0; d < Dim; ++d)
                    a.values[3 * i + d] = v[d];
            }
            arrays.push_back(std::move(a));
        };
        auto tensor_array = [&](const std::string &name, auto &&value) {
            io::PointArray a{name, 9, std::vector<double>(9 * n, 0.0)};
            for (Index i = 0; i < n; ++i) {
                const Eigen::Matrix3d m = value(i);
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c)
                        a.values[9 * i + 3 * r + c] = m(r, c);
            }
            arrays.push_back(std::move(a));
        };
        auto scalar_array = [&](const std::string &name, auto &&value) {
            io::PointArray a{name, 1, std::vector<double>(n)};
            for (Index i = 0; i < n; ++i)
                a.values[i] = value(i);
            arrays.push_back(std::move(a));
        };
        // Once per frame: the VTU arrays and the maps both read them.
        std::vector<double> principal(n), mises(n);
        for (Index i = 0; i < n; ++i) {
            principal[i] =
                Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sig[i], Eigen::EigenvaluesOnly)
                    .eigenvalues()[2];
            mises[i] = von_mises(sig[i]);
        }
        auto max_principal = [&](Index i) { return principal[i]; };
        auto von_mises_at = [&](Index i) { return mises[i]; };
        for (const auto &f : sc.output.fields) {
            if (f == "displacement")
                vector_array("displacement_m", [&](Index i) {
                    return Vec<Dim>(solid.position()[i] - s.particles.position[i]);
                });
            if (f == "velocity")
                vector_array("velocity_m_per_s",
                             [&](Index i) { return Vec<Dim>(solid.velocity()[i]); });
            if (f == "stress")
                tensor_array("stress_Pa", [&](Index i) { return sig[i]; });
            if (f == "effective_stress")
                tensor_array("effective_stress_Pa", [&](Index i) { return effective[i]; });
            if (coupling && f == "pressure")
                scalar_array("pressure_Pa", [&](Index i) { return pore[i]; });
            if (coupling && f == "darcy_velocity")
                vector_array("darcy_velocity_m_per_s", [&](Index i) { return coupling->darcy(i); });
            if (coupling && f == "osmotic_force")
                vector_array("osmotic_force_N_per_m3",
                             [&](Index i) { return coupling->seepage_force(i); });
            if (coupling && f == "permeability")
                scalar_array("permeability_m_per_s",
                             [&](Index i) { return coupling->permeability(i); });
            if (f == "strain")
                tensor_array("almansi_strain", [&](Index i) {
                    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
                    if (solid.deformation()[i].determinant() > 0)
                        m.topLeftCorner<Dim, Dim>() = almansi<Dim>(solid.deformation()[i]);
                    return m;
                });
            if (f == "max_principal_stress")
                scalar_array("max_principal_stress_Pa", max_principal);
            if (f == "von_mises")
                scalar_array("von_mises_stress_Pa", von_mises_at);
            if (f == "damage")
                scalar_array("damage", [&](Index i) { return s.damage[i]; });
        }
        scalar_array("platen", [&](Index i) { return static_cast<double>(s.kind[i]); });
        if (fracture)
            scalar_array("crack_mode", [&](Index i) { return crack_mode(i); });
        const auto file = fmt::format("fields/frame_{:06d}.vtu", step);
        io::write_vtu(opt.out / file,
                      vtu_points<Dim>(std::span<const Vec<Dim>>(solid.position()), n), arrays);
        frames.add(time, file);
        if (sc.output.images) {
            auto draw = [&](const std::string &name, const std::string &title, double scale,
                            const std::function<double(Index)> &v) {
                write_field_image(opt.out / "images" / fmt::format("{}_{:06d}.png", name, step),
                                  s.lattice, s.particles,
                                  fmt::format("{}, step {}, t = {}", title, step, human_time(time)),
                                  scale, v);
            };
            for (const auto &f : sc.output.fields) {
                if (f == "max_principal_stress")
                    draw("max_principal_stress", "max principal stress (MPa)", 1e-6, max_principal);
                if (f == "von_mises")
                    draw("von_mises", "von Mises stress (MPa)", 1e-6, von_mises_at);
                if (f == "stress")
                    draw("stress_vertical", "vertical stress (MPa)", 1e-6,
                         [&](Index i) { return sig[i](up, up); });
                if (f == "displacement")
                    draw("displacement", "displacement (mm)", 1e3, [&](Index i) {
                        return (solid.position()[i] - s.particles.position[i]).norm();
                    });
                if (coupling && f == "pressure")
                    draw("pressure", "pore pressure (MPa)", 1e-6, [&](Index i) { return pore[i]; });
                if (coupling && f == "darcy_velocity") {
                    draw("darcy_speed", "Darcy speed (m/s)", 1.0,
                         [&](Index i) { return coupling->darcy(i).norm(); });
                    draw("darcy_vertical", "vertical Darcy velocity (m/s)", 1.0,
                         [&](Index i) { return coupling->darcy(i)[up]; });
                }
                if (coupling && f == "osmotic_force")
                    draw("osmotic_force", "osmotic force, magnitude (MN/m3)", 1e-6,
                         [&](Index i) { return coupling->seepage_force(i).norm(); });
            }
        }
        if (sc.output.images && fracture) {
            io::GridImage img;
            img.nx = s.lattice.count[0];
            img.ny = s.lattice.count[up];
            img.values.assign(static_cast<std::size_t>(img.nx) * img.ny, std::nan(""));
            img.title =
                fmt::format("broken links by mode, step {}, t = {}", step, human_time(time));
            img.categories = {{"intact", 236, 228, 204},
                              {"tension", 30, 90, 210},
                              {"shear", 210, 40, 40},
                              {"platen", 90, 90, 90}};
            const int slice = Dim == 3 ? s.lattice.count[1] / 2 : 0;
            for (Index i = 0; i < n; ++i) {
                const auto &c = s.particles.cell[i];
                if (Dim == 3 && c[1] != slice)
                    continue;
                img.values[static_cast<std::size_t>(c[up]) * img.nx + c[0]] =
                    s.kind[i] == SolidKind::Rock ? crack_mode(i) : 3.0;
            }
            io::write_png_map(opt.out / "images" / fmt::format("damage_{:06d}.png", step), img);
        }
        if (crack_log)
            crack_log->flush();
        history.flush();
        for (std::size_t k = 0; k < probes.size(); ++k) {
            Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) {
                    std::vector<double> comp(n);
                    for (Index i = 0; i < n; ++i)
                        comp[i] = sig[i](r, c);
                    m(r, c) = probes[k].sample(0, std::span<const double>(comp));
                }
            const auto ev =
                Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m, Eigen::EigenvaluesOnly)
                    .eigenvalues();
            std::string row =
                Dim == 2
                    ? fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", time,
                                  m(0, 0), m(1, 1), m(0, 1), m(2, 2), ev[2], ev[1], ev[0])
                    : fmt::format(
                          "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}",
                          time, m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(1, 2), m(0, 2), ev[2], ev[1],
                          ev[0]);
            if (coupling) {
                const double pk = probes[k].sample(0, std::span<const double>(pore));
                row += fmt::format(",{:.9g},{:.9g}", pk, ev[2] + coupling->biot() * pk);
            }
            probe_logs[k].append(row + "\n");
        }
    };
    auto log_history = [&](long step) {
        const auto [strain, stress] = nominal();
        curve_strain.push_back(strain);
        curve_stress.push_back(stress);
        std::string row =
            fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", step, step * dt, strain,
                        stress, solid.kinetic_energy(), solid.strain_energy(), external_work);
        for (std::size_t k = 0; k < sc.tractions.size(); ++k)
            row += fmt::format(",{:.9g}", tractions.displacement(k, solid));
        history.append_throttled(row + "\n");
    };

    // A curve of about 2000 points; kept from the checkpoint on --resume, so that an extended
    // run keeps one sampling.
    long history_every = std::max<long>(1, steps / 2000);
    std::vector<Index> everyone(static_cast<std::size_t>(n));
    std::iota(everyone.begin(), everyone.end(), Index{0});
    double kinetic0 = 0.0; // the guard's reference: the initial kinetic energy
    // Everything the next step depends on, and everything written so far (docs/reliability.md).
    auto save_checkpoint = [&](long step, const std::string &name) {
        history.flush(); // the files on disk agree with the checkpoint
        if (crack_log)
            crack_log->flush();
        io::CheckpointWriter w;
        w.add_text("kind", run_kind);
        w.add_text("scenario", resolved_text(sc));
        w.add_value<long>("step", step);
        w.add_value<long>("history_every", history_every);
        w.add_value<double>("external_work", external_work);
        w.add_value<double>("initial_kinetic_energy", kinetic0);
        w.add<double>("curve_strain", curve_strain);
        w.add<double>("curve_stress", curve_stress);
        w.add_vectors<Dim>("position", solid.position());
        w.add_vectors<Dim>("velocity", solid.velocity());
        w.add_vectors<Dim>("force", solid.force());
        w.add_matrices<Dim, Dim>("deformation", solid.deformation());
        w.add_matrices<Dim, Dim>("cauchy", solid.cauchy());
        w.add<double>("link_factor", s.links.factor);
        w.add<std::uint16_t>("tension_breaks", tension_breaks);
        w.add<std::uint16_t>("shear_breaks", shear_breaks);
        w.add<double>("crack_analysis", cracks.state());
        w.add_text("history.csv", history.text());
        w.add_text("cracks.csv", crack_log ? crack_log->text() : std::string());
        for (std::size_t k = 0; k < probe_logs.size(); ++k)
            w.add_text("probe." + sc.output.probes[k].name, probe_logs[k].text());
        w.add_text("frames", frames.text());
        if (coupling)
            coupling->save(w);
        if (name.empty())
            checkpoints.write(w, step);
        else
            checkpoints.write_named(w, name);
    };
    long first_step = 1;
    if (resume_from) {
        const auto &ck = *resume_from;
        const long at = ck.value<long>("step");
        history_every = ck.value<long>("history_every");
        external_work = ck.value<double>("external_work");
        kinetic0 = ck.value<double>("initial_kinetic_energy");
        curve_strain = ck.get<double>("curve_strain");
        curve_stress = ck.get<double>("curve_stress");
        ck.fill_vectors<Dim>("position", solid.position());
        ck.fill_vectors<Dim>("velocity", solid.velocity());
        ck.fill_vectors<Dim>("force", solid.force_for_restore());
        ck.fill<double>("link_factor", std::span<double>(s.links.factor));
        ck.fill<std::uint16_t>("tension_breaks", std::span<std::uint16_t>(tension_breaks));
        ck.fill<std::uint16_t>("shear_breaks", std::span<std::uint16_t>(shear_breaks));
        cracks.restore(ck.get<double>("crack_analysis"));
        solid.links_changed(everyone);
        tractions.links_changed(solid);
        // F and the stresses of the last evaluation, which the coupling reads before the first
        // step (Eq 20 without the Biot source; the detached count of the summary): after
        // breaks they belong to the gradients before them, so they are restored, not
        // evaluated again.
        ck.fill_matrices<Dim, Dim>("deformation", solid.deformation_for_restore());
        ck.fill_matrices<Dim, Dim>("cauchy", solid.cauchy_for_restore());
        history.restore(ck.text("history.csv"));
        if (crack_log)
            crack_log->restore(ck.text("cracks.csv"));
        for (std::size_t k = 0; k < probe_logs.size(); ++k)
            probe_logs[k].restore(ck.text("probe." + sc.output.probes[k].name));
        frames.restore(ck.text("frames"));
        if (coupling)
            coupling->restore(ck);
        first_step = at + 1;
        if (!opt.quiet)
            fmt::print(stderr, "resuming at step {} (t = {:.6g} s)\n", at, at * dt);
    } else {
        if (sc.platens.ramp > 0.0)
            solid.set_prescribed_scale(0.0);
        tractions.apply(0.0, solid);
        solid.evaluate_forces();
        kinetic0 = solid.kinetic_energy();
        log_history(0);
        write_frame(0);
    }
    // Run-time guards (docs/reliability.md): finite state, displacements below 10 sample
    // diagonals, kinetic energy below 1000 times the energy put in. A failure writes the frame
    // and a checkpoint of the state for diagnosis, then stops with exit 1.
    const double diagonal = s.sample.size().norm();
    auto guard = [&](long step) {
        std::string what;
        Index bad = -1;
        for (Index i = 0; i < n && bad < 0; ++i) {
            if (!solid.position()[i].allFinite())
                bad = i, what = "position is not finite";
            else if (!solid.velocity()[i].allFinite())
                bad = i, what = "velocity is not finite";
            else if ((solid.position()[i] - s.particles.position[i]).norm() > 10.0 * diagonal)
                bad = i, what = fmt::format("displacement exceeds 10 sample diagonals ({:.3g} m)",
                                            10.0 * diagonal);
        }
        const double kinetic = solid.kinetic_energy();
        const bool body = sc.body_force[0] != 0 || sc.body_force[1] != 0 || sc.body_force[2] != 0;
        if (bad < 0 && !body && kinetic > 1e3 * (std::abs(external_work) + kinetic0) + 1e-30)
            what = fmt::format("kinetic energy {:.3g} J exceeds 1000 times the work put in "
                               "({:.3g} J)",
                               kinetic, std::abs(external_work) + kinetic0);
        if (what.empty())
            return;
        write_frame(step);
        save_checkpoint(step, fmt::format("failed_step_{:012d}.ckpt", step));
        throw RunError(fmt::format("solid diverged at step {} (t = {:.6g} s): {}{}; its frame is "
                                   "fields/frame_{:06d}.vtu, its state "
                                   "checkpoints/failed_step_{:012d}.ckpt",
                                   step, step * dt,
                                   bad >= 0 ? fmt::format("particle {}: ", bad) : std::string(),
                                   what, step, step));
    };
    InterruptWatch watch;
    Progress progress(Progress::terminal_wanted(opt.quiet));
    const auto start = std::chrono::steady_clock::now();
    double output_seconds = 0.0;
    std::size_t next_time = 0;
    while (next_time < output_steps.size() && output_steps[next_time] < first_step)
        ++next_time;
    // summary.json; also written by an interrupted run.
    auto summary_json = [&](const std::string &status, long last_step) {
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double loop = wall - output_seconds;
        const double cp = std::sqrt(law.p_wave_modulus() / sc.material.density);

        nlohmann::json j;
        j["status"] = status;
        j["version"] = EHM_VERSION;
        j["scenario"] = sc.name;
        j["dimension"] = Dim;
        j["particles"] = n;
        j["rock_particles"] = s.rock_particles;
        j["platen_particles"] = n - s.rock_particles;
        j["links"] = s.links.size();
        j["cut_links"] = s.cut_links;
        j["steps"] = last_step;
        j["simulated_time_s"] = last_step * dt;
        j["wall_seconds"] = wall;
        j["time_loop_seconds"] = loop;
        j["particle_steps_per_second"] =
            loop > 0 ? double(n) * (last_step - first_step + 1) / loop : 0.0;
        if (first_step > 1)
            j["resumed_from_step"] = first_step - 1;
        j["threads"] = omp_get_max_threads();
        j["mechanics"] = {
            {"dt_s", dt},
            {"stable_dt_s", stable},
            {"stable_dt_in_dx_over_cp", stable * cp / sc.spacing},
            {"plane", Dim == 3 ? "3d" : (sc.mechanics.plane_stress ? "stress" : "strain")}};
        const auto curve = summarise_curve(curve_strain, curve_stress);
        j["peak_stress_Pa"] = curve.peak_stress;
        j["peak_strain"] = curve.peak_strain;
        j["elastic_modulus_Pa"] = curve.modulus;
        j["external_work_J"] = external_work;
        j["output_frames"] = frames.size();
        if (coupling) {
            const auto &run = coupling->run();
            j["pore_pressure_peak_Pa"] = coupling->pressure_peak();
            j["osmotic_force_peak_N_per_m3"] = coupling->seepage_force_peak();
            j["osmotic_force_max_N_per_m3"] = coupling->seepage_force_max();
            const auto &at = coupling->seepage_force_max_at();
            j["osmotic_force_max_at_m"] = std::vector<double>(at.data(), at.data() + Dim);
            j["coupling"] = {{"biot_coefficient", coupling->biot()},
                             {"osmotic_force_applied", sc.coupling.osmotic_force},
                             {"seepage_particles", coupling->model().particles.owned},
                             {"reservoir_particles", coupling->model().reservoirs},
                             {"near_flaw_particles", coupling->near_flaw_particles()},
                             {"seepage_steps", run.steps()},
                             {"seepage_time_s", run.time()},
                             {"seepage_dt_s", coupling->seepage_dt()},
                             {"smallest_seepage_dt_s", coupling->smallest_seepage_dt()},
                             {"stable_seepage_dt_s", run.stable_dt()},
                             {"integration", run.is_implicit() ? "implicit" : "explicit"},
                             {"linear_iterations", run.linear_iterations()},
                             {"seconds", coupling->seconds()}};
        }
        if (fracture) {
            Index free_particles = 0;
            for (Index i = 0; i < n; ++i) {
                bool intact = false;
                for (LinkIndex k = s.links.offset[i]; k < s.links.offset[i + 1] && !intact; ++k)
                    intact = s.links.factor[k] != 0.0;
                free_particles += !intact && s.kind[i] == SolidKind::Rock;
            }
            const auto &crit = fracture->criteria();
            nlohmann::json fr;
            fr["tension_breaks"] = cracks.tension_breaks();
            fr["shear_breaks"] = cracks.shear_breaks();
            fr["free_particles"] = free_particles;
            Index detached = 0; // no regular correction matrix left: F = 0, no stress
            for (Index i = 0; i < n; ++i)
                detached +=
                    s.kind[i] == SolidKind::Rock && !(solid.deformation()[i].determinant() > 0);
            fr["detached_particles"] = detached;
            fr["intact_tensile_strength_Pa"] = sc.material.tensile_strength.value_or(0.0);
            fr["intact_compressive_strength_Pa"] =
                crit.compressive_strength(sc.material.cohesion.value_or(0.0));
            fr["bookkeeping_seconds"] = fracture_seconds;
            if (const auto f = cracks.first_break())
                fr["first_break"] = {{"step", f->step},
                                     {"nominal_stress_Pa", f->stress},
                                     {"nominal_strain", f->strain}};
            fr["tips"] = cracks.tips_json();
            j["fracture"] = fr;
        }
        return j;
    };
    for (long step = first_step; step <= steps; ++step) {
        // External work: the platens' and, in a coupled run, the pore water's, by the
        // trapezoid of the loads the two kicks use (the first kick's is set by advance_to
        // below, or with the Biot source by the last step).
        double before = solid.external_power();
        if (sc.platens.ramp > 0.0) { // the velocity at the middle of the step
            const double t = (step - 0.5) * dt;
            solid.set_prescribed_scale(
                t >= sc.platens.ramp ? 1.0 : 0.5 * (1.0 - std::cos(M_PI * t / sc.platens.ramp)));
        }
        tractions.apply((step - 0.5) * dt, solid); // the pressure at the middle of the step
        // Fig 13: the seepage first, then the skeleton under the new pressures. With the Biot
        // source the pressure follows the skeleton's volume like a stiff spring, so it is read
        // at the new positions, between the drift and the second kick (a leapfrog; read
        // before the step it lags by one and amplifies).
        const bool biot = coupling && sc.coupling.biot_source;
        if (coupling && !biot)
            coupling->advance_to(step * dt);
        before += solid.load_power();
        if (biot) {
            solid.kick_drift(dt);
            coupling->advance_to(step * dt);
            solid.kick(dt);
        } else {
            solid.step(dt);
        }
        external_work += 0.5 * dt * (before + solid.external_power() + solid.load_power());
        if (fracture) {
            const auto t0 = std::chrono::steady_clock::now();
            // Eq 26 with the effective stress: the skeleton's stress (the pore pressure acts
            // as a load, hydro_coupling.hpp).
            const auto events = fracture->break_links(solid.cauchy());
            if (!events.empty()) {
                std::vector<Index> touched;
                std::vector<Vec<Dim>> midpoints;
                std::string rows;
                for (const auto &e : events) {
                    touched.push_back(e.i);
                    touched.push_back(e.j);
                    midpoints.push_back(0.5 * (solid.position()[e.i] + solid.position()[e.j]));
                    auto &count = e.mode == FailureMode::Tension ? tension_breaks : shear_breaks;
                    for (Index q : {e.i, e.j})
                        if (count[q] < 65535)
                            ++count[q];
                    const auto &m = midpoints.back();
                    rows += fmt::format("{},{:.9g},", step, step * dt);
                    for (int d = 0; d < Dim; ++d)
                        rows += fmt::format("{:.9g},", m[d]);
                    rows += fmt::format("{},{},{},{:.6g},{:.6g}\n", mode_name(e.mode), e.i, e.j,
                                        e.s_max, e.s_min);
                }
                crack_log->append_later(rows);
                std::sort(touched.begin(), touched.end());
                touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
                solid.links_changed(touched);
                tractions.links_changed(solid);
                if (coupling)
                    coupling->links_broke(touched);
                const auto [strain, stress] = nominal();
                cracks.record({step, step * dt, stress, strain}, events, midpoints);
            }
            fracture_seconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        const bool at_time = next_time < output_steps.size() && step >= output_steps[next_time];
        if (at_time)
            ++next_time;
        const bool frame = at_time || (every > 0 && step % every == 0) || step == steps;
        if (step % history_every == 0 || frame) {
            const auto t0 = std::chrono::steady_clock::now();
            guard(step);
            log_history(step);
            if (frame)
                write_frame(step);
            output_seconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        // A checkpoint is only written of a state that passed the guard.
        const bool checkpointing = sc.output.checkpoint_every > 0;
        const bool due = checkpoints.due(step) || (checkpointing && step == steps);
        if (due) {
            guard(step);
            save_checkpoint(step, "");
        }
        if (const int sig = watch.signal()) {
            if (!due) {
                guard(step);
                save_checkpoint(step, "");
            }
            progress.finish();
            auto j = summary_json("interrupted", step);
            io::write_file_atomic(opt.out / "summary.json", j.dump(2) + "\n");
            throw Interrupted(sig, fmt::format("interrupted by signal {} at step {}; continue with "
                                               "--resume {}",
                                               sig, step, opt.out.string()));
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.update(step, step * dt, double(step) / double(steps),
                        elapsed > 0 ? double(n) * (step - first_step + 1) / elapsed : 0.0);
    }
    progress.finish();
    const auto curve = summarise_curve(curve_strain, curve_stress);
    if (sc.output.images && !g.top.empty()) {
        io::CurvePlot plot;
        plot.title = fmt::format("{}: nominal stress-strain (red line: peak)", sc.name);
        plot.x_label = "nominal strain (%)";
        plot.y_label = "stress (MPa)";
        plot.x_scale = 100.0;
        plot.y_scale = 1e-6;
        plot.curves.push_back({curve_strain, curve_stress});
        plot.marks_x.push_back(curve.peak_strain);
        if (const auto first = cracks.first_initiation()) {
            plot.title = fmt::format("{}: nominal stress-strain (lines: first crack initiation, "
                                     "peak)",
                                     sc.name);
            plot.marks_x.push_back(first->strain);
        }
        io::write_curve_png(opt.out / "images" / "stress_strain.png", plot);
    }
    auto j = summary_json("completed", steps);
    io::write_file_atomic(opt.out / "summary.json", j.dump(2) + "\n");
    return j;
}

template <int Dim> std::string check_solid(const Scenario &sc) {
    auto setup = build_solid<Dim>(sc);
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
    const std::size_t bytes =
        setup->particles.owned * (8 * sizeof(Mat<Dim>) + 4 * sizeof(Vec<Dim>)) +
        setup->links.size() *
            (sizeof(std::int32_t) + sizeof(LinkIndex) + 3 * sizeof(Vec<Dim>) + 3 * sizeof(double));
    out += fmt::format("  memory estimate    {:.1f} MiB\n", double(bytes) / (1 << 20));
    return out;
}

template std::pair<double, double> mechanical_step(const Scenario &, const SolidModel<2> &);
template std::pair<double, double> mechanical_step(const Scenario &, const SolidModel<3> &);
template nlohmann::json run_solid<2>(const Scenario &, const RunOptions &);
template nlohmann::json run_solid<3>(const Scenario &, const RunOptions &);
template std::string check_solid<2>(const Scenario &);
template std::string check_solid<3>(const Scenario &);

} // namespace ehm
