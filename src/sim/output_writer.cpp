#include "ehm/sim/output_writer.hpp"

#include "ehm/coupling/seepage_force.hpp"
#include "ehm/links/kernel.hpp"

#include "ehm/boundary/ghosts.hpp"
#include "ehm/io/atomic_file.hpp"
#include "ehm/io/png_writer.hpp"
#include "ehm/io/vtu_writer.hpp"
#include "ehm/sim/frame_helpers.hpp"
#include "ehm/sim/run_control.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

namespace ehm {

namespace fs = std::filesystem;

std::string human_time(double s) {
    if (s == 0)
        return "0 s";
    if (s >= 86400.0 * 0.1)
        return fmt::format("{:.4g} d", s / 86400.0);
    if (s >= 3600.0)
        return fmt::format("{:.4g} h", s / 3600.0);
    if (s >= 1.0)
        return fmt::format("{:.4g} s", s);
    if (s >= 1e-3)
        return fmt::format("{:.4g} ms", s * 1e3);
    return fmt::format("{:.4g} us", s * 1e6);
}

template <int Dim>
OutputWriter<Dim>::OutputWriter(const Scenario &sc, const Model<Dim> &model, fs::path folder)
    : sc_(sc), model_(model), folder_(std::move(folder)), frames_(folder_ / "fields.pvd") {
    for (const auto &line : sc.output.lines)
        samplers_.emplace_back(line, model.particles, sc.horizon * sc.spacing);
    const auto &p = model.particles;
    const auto &links = model.links;
    const auto &held = model.seepage->fixed();
    std::vector<std::uint8_t> water(p.owned, 0);
    for (Index i = 0; i < p.owned; ++i)
        for (const auto &s : model.slots)
            water[i] = water[i] || (s.has_water && s.contains(p.position[i]));
    for (Index i = 0; i < p.owned; ++i) {
        if (held[i])
            continue;
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j < p.owned && water[j] && links.r0[k].norm() <= 2.0 * sc.spacing * (1 + 1e-9)) {
                near_water_.push_back(i);
                break;
            }
        }
    }
}

template <int Dim> std::vector<Vec<Dim>> OutputWriter<Dim>::osmotic(SeepageRun<Dim> &run) const {
    run.darcy(); // refreshes the ghost heads
    std::vector<Vec<Dim>> force(model_.particles.owned);
    const double w0 = CubicSpline<Dim>(sc_.horizon * sc_.spacing).value(0.0);
    seepage_force<Dim>(model_.particles, model_.links, w0, sc_.hydraulics.porosity,
                       model_.seepage->permeability(), run.head(), {}, force);
    return force;
}

template <int Dim> void OutputWriter<Dim>::start() {
    std::error_code ec;
    for (const char *sub : {"fields", "images", "lines"}) {
        fs::create_directories(folder_ / sub, ec);
        if (ec)
            throw RunError(
                fmt::format("cannot create {}: {}", (folder_ / sub).string(), ec.message()));
    }
    io::write_file_atomic(folder_ / "scenario.resolved.toml", resolved_text(sc_));
    history_.emplace(
        folder_ / "history.csv",
        "step,time_s,stored_water_m3,mean_pressure_Pa,max_pressure_Pa,max_darcy_speed_m_per_s");
    for (const auto &line : sc_.output.lines) {
        std::string header = "time_s,distance_m,x_m,y_m";
        if (Dim == 3)
            header += ",z_m";
        header += ",pressure_Pa,head_m,darcy_x_m_per_s,darcy_y_m_per_s";
        if (Dim == 3)
            header += ",darcy_z_m_per_s";
        lines_.emplace_back(folder_ / "lines" / (line.name + ".csv"),
                            header + ",damage,permeability_m_per_s");
    }
}

template <int Dim> void OutputWriter<Dim>::save(io::CheckpointWriter &w) const {
    w.add_text("history.csv", history_->text());
    for (std::size_t k = 0; k < lines_.size(); ++k)
        w.add_text("line." + sc_.output.lines[k].name, lines_[k].text());
    w.add_text("frames", frames_.text());
    w.add_value<double>("osmotic_peak", osmotic_peak_);
    w.add_value<double>("osmotic_max", osmotic_max_);
    w.add_vectors<Dim>("osmotic_max_at", std::span<const Vec<Dim>>(&osmotic_max_at_, 1));
}

