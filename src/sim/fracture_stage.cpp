#include "ehm/sim/fracture_stage.hpp"

#include "ehm/io/png_writer.hpp"
#include "ehm/sim/frame_writer.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace ehm {

namespace {

// The flaws that hold water in a coupled run, with their ramps.
std::vector<PressurisedFlaw> pressurised_flaws(const Scenario &sc) {
    std::vector<PressurisedFlaw> out;
    if (!sc.coupled())
        return out;
    for (std::size_t k = 0; k < sc.flaws.size(); ++k)
        if (sc.flaws[k].water_pressure)
            out.push_back(
                {static_cast<int>(k), *sc.flaws[k].water_pressure, sc.flaws[k].water_ramp});
    return out;
}

template <int Dim> std::vector<std::uint8_t> rock_mask(const SolidSetup<Dim> &setup) {
    std::vector<std::uint8_t> rock(setup.particles.owned, 0);
    for (Index i = 0; i < setup.particles.owned; ++i)
        rock[i] = setup.kind[i] == SolidKind::Rock;
    return rock;
}

} // namespace

template <int Dim>
FractureStage<Dim>::FractureStage(const Scenario &sc, SolidSetup<Dim> &setup,
                                  SolidStage<Dim> &solid_stage, FieldStore &store,
                                  const std::filesystem::path &out)
    : sc_(sc), setup_(setup), solid_stage_(solid_stage), fracture_(*setup.fracture), out_(out),
      log_(out / "cracks.csv", Dim == 2 ? "step,time_s,x_m,y_m,mode,i,j,s_max_Pa,s_min_Pa"
                                        : "step,time_s,x_m,y_m,z_m,mode,i,j,s_max_Pa,s_min_Pa"),
      tension_breaks_(setup.particles.owned, 0), shear_breaks_(setup.particles.owned, 0),
      cracks_(flaw_tips(setup.slots), sc.spacing, sc.damage.tip_radius, sc.damage.initiation_links),
      breakdown_(setup.slots, setup.particles, setup.links, rock_mask(setup), sc.spacing,
                 pressurised_flaws(sc), sc.damage.initiation_links) {
    store.add_frame_field("", "crack_mode", 1, [this](std::vector<double> &v) {
        v.resize(setup_.particles.owned);
        for (Index i = 0; i < setup_.particles.owned; ++i)
            v[i] = crack_mode(i);
    });
}

template <int Dim> void FractureStage<Dim>::register_fields(Registry &registry) {
    auto &f = registry.fields;
    f.keep("tension_breaks", tension_breaks_, kept_rows(distribution_));
    f.keep("shear_breaks", shear_breaks_, kept_rows(distribution_));
    f.keep_custom(
        "crack_analysis",
        [this](io::CheckpointWriter &w) { w.add<double>("crack_analysis", cracks_.state()); },
        [this](const io::CheckpointReader &r) {
            cracks_.restore(r.get<double>("crack_analysis"));
        });
    if (breakdown_.any())
        f.keep_custom(
            "breakdown",
            [this](io::CheckpointWriter &w) { w.add<double>("breakdown", breakdown_.state()); },
            [this](const io::CheckpointReader &r) {
                breakdown_.restore(r.get<double>("breakdown"));
            });
    f.keep_text(
        "cracks.csv", [this] { return log_.text(); },
        [this](std::string text) { log_.restore(std::move(text)); });
}

template <int Dim> double FractureStage<Dim>::crack_mode(Index i) const {
    if (tension_breaks_[i] + shear_breaks_[i] == 0 || setup_.damage[i] < 0.25)
        return 0.0;
    return tension_breaks_[i] >= shear_breaks_[i] ? 1.0 : 2.0;
}

