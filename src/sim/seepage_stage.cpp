#include "ehm/sim/seepage_stage.hpp"

#include "ehm/boundary/ghosts.hpp"
#include "ehm/coupling/seepage_force.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/sim/head_bounds.hpp"

#include <cmath>

namespace ehm {

const char *scheme_name(SeepageScheme s) {
    return s == SeepageScheme::Paper ? "paper" : "brookshaw";
}

namespace {

// A 3-component frame array of Dim-vectors (z = 0 in 2D).
template <int Dim> void put_vectors(std::span<const Vec<Dim>> v, std::vector<double> &out) {
    out.assign(3 * v.size(), 0.0);
    for (std::size_t i = 0; i < v.size(); ++i)
        for (int d = 0; d < Dim; ++d)
            out[3 * i + d] = v[i][d];
}

} // namespace

template <int Dim>
SeepageStage<Dim>::SeepageStage(const Scenario &sc, SeepageSample<Dim> &model, SeepageStepper<Dim> &run)
    : sc_(sc), model_(model), run_(run),
      head_reach_(given_head_bounds(sc, std::span<const double>(model.initial_head)
                                            .first(model.particles.owned))
                      .reach()) {
    const auto &p = model.particles;
    std::vector<std::uint8_t> water(p.owned, 0);
    for (Index i = 0; i < p.owned; ++i)
        for (const auto &s : model.slots)
            water[i] = water[i] || (s.has_water && s.contains(p.position[i]));
    near_water_ = near_water(p, model.links, water, model.seepage->fixed(),
                             2.0 * sc.spacing * (1 + 1e-9));
}

template <int Dim> void SeepageStage<Dim>::register_fields(Registry &registry) {
    run_.register_fields(registry.fields);
    registry.fields.keep_value("seepage_force_peak", seepage_force_peak_);
    registry.fields.keep_value("seepage_force_max", seepage_force_max_);
    registry.fields.keep_custom(
        "seepage_force_max_at",
        [this](io::CheckpointWriter &w) {
            w.add_vectors<Dim>("seepage_force_max_at", std::span<const Vec<Dim>>(&seepage_force_max_at_, 1));
        },
        [this](const io::CheckpointReader &r) {
            r.fill_vectors<Dim>("seepage_force_max_at", std::span<Vec<Dim>>(&seepage_force_max_at_, 1));
        });
    register_frame_fields(registry.fields);
    auto &h = registry.history;
    h.add_column("stored_water_m3", [this] { return run_.stored_water(); });
    h.add_column("mean_pressure_Pa", [this] { return mean_pressure_; });
    h.add_column("max_pressure_Pa", [this] { return max_pressure_; });
    h.add_column("max_darcy_speed_m_per_s", [this] { return max_darcy_; });
    if (sc_.seepage.integration == Integration::Steady) // both rows have t = 0
        h.add_column("steady", [this] { return steady_solved_ ? 1.0 : 0.0; });
}

template <int Dim> void SeepageStage<Dim>::register_frame_fields(FieldStore &store) {
    const Index n = model_.particles.owned;
    // Head, damage, permeability and Darcy velocity hold the ghosts too: line samples near a
    // wall read the mirrored field.
    store.add_frame_field("pressure", "pressure_Pa", 1, [this, n](std::vector<double> &v) {
        const auto head = run_.head();
        v.resize(n);
        for (Index i = 0; i < n; ++i)
            v[i] = water_unit_weight * head[i];
    });
    store.add_frame_field("head", "head_m", 1, [this](std::vector<double> &v) {
        (void)run_.darcy(); // refreshes the ghost heads
        v.assign(run_.head().begin(), run_.head().end());
    });
    store.add_frame_field("damage", "damage", 1, [this](std::vector<double> &v) {
        v.assign(model_.particles.size(), 0.0);
        std::copy(model_.damage.begin(), model_.damage.end(), v.begin());
        update_ghost_scalars(model_.particles, std::span<double>(v));
    });
    store.add_frame_field("permeability", "permeability_m_per_s", 1, [this](std::vector<double> &v) {
        v = model_.seepage->permeability();
    });
    store.add_frame_field("darcy_velocity", "darcy_velocity_m_per_s", 3,
                          [this](std::vector<double> &v) { put_vectors<Dim>(run_.darcy(), v); });
    store.add_frame_field("osmotic_force", "osmotic_force_N_per_m3", 3,
                          [this](std::vector<double> &v) { seepage_force(v); });
    store.add_frame_field("", "reservoir", 1, [this, n](std::vector<double> &v) {
        v.resize(n);
        for (Index i = 0; i < n; ++i)
            v[i] = static_cast<double>(model_.seepage->fixed()[i]);
    });
}

// Eq 16 for the current heads (a still skeleton); its largest values after t = 0 go to the
// summary.
template <int Dim> void SeepageStage<Dim>::seepage_force(std::vector<double> &values) {
    (void)run_.darcy(); // refreshes the ghost heads
    const auto &p = model_.particles;
    std::vector<Vec<Dim>> force(p.owned);
    const double w0 = CubicSpline<Dim>(sc_.horizon * sc_.spacing).value(0.0);
    ehm::seepage_force<Dim>(p, model_.links, w0, sc_.hydraulics.porosity,
                            model_.seepage->permeability(), run_.head(), {}, force);
    put_vectors<Dim>(force, values);
    if (run_.steps() == 0)
        return; // t = 0 holds the initial jump from the flaw to dry rock
    for (Index i : near_water_)
        seepage_force_peak_ = std::max(seepage_force_peak_, force[i].norm());
    for (Index i = 0; i < p.owned; ++i)
        if (!model_.seepage->fixed()[i] && force[i].norm() > seepage_force_max_)
            seepage_force_max_ = force[i].norm(), seepage_force_max_at_ = p.position[i];
}

template <int Dim> void SeepageStage<Dim>::seepage(StepWindow &w) {
    if (w.steady) {
        run_.solve_steady();
        steady_solved_ = true;
    } else
        run_.step(w.limit);
    w.end = run_.time();
}

// A diverging explicit step grows without bound; a stable one stays within the given heads
// and the scheme's overshoot (head_bounds.hpp).
template <int Dim> void SeepageStage<Dim>::guard(GuardFailure &failure) const {
    check_heads(run_.head(), model_.particles.owned, head_reach_, failure);
}

template <int Dim> void SeepageStage<Dim>::history(long, double) {
    const auto head = run_.head();
    const auto darcy = run_.darcy();
    const Index n = model_.particles.owned;
    double sum = 0.0, max_h = -INFINITY, max_v = 0.0;
    for (Index i = 0; i < n; ++i) {
        sum += head[i];
        max_h = std::max(max_h, head[i]);
        max_v = std::max(max_v, darcy[i].norm());
    }
    mean_pressure_ = water_unit_weight * sum / static_cast<double>(n);
    max_pressure_ = water_unit_weight * max_h;
    max_darcy_ = max_v;
}

template <int Dim> void SeepageStage<Dim>::summary(nlohmann::json &s) const {
    s["ghost_particles"] = model_.particles.ghosts();
    s["links"] = model_.links.size();
    s["reservoir_particles"] = model_.reservoirs;
    s["cut_links"] = std::count(model_.links.factor.begin(), model_.links.factor.end(), 0.0);
    s["seepage"] = {{"scheme", scheme_name(sc_.seepage.scheme)},
                    {"integration", integration_name(sc_.seepage.integration)},
                    {"dt_s", run_.planned_dt()},
                    {"smallest_dt_s", run_.smallest_dt()},
                    {"largest_dt_s", run_.largest_dt()},
                    {"explicit_stable_dt_s", run_.stable_dt()},
                    {"linear_iterations", run_.linear_iterations()}};
    if (run_.is_implicit())
        s["seepage"]["linear_solver"] = run_.linear_solver();
    s["stored_water_m3"] = run_.stored_water();
    if (std::find(sc_.output.fields.begin(), sc_.output.fields.end(), "osmotic_force") !=
        sc_.output.fields.end()) {
        s["osmotic_force_peak_N_per_m3"] = seepage_force_peak_;
        s["osmotic_force_max_N_per_m3"] = seepage_force_max_;
        s["osmotic_force_max_at_m"] =
            std::vector<double>(seepage_force_max_at_.data(), seepage_force_max_at_.data() + Dim);
    }
}

template <int Dim> void SeepageStage<Dim>::add_maps(FrameWriter<Dim> &writer) const {
    const int up = Dim - 1;
    writer.add_map({"pressure", "pressure", "pore pressure (MPa)", "pressure_Pa", 0, 1e-6});
    writer.add_map({"head", "head", "head (m)", "head_m", 0, 1.0});
    writer.add_map({"damage", "damage", "damage D", "damage", 0, 1.0});
    writer.add_map(
        {"permeability", "permeability", "permeability (m/s)", "permeability_m_per_s", 0, 1.0});
    writer.add_map({"osmotic_force", "osmotic_horizontal", "horizontal osmotic force (MN/m3)",
                    "osmotic_force_N_per_m3", 0, 1e-6});
    writer.add_map({"osmotic_force", "osmotic_vertical", "vertical osmotic force (MN/m3)",
                    "osmotic_force_N_per_m3", up, 1e-6});
    writer.add_map(
        {"darcy_velocity", "darcy_speed", "Darcy speed (m/s)", "darcy_velocity_m_per_s", -1, 1.0});
    writer.add_map({"darcy_velocity", "darcy_vertical", "vertical Darcy velocity (m/s)",
                    "darcy_velocity_m_per_s", up, 1.0});
}

template class SeepageStage<2>;
template class SeepageStage<3>;

} // namespace ehm