template <int Dim> void OutputWriter<Dim>::restore(const io::CheckpointReader &r) {
    history_->restore(r.text("history.csv"));
    for (std::size_t k = 0; k < lines_.size(); ++k)
        lines_[k].restore(r.text("line." + sc_.output.lines[k].name));
    frames_.restore(r.text("frames"));
    osmotic_peak_ = r.value<double>("osmotic_peak");
    osmotic_max_ = r.value<double>("osmotic_max");
    r.fill_vectors<Dim>("osmotic_max_at", std::span<Vec<Dim>>(&osmotic_max_at_, 1));
}

template <int Dim> void OutputWriter<Dim>::frame(SeepageRun<Dim> &run) {
    const auto file = fmt::format("fields/frame_{:06d}.vtu", run.steps());
    write_vtu(run, file);
    frames_.add(run.time(), file);
    if (sc_.output.images)
        write_images(run);
    write_lines(run);
    write_history(run);
}

template <int Dim>
void OutputWriter<Dim>::write_vtu(SeepageRun<Dim> &run, const std::string &file) {
    const auto &p = model_.particles;
    const auto n = static_cast<std::size_t>(p.owned);
    const auto points = vtu_points<Dim>(p.position, p.owned);
    const auto darcy = run.darcy();
    const auto head = run.head();
    std::vector<io::PointArray> arrays;
    auto scalar = [&](std::string name, auto &&value) {
        io::PointArray a{std::move(name), 1, std::vector<double>(n)};
        for (std::size_t i = 0; i < n; ++i)
            a.values[i] = value(i);
        arrays.push_back(std::move(a));
    };
    for (const auto &f : sc_.output.fields) {
        if (f == "pressure")
            scalar("pressure_Pa", [&](std::size_t i) { return water_unit_weight * head[i]; });
        if (f == "head")
            scalar("head_m", [&](std::size_t i) { return head[i]; });
        if (f == "damage")
            scalar("damage", [&](std::size_t i) { return model_.damage[i]; });
        if (f == "permeability")
            scalar("permeability_m_per_s",
                   [&](std::size_t i) { return model_.seepage->permeability()[i]; });
        if (f == "darcy_velocity") {
            io::PointArray a{"darcy_velocity_m_per_s", 3, std::vector<double>(3 * n, 0.0)};
            for (std::size_t i = 0; i < n; ++i)
                for (int d = 0; d < Dim; ++d)
                    a.values[3 * i + d] = darcy[i][d];
            arrays.push_back(std::move(a));
        }
        if (f == "osmotic_force") {
            const auto force = osmotic(run);
            io::PointArray a{"osmotic_force_N_per_m3", 3, std::vector<double>(3 * n, 0.0)};
            for (std::size_t i = 0; i < n; ++i)
                for (int d = 0; d < Dim; ++d)
                    a.values[3 * i + d] = force[i][d];
            arrays.push_back(std::move(a));
            if (run.steps() > 0) { // t = 0 holds the initial jump from the flaw to dry rock
                for (Index i : near_water_)
                    osmotic_peak_ = std::max(osmotic_peak_, force[i].norm());
                for (Index i = 0; i < model_.particles.owned; ++i)
                    if (!model_.seepage->fixed()[i] && force[i].norm() > osmotic_max_)
                        osmotic_max_ = force[i].norm(),
                        osmotic_max_at_ = model_.particles.position[i];
            }
        }
    }
    scalar("reservoir",
           [&](std::size_t i) { return static_cast<double>(model_.seepage->fixed()[i]); });
    io::write_vtu(folder_ / file, points, arrays);
}