// Eq 26 with the effective stress: the skeleton's stress (the pore pressure acts as a load,
// hydro_coupling.hpp). In a distributed run each rank tests its own particles' links (with
// the halo's stresses), and with each break sends what only it can make from the stresses
// and positions of the pair: the contact's normal and touch, and the midpoint. Every rank
// then applies every break in the one-rank order, (i, j).
template <int Dim> void FractureStage<Dim>::fracture(StepWindow &w, LinkBreaks &breaks) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto &solid = *setup_.solid;
    auto *contact =
        setup_.contact && setup_.contact->parameters().cracks ? setup_.contact.get() : nullptr;
    const auto found = fracture_.failing_links(solid.cauchy(), solid.own(), solid.reads());
    std::vector<Vec<Dim>> normals;
    std::vector<double> touches;
    midpoints_.clear();
    for (const auto &e : found) {
        Vec<Dim> normal = Vec<Dim>::Zero();
        if (contact) { // a contact across the failure plane from the next evaluation
            const Mat<Dim> link_stress = 0.5 * (solid.cauchy()[e.i] + solid.cauchy()[e.j]);
            normal = failure_plane_normal<Dim>(
                link_stress, e.mode, fracture_.criteria().sin_phi,
                reference_vector(setup_.particles, setup_.links, e.i, e.link));
        }
        normals.push_back(normal);
        touches.push_back(contact ? contact->touch_at(e.link, normal, solid.position()) : 0.0);
        midpoints_.push_back(0.5 * (solid.position()[e.i] + solid.position()[e.j]));
    }
    events_ = found;
    if (distribution_ && distribution_->comm().distributed())
        gather_breaks(normals, touches);
    fracture_.break_events(events_);
    std::string rows;
    for (std::size_t q = 0; q < events_.size(); ++q) {
        const auto &e = events_[q];
        if (contact)
            contact->enable(e.link, normals[q], touches[q]);
        breaks.touched.push_back(e.i);
        breaks.touched.push_back(e.j);
        auto &count = e.mode == FailureMode::Tension ? tension_breaks_ : shear_breaks_;
        for (Index p : {e.i, e.j})
            if (count[p] < 65535)
                ++count[p];
        const auto &m = midpoints_[q];
        rows += fmt::format("{},{:.9g},", w.step, w.end);
        for (int d = 0; d < Dim; ++d)
            rows += fmt::format("{:.9g},", m[d]);
        rows += fmt::format("{},{},{},{:.6g},{:.6g}\n", mode_name(e.mode), e.i, e.j, e.s_max,
                            e.s_min);
    }
    log_.append_later(rows);
    std::sort(breaks.touched.begin(), breaks.touched.end());
    breaks.touched.erase(std::unique(breaks.touched.begin(), breaks.touched.end()),
                         breaks.touched.end());
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Every rank's breaks of this step (events_ with their normals, touches and midpoints) reach
// every rank, sorted by (i, j) as one rank finds them. Indices travel as doubles (exact below
// 2^53).
template <int Dim>
void FractureStage<Dim>::gather_breaks(std::vector<Vec<Dim>> &normals,
                                       std::vector<double> &touches) {
    constexpr int width = 7 + 2 * Dim;
    std::vector<double> mine;
    mine.reserve(events_.size() * width);
    for (std::size_t q = 0; q < events_.size(); ++q) {
        const auto &e = events_[q];
        mine.insert(mine.end(), {double(e.i), double(e.j), double(e.link),
                                 double(static_cast<int>(e.mode)), e.s_max, e.s_min, touches[q]});
        for (int d = 0; d < Dim; ++d)
            mine.push_back(normals[q][d]);
        for (int d = 0; d < Dim; ++d)
            mine.push_back(midpoints_[q][d]);
    }
    const auto all = distribution_->comm().allgatherv(mine);
    const std::size_t n = all.size() / width;
    std::vector<std::size_t> order(n);
    for (std::size_t q = 0; q < n; ++q)
        order[q] = q;
    const auto key = [&](std::size_t q) {
        return std::pair<double, double>(all[q * width], all[q * width + 1]);
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    events_.clear();
    normals.clear();
    touches.clear();
    midpoints_.clear();
    for (const std::size_t q : order) {
        const double *v = all.data() + q * width;
        BreakEvent e;
        e.i = static_cast<Index>(v[0]);
        e.j = static_cast<Index>(v[1]);
        e.link = static_cast<LinkIndex>(v[2]);
        e.mode = static_cast<FailureMode>(static_cast<int>(v[3]));
        e.s_max = v[4];
        e.s_min = v[5];
        events_.push_back(e);
        touches.push_back(v[6]);
        Vec<Dim> normal, mid;
        for (int d = 0; d < Dim; ++d) {
            normal[d] = v[7 + d];
            mid[d] = v[7 + Dim + d];
        }
        normals.push_back(normal);
        midpoints_.push_back(mid);
    }
}

template <int Dim>
void FractureStage<Dim>::links_changed(const StepWindow &w, const LinkBreaks &) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto [strain, stress] = solid_stage_.nominal_now();
    cracks_.record({w.step, w.end, stress, strain}, events_, midpoints_);
    breakdown_.record(w.step, w.end, events_);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int Dim> void FractureStage<Dim>::frame(long step, double time) {
    link_damage(setup_.particles, setup_.links, std::span<double>(setup_.damage),
                setup_.damage_length, setup_.body);
    if (sc_.output.images)
        write_mode_map(step, time);
}

template <int Dim> void FractureStage<Dim>::write_mode_map(long step, double time) const {
    constexpr int up = Dim - 1;
    const auto &lattice = setup_.lattice;
    io::GridImage img;
    img.nx = lattice.count[0];
    img.ny = lattice.count[up];
    img.values.assign(static_cast<std::size_t>(img.nx) * img.ny, std::nan(""));
    img.title = fmt::format("broken links by mode, step {}, t = {}", step, human_time(time));
    img.categories = {{"intact", 236, 228, 204},
                      {"tension", 30, 90, 210},
                      {"shear", 210, 40, 40},
                      {"platen", 90, 90, 90}};
    const int slice = Dim == 3 ? lattice.count[1] / 2 : 0;
    for (Index i = 0; i < setup_.particles.owned; ++i) {
        const auto &c = setup_.particles.cell[i];
        if (Dim == 3 && c[1] != slice)
            continue;
        img.values[static_cast<std::size_t>(c[up]) * img.nx + c[0]] =
            setup_.kind[i] == SolidKind::Rock ? crack_mode(i) : 3.0;
    }
    io::write_png_map(out_ / "images" / fmt::format("damage_{:06d}.png", step), img);
}

template <int Dim> void FractureStage<Dim>::summary(nlohmann::json &j) const {
    const auto &s = setup_;
    const Index n = s.particles.owned;
    Index free_particles = 0, detached = 0;
    for (Index i = 0; i < n; ++i) {
        bool intact = false;
        for (LinkIndex k = s.links.offset[i]; k < s.links.offset[i + 1] && !intact; ++k)
            intact = s.links.factor[k] != 0.0;
        free_particles += !intact && s.kind[i] == SolidKind::Rock;
        // no regular correction matrix left: F = 0, no stress
        detached += s.kind[i] == SolidKind::Rock && !(s.solid->deformation()[i].determinant() > 0);
    }
    nlohmann::json fr;
    fr["tension_breaks"] = cracks_.tension_breaks();
    fr["shear_breaks"] = cracks_.shear_breaks();
    fr["free_particles"] = free_particles;
    fr["detached_particles"] = detached;
    fr["intact_tensile_strength_Pa"] = sc_.material.tensile_strength.value_or(0.0);
    fr["intact_compressive_strength_Pa"] =
        fracture_.criteria().compressive_strength(sc_.material.cohesion.value_or(0.0));
    fr["bookkeeping_seconds"] = seconds_;
    if (const auto f = cracks_.first_break())
        fr["first_break"] = {
            {"step", f->step}, {"nominal_stress_Pa", f->stress}, {"nominal_strain", f->strain}};
    fr["tips"] = cracks_.tips_json();
    if (breakdown_.any())
        fr["breakdown"] = breakdown_.json();
    j["fracture"] = fr;
}

template class FractureStage<2>;
template class FractureStage<3>;

} // namespace ehm