template <int Dim> void OutputWriter<Dim>::write_images(SeepageRun<Dim> &run) {
    const int up = Dim == 3 ? 2 : 1;
    const auto head = run.head();
    const auto darcy = run.darcy();
    auto draw = [&](const std::string &name, const std::string &title, double unit_scale,
                    const std::function<double(Index)> &value) {
        write_field_image(folder_ / "images" / fmt::format("{}_{:06d}.png", name, run.steps()),
                          model_.lattice, model_.particles,
                          fmt::format("{}, t = {}", title, human_time(run.time())), unit_scale,
                          value);
    };
    for (const auto &f : sc_.output.fields) {
        if (f == "pressure")
            draw("pressure", "pore pressure (MPa)", 1e-6,
                 [&](Index i) { return water_unit_weight * head[i]; });
        if (f == "head")
            draw("head", "head (m)", 1.0, [&](Index i) { return head[i]; });
        if (f == "damage")
            draw("damage", "damage D", 1.0, [&](Index i) { return model_.damage[i]; });
        if (f == "permeability")
            draw("permeability", "permeability (m/s)", 1.0,
                 [&](Index i) { return model_.seepage->permeability()[i]; });
        if (f == "osmotic_force") {
            const auto force = osmotic(run);
            draw("osmotic_horizontal", "horizontal osmotic force (MN/m3)", 1e-6,
                 [&](Index i) { return force[i][0]; });
            draw("osmotic_vertical", "vertical osmotic force (MN/m3)", 1e-6,
                 [&](Index i) { return force[i][up]; });
        }
        if (f == "darcy_velocity") {
            draw("darcy_speed", "Darcy speed (m/s)", 1.0, [&](Index i) { return darcy[i].norm(); });
            draw("darcy_vertical", "vertical Darcy velocity (m/s)", 1.0,
                 [&](Index i) { return darcy[i][up]; });
        }
    }
}

template <int Dim> void OutputWriter<Dim>::write_lines(SeepageRun<Dim> &run) {
    if (samplers_.empty())
        return;
    const auto &p = model_.particles;
    const auto head = run.head();
    const auto darcy = run.darcy();
    std::vector<double> damage(p.size()), kappa(model_.seepage->permeability());
    std::copy(model_.damage.begin(), model_.damage.end(), damage.begin());
    update_ghost_scalars(p, std::span<double>(damage));
    for (std::size_t k = 0; k < samplers_.size(); ++k) {
        const auto &s = samplers_[k];
        std::string rows;
        for (int q = 0; q < s.points(); ++q) {
            const auto x = s.point(q);
            const double h = s.sample(q, std::span<const double>(head));
            const Vec<Dim> v = s.sample(q, darcy);
            rows += fmt::format("{:.9g},{:.9g}", run.time(), s.distance(q));
            for (int d = 0; d < Dim; ++d)
                rows += fmt::format(",{:.9g}", x[d]);
            rows += fmt::format(",{:.9g},{:.9g}", water_unit_weight * h, h);
            for (int d = 0; d < Dim; ++d)
                rows += fmt::format(",{:.9g}", v[d]);
            rows += fmt::format(",{:.6g},{:.6g}\n", s.sample(q, std::span<const double>(damage)),
                                s.sample(q, std::span<const double>(kappa)));
        }
        lines_[k].append(rows);
    }
}

template <int Dim> void OutputWriter<Dim>::write_history(SeepageRun<Dim> &run) {
    const auto head = run.head();
    const auto darcy = run.darcy();
    const Index n = model_.particles.owned;
    double sum = 0.0, max_p = -INFINITY, max_v = 0.0;
    for (Index i = 0; i < n; ++i) {
        sum += head[i];
        max_p = std::max(max_p, head[i]);
        max_v = std::max(max_v, darcy[i].norm());
    }
    history_->append(fmt::format(
        "{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", run.steps(), run.time(), run.stored_water(),
        water_unit_weight * sum / static_cast<double>(n), water_unit_weight * max_p, max_v));
}

template <int Dim> void OutputWriter<Dim>::finish(const nlohmann::json &summary) {
    io::write_file_atomic(folder_ / "summary.json", summary.dump(2) + "\n");
}

template class OutputWriter<2>;
template class OutputWriter<3>;

} // namespace ehm
