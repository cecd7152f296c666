#include "ehm/coupling/hydro_coupling.hpp"

#include "ehm/coupling/pore_pressure_force.hpp"
#include "ehm/coupling/seepage_force.hpp"
#include "ehm/links/kernel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace ehm {

template <int Dim>
HydroCoupling<Dim>::HydroCoupling(const Scenario &sc, SolidSetup<Dim> &solid, double mechanical_dt)
    : sc_(sc), solid_(solid), model_(build_seepage_sample<Dim>(sc)), biot_(sc.hydraulics.biot_coefficient) {
    run_ = std::make_unique<SeepageStepper<Dim>>(sc, *model_);
    match_particles();
    const auto &seepage_particles = model_->particles;
    head_bounds_ = given_head_bounds(
        sc, std::span<const double>(model_->initial_head).first(seepage_particles.owned));
    flaw_damage_ = model_->damage;
    damage_ = flaw_damage_;
    seepage_force_.assign(seepage_particles.owned, Vec<Dim>::Zero());
    load_.assign(solid.particles.owned, Vec<Dim>::Zero());
    near_water_ = near_water(seepage_particles, model_->links, water_, water_,
                             2.0 * sc.spacing * (1.0 + 1e-9));
    near_water_own_ = near_water_;
    choose_seepage_step(mechanical_dt);
    if (sc.hydraulics.stress_permeability_a != 0.0)
        refresh_permeability();
    push_skeleton();
}

// A rock particle of the skeleton is the seepage particle in the same lattice cell; skeleton
// cells are the seepage cells shifted by the platen layers along the loading axis.
template <int Dim> void HydroCoupling<Dim>::match_particles() {
    const auto &seepage_particles = model_->particles;
    const auto &skeleton_particles = solid_.particles;
    const auto &count = solid_.lattice.count;
    auto cell_index = [&](const std::array<int, Dim> &c) {
        std::size_t k = 0;
        for (int d = Dim - 1; d >= 0; --d)
            k = k * static_cast<std::size_t>(count[d]) + static_cast<std::size_t>(c[d]);
        return k;
    };
    std::size_t cells = 1;
    for (int d = 0; d < Dim; ++d)
        cells *= static_cast<std::size_t>(count[d]);
    std::vector<Index> at_cell(cells, -1);
    for (Index i = 0; i < skeleton_particles.owned; ++i)
        at_cell[cell_index(skeleton_particles.cell[i])] = i;
    solid_of_.assign(seepage_particles.owned, -1);
    seepage_of_.assign(skeleton_particles.owned, -1);
    for (Index i = 0; i < seepage_particles.owned; ++i) {
        auto c = seepage_particles.cell[i];
        c[SolidSetup<Dim>::up()] += solid_.bottom_platen ? solid_.platen_layers : 0;
        const Index j = at_cell[cell_index(c)];
        if (j < 0)
            continue; // water in a flaw
        solid_of_[i] = j;
        seepage_of_[j] = i;
    }
    for (Index j = 0; j < skeleton_particles.owned; ++j)
        if (solid_.kind[j] == SolidKind::Rock && seepage_of_[j] < 0)
            throw RunError(fmt::format("coupling: skeleton particle {} has no seepage particle "
                                       "(the two lattices disagree)",
                                       j));
    water_.assign(seepage_particles.size(), 0);
    for (Index i = 0; i < seepage_particles.size(); ++i) {
        water_[i] = solid_of_[seepage_particles.source_of(i)] < 0;
    }
}

template <int Dim> void HydroCoupling<Dim>::choose_seepage_step(double mechanical_dt) {
    // Explicit seepage: the stable step scales as 1 / largest_rate(); kept as their product so
    // the step follows the permeability as cracks open (refresh_permeability).
    if (!run_->is_implicit())
        stable_times_rate_ = run_->stable_dt() * largest_rate();
    dt_requested_ = run_->planned_dt();
    if (sc_.coupling.biot_source) {
        // The source makes the water a spring on the skeleton's volume, as stiff as the
        // skeleton itself: held between seepage steps it would drive the mechanics unstable.
        if (sc_.seepage.dt && *sc_.seepage.dt > mechanical_dt * (1.0 + 1e-9))
            throw InputError(sc_.seepage.dt_place,
                             fmt::format("key 'coupling.seepage_dt': {:.4g} s is longer than "
                                         "the mechanical step {:.4g} s; with "
                                         "coupling.biot_source the seepage steps at least once "
                                         "per mechanical step",
                                         *sc_.seepage.dt, mechanical_dt));
        dt_requested_ = std::min(dt_requested_, mechanical_dt);
        volume_seen_.assign(model_->particles.owned, 1.0); // the reference state: J = 1
        source_.assign(model_->particles.owned, 0.0);
        rebase_.assign(solid_.particles.owned, 0);
    }
    dt_ = dt_requested_;
    dt_smallest_ = dt_;
}

template <int Dim> void HydroCoupling<Dim>::refresh_permeability() {
    const Index n = model_->particles.owned;
    if (damage_stale_) {
        link_damage(solid_.particles, solid_.links, std::span<double>(solid_.damage),
                    solid_.damage_length, solid_.body);
        for (Index i = 0; i < n; ++i)
            damage_[i] = solid_of_[i] < 0 ? flaw_damage_[i]
                                          : std::max(flaw_damage_[i], solid_.damage[solid_of_[i]]);
        damage_stale_ = false;
    }
    const PermeabilityLaw law{sc_.hydraulics.permeability, damaged_permeability(sc_.hydraulics),
                              sc_.hydraulics.c1, sc_.hydraulics.c2};
    std::vector<double> kappa(n);
    if (sc_.hydraulics.stress_permeability_a == 0.0) {
        for (Index i = 0; i < n; ++i)
            kappa[i] = law(damage_[i]); // Eqs 6-7
    } else {
        // Eqs 20-22: both parts of Eq 7 scaled by Eq 20's factor of the skeleton's mean
        // effective stress (tension positive; in plane strain sigma_zz = lambda tr(e) = lambda
        // tr(sigma) / (2 (G + lambda)) of the linear law). Flaw water has no skeleton: factor 1.
        const auto &elastic = solid_.solid->parameters().law;
        const double plane = Dim == 2 && !sc_.mechanics.plane_stress
                                 ? 1.0 + elastic.lambda / (2.0 * (elastic.shear + elastic.lambda))
                                 : 1.0;
        const auto sigma = solid_.solid->cauchy();
        // A distributed run's skeleton stress is current for each rank's own particles (and
        // its halo): each rank makes its own particles' permeability, and every rank gets
        // every one (the operator and the stable step read them all).
        const bool distributed = seepage_distribution_ != nullptr;
        const auto own = own_seepage();
        const Index count = distributed ? static_cast<Index>(own.size()) : n;
        for (Index t = 0; t < count; ++t) {
            const Index i = distributed ? own[t] : t;
            double factor = 1.0;
            if (solid_of_[i] >= 0 && !sigma.empty())
                factor = stress_permeability(1.0, sc_.hydraulics.stress_permeability_a,
                                             sc_.hydraulics.stress_permeability_modulus,
                                             plane * sigma[solid_of_[i]].trace() / 3.0, 0.0, 0.0);
            kappa[i] = factor * law(damage_[i]); // Eqs 6-7, 20-22
        }
        if (distributed)
            seepage_distribution_->gather(kappa, 1);
        // Checked on the gathered values, so that every rank stops at the same particle.
        for (Index i = 0; i < n; ++i)
            if (!std::isfinite(kappa[i]))
                throw RunError(fmt::format(
                    "Eq 20: the permeability of seepage particle {} is not finite (its factor "
                    "exp(a sigma'_m / H') overflowed; a / H' = {:.4g} 1/Pa)",
                    i,
                    sc_.hydraulics.stress_permeability_a /
                        sc_.hydraulics.stress_permeability_modulus));
    }
    model_->seepage->set_permeability(kappa);
    run_->permeability_changed();
    if (run_->is_implicit())
        return; // backward Euler: any step is stable
    const double rate = largest_rate();
    if (rate > 0.0 && !(stable_times_rate_ > 0.0 && std::isfinite(stable_times_rate_)))
        // No flow at the start (zero permeability everywhere): the first cracks that raise it
        // get their stable step from the operator itself.
        stable_times_rate_ = explicit_stable_step(*model_->seepage).dt * rate;
    if (rate > 0.0)
        dt_ = std::min(dt_requested_, 0.9 * stable_times_rate_ / rate);
    dt_smallest_ = std::min(dt_smallest_, dt_);
}

template <int Dim> double HydroCoupling<Dim>::largest_rate() const {
    return gershgorin_rate(*model_->seepage, model_->particles, model_->links);
}

template <int Dim> void HydroCoupling<Dim>::advance_to(double time) {
    // No permeability anywhere (an infinite stable step): nothing flows, so the seepage only
    // steps to keep ramped flaw pressures rising, with the mechanics; the first cracks that
    // raise the permeability give it a finite step.
    auto step_size = [&] { return std::isfinite(dt_) ? dt_ : time - run_->time(); };
    if (!std::isfinite(dt_) && damage_stale_)
        refresh_permeability();
    if (!std::isfinite(dt_) && model_->ramped.empty())
        return;
    if (!(step_size() > 0.0) || time - run_->time() < (1.0 - 1e-9) * step_size())
        return; // the seepage step is longer than the mechanical one: not due yet
    const auto start = std::chrono::steady_clock::now();
    if (damage_stale_ || sc_.hydraulics.stress_permeability_a != 0.0)
        refresh_permeability();
    // Each step ends a step later, or on the mechanical time when it is that close: the seepage
    // clock stays on the mechanical one instead of drifting by round-off.
    const double h = step_size();
    if (!(h > 0.0) || run_->time() + h == run_->time())
        throw RunError(fmt::format("coupling: the seepage step {:.4g} s no longer advances the "
                                   "seepage time {:.9g} s (a permeability far too high?)",
                                   h, run_->time()));
    auto next = [&](double t) { return time - (t + h) < 1e-6 * h ? time : t + h; };
    long due = 0; // the steps the loop below takes, and where they end
    double end = run_->time();
    for (; time - end >= (1.0 - 1e-9) * h; end = next(end))
        if (++due > 10000000)
            throw RunError(fmt::format("coupling: more than 1e7 seepage steps of {:.4g} s before "
                                       "t = {:.9g} s (a permeability far too high?)",
                                       h, time));
    if (!source_.empty() && due > 0)
        set_biot_source(end - run_->time());
    const long before = run_->steps();
    while (time - run_->time() >= (1.0 - 1e-9) * h)
        run_->step(next(run_->time()));
    if (run_->steps() - before != due)
        throw RunError(fmt::format("coupling: {} seepage steps taken before t = {:.9g} s where {} "
                                   "were planned",
                                   run_->steps() - before, time, due));
    push_skeleton();
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <int Dim> std::span<const Index> HydroCoupling<Dim>::own_seepage() const {
    return seepage_distribution_ ? seepage_distribution_->plan().mine() : std::span<const Index>();
}

template <int Dim> void HydroCoupling<Dim>::distribute(Distribution &solid_distribution) {
    solid_distribution_ = &solid_distribution;
    const auto &solid_part = solid_distribution.plan().part;
    const auto &p = model_->particles;
    const auto &links = model_->links;
    std::vector<int> part(p.owned, 0);
    for (Index i = 0; i < p.owned; ++i) {
        if (solid_of_[i] >= 0) {
            part[i] = solid_part[solid_of_[i]];
            continue;
        }
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            if (j < p.owned && solid_of_[j] >= 0) {
                part[i] = solid_part[solid_of_[j]];
                break;
            }
        }
    }
    const auto &comm = solid_distribution.comm();
    seepage_distribution_ = std::make_unique<Distribution>(
        comm, make_halo_plan(p, links, std::move(part), comm.rank(), comm.size()));
    run_->distribute(*seepage_distribution_);
    const auto &mine = seepage_distribution_->plan().part;
    std::erase_if(near_water_own_, [&](Index i) { return mine[i] != comm.rank(); });
}

// Every rank's pushes and peaks reach every rank, before an output or a checkpoint.
template <int Dim> void HydroCoupling<Dim>::collect() {
    if (!seepage_distribution_)
        return;
    run_->collect();
    seepage_distribution_->gather(
        std::span<double>(seepage_force_.data()->data(), Dim * seepage_force_.size()), Dim);
    solid_distribution_->gather(std::span<double>(load_.data()->data(), Dim * load_.size()), Dim);
    if (!volume_seen_.empty())
        seepage_distribution_->gather(volume_seen_, 1);
    const auto &comm = seepage_distribution_->comm();
    pressure_peak_ = comm.max(pressure_peak_);
    force_peak_ = comm.max(force_peak_);
    gather_force_max();
}

// The largest seepage force of any rank, and where it was first met (the earliest push, then
// the smallest index), as one rank's scan in push and index order finds it.
template <int Dim> void HydroCoupling<Dim>::gather_force_max() {
    std::vector<double> mine{force_max_, double(force_max_push_), double(force_max_index_)};
    for (int d = 0; d < Dim; ++d)
        mine.push_back(force_max_at_[d]);
    const auto all = seepage_distribution_->comm().allgatherv(mine);
    const std::size_t width = mine.size();
    std::size_t best = 0;
    for (std::size_t r = 1; r < all.size() / width; ++r) {
        const double *a = all.data() + r * width, *b = all.data() + best * width;
        if (a[0] > b[0] || (a[0] == b[0] && (a[1] < b[1] || (a[1] == b[1] && a[2] < b[2]))))
            best = r;
    }
    const double *b = all.data() + best * width;
    force_max_ = b[0];
    force_max_push_ = static_cast<long>(b[1]);
    force_max_index_ = static_cast<Index>(b[2]);
    for (int d = 0; d < Dim; ++d)
        force_max_at_[d] = b[3 + d];
}

template <int Dim> void HydroCoupling<Dim>::links_broke(std::span<const Index> touched) {
    damage_stale_ = true;
    // Their corrected gradients changed, so their next J is re-read with the new ones: a jump
    // that is no volume change. They start their volume history again there (their change
    // over that one step goes uncounted).
    if (!rebase_.empty())
        for (Index j : touched)
            rebase_[j] = 1;
}

template <int Dim> void HydroCoupling<Dim>::set_biot_source(double span) {
    const auto f = solid_.solid->deformation();
    const auto &storage = model_->seepage->storage();
    // In a distributed run the source and the volumes of this rank's particles only (their
    // F is current), but the rebase marks of every particle (every rank saw every break).
    const auto part = seepage_distribution_
                          ? std::span<const int>(seepage_distribution_->plan().part)
                          : std::span<const int>();
    const int rank = seepage_distribution_ ? seepage_distribution_->plan().rank : 0;
    for (std::size_t i = 0; i < source_.size(); ++i) {
        const Index j = solid_of_[i];
        source_[i] = 0.0;
        if (j < 0 || f.empty())
            continue;
        if (solid_.solid->detached(j)) // F = 0: no volume strain left to read
            continue;
        if (part.empty() || part[i] == rank) {
            const double volume = f[j].determinant();
            // S dH/dt = ... - alpha d(J - 1)/dt over the steps of this call.
            if (!rebase_[j])
                source_[i] = -biot_ * (volume - volume_seen_[i]) / (storage[i] * span);
            volume_seen_[i] = volume;
        }
        rebase_[j] = 0;
    }
    run_->set_source(source_);
}

// Undrained, S dH = -alpha dJ: the skeleton's volume change since the start raises (or lowers)
// the head by at most alpha |J - 1| / S; drainage only brings it back towards the given heads.
template <int Dim> void HydroCoupling<Dim>::guard(GuardFailure &failure) const {
    double undrained = 0.0;
    const auto f = solid_.solid->deformation();
    if (!source_.empty() && !f.empty()) {
        const auto &storage = model_->seepage->storage();
        for (Index i = 0; i < model_->particles.owned; ++i) {
            const Index j = solid_of_[i];
            if (j >= 0 && !solid_.solid->detached(j))
                undrained =
                    std::max(undrained, biot_ * std::abs(f[j].determinant() - 1.0) / storage[i]);
        }
    }
    check_heads(run_->head(), model_->particles.owned, head_bounds_.reach(undrained), failure);
    if (!failure.failed())
        return;
    const Index i = failure.particle; // a seepage particle: name the skeleton's
    failure.particle = solid_of_[i];
    if (failure.particle < 0)
        failure.what += fmt::format(" (seepage particle {}, flaw water)", i);
}

template <int Dim> void HydroCoupling<Dim>::push_skeleton() {
    const auto &seepage_particles = model_->particles;
    const auto head = run_->fresh_head(); // ghosts (and a distributed run's halo) current
    const auto own = own_seepage();
    ++pushes_;
    std::vector<double> p(head.size());
    for (std::size_t k = 0; k < head.size(); ++k)
        p[k] = water_unit_weight * head[k];
    // coupling.flaw_water: "traction" puts the pore pressure and the flaw water's face load
    // into the particle load; "pore_pressure" puts the rock's pore pressure into the stress the
    // skeleton's links carry (Eqs 13, 14, 27), and the flaw water acts through nothing else.
    const bool traction = sc_.coupling.flaw_traction;
    std::vector<Vec<Dim>> pore(seepage_particles.owned, Vec<Dim>::Zero());
    if (traction)
        pore_pressure_force(seepage_particles, model_->links, biot_, std::span<const double>(p),
                            std::span<const std::uint8_t>(water_), std::span<Vec<Dim>>(pore), own);
    else {
        pore_of_solid_.assign(load_.size(), 0.0);
        for (std::size_t j = 0; j < load_.size(); ++j)
            if (seepage_of_[j] >= 0)
                pore_of_solid_[j] = p[seepage_of_[j]];
        if (solid_distribution_) // the skeleton's halo may lie beyond the seepage's
            solid_distribution_->exchange(pore_of_solid_, 1);
        solid_pore_force_.resize(load_.size());
        const auto &solid = *solid_.solid;
        pore_pressure_link_force(solid_.particles, solid_.links, solid.rows(), biot_,
                                 std::span<const double>(pore_of_solid_),
                                 std::span<Vec<Dim>>(solid_pore_force_), solid.own());
    }
    const double w0 = CubicSpline<Dim>(sc_.horizon * sc_.spacing).value(0.0);
    ehm::seepage_force(seepage_particles, model_->links, w0, sc_.hydraulics.porosity,
                       std::span<const double>(model_->seepage->permeability()), head, {},
                       std::span<Vec<Dim>>(seepage_force_), seepage_distribution_.get());
    const bool osmotic = sc_.coupling.osmotic_force;
    solid_.solid->for_own([&](Index j) {
        const Index i = seepage_of_[j];
        // Platens have no pore water. A detached particle has no stiffness left to hold a
        // load, and would be driven out of the sample by it: it is a fragment in the crack
        // water, which moves with the water.
        load_[j] = i < 0 || solid_.solid->detached(Index(j))
                       ? Vec<Dim>::Zero()
                       : Vec<Dim>((traction ? pore[i] : solid_pore_force_[j]) +
                                  (osmotic ? seepage_force_[i] : Vec<Dim>::Zero()));
    });
    solid_.solid->set_particle_load(load_);
    // The peaks of this rank's particles (collect() takes them over every rank).
    const bool every = own.empty();
    const Index n = every ? seepage_particles.owned : static_cast<Index>(own.size());
    for (Index t = 0; t < n; ++t) {
        const Index i = every ? t : own[t];
        if (solid_of_[i] >= 0)
            pressure_peak_ = std::max(pressure_peak_, p[i]);
    }
    if (run_->steps() > 0) { // t = 0 holds the initial jump from the flaw to dry rock
        for (Index i : near_water_own_)
            force_peak_ = std::max(force_peak_, seepage_force_[i].norm());
        for (Index t = 0; t < n; ++t) {
            const Index i = every ? t : own[t];
            if (solid_of_[i] >= 0 && seepage_force_[i].norm() > force_max_) {
                force_max_ = seepage_force_[i].norm(), force_max_at_ = seepage_particles.position[i];
                force_max_push_ = pushes_, force_max_index_ = i;
            }
        }
    }
}

template <int Dim> double HydroCoupling<Dim>::pressure(Index j) const {
    const Index i = seepage_of_[j];
    return i < 0 ? 0.0 : water_unit_weight * run_->head()[i];
}

template <int Dim> Vec<Dim> HydroCoupling<Dim>::darcy(Index j) {
    const Index i = seepage_of_[j];
    return i < 0 ? Vec<Dim>::Zero() : Vec<Dim>(run_->darcy()[i]);
}

template <int Dim> Vec<Dim> HydroCoupling<Dim>::seepage_force(Index j) const {
    const Index i = seepage_of_[j];
    return i < 0 ? Vec<Dim>::Zero() : seepage_force_[i];
}

template <int Dim> double HydroCoupling<Dim>::permeability(Index j) const {
    const Index i = seepage_of_[j];
    return i < 0 ? 0.0 : model_->seepage->permeability()[i];
}

template <int Dim> void HydroCoupling<Dim>::register_fields(Registry &registry) {
    auto &f = registry.fields;
    run_->register_fields(f);
    f.keep("coupling_damage", damage_, kept_rows(seepage_distribution_.get()));
    f.keep_custom(
        "coupling_permeability",
        [this](io::CheckpointWriter &w) {
            const auto &kappa = model_->seepage->permeability();
            w.add<double>("coupling_permeability",
                          std::span<const double>(kappa.data(), model_->particles.owned));
        },
        [this](const io::CheckpointReader &r) {
            kappa_restored_.resize(model_->particles.owned);
            r.fill<double>("coupling_permeability", std::span<double>(kappa_restored_));
        });
    const auto seepage_rows = kept_rows(seepage_distribution_.get());
    f.keep<Dim, 1>("coupling_seepage_force", seepage_force_, seepage_rows);
    f.keep<Dim, 1>("coupling_load", load_, kept_rows(solid_distribution_));
    f.keep("coupling_volume_seen", volume_seen_, seepage_rows);
    f.keep("coupling_rebase", rebase_, kept_rows(solid_distribution_));
    f.keep_value("coupling_dt", dt_);
    f.keep_value("coupling_stable_times_rate", stable_times_rate_);
    f.keep_value("coupling_dt_smallest", dt_smallest_);
    f.keep_custom(
        "coupling_damage_stale",
        [this](io::CheckpointWriter &w) {
            w.add_value<int>("coupling_damage_stale", damage_stale_ ? 1 : 0);
        },
        [this](const io::CheckpointReader &r) {
            damage_stale_ = r.value<int>("coupling_damage_stale") != 0;
        });
    f.keep_value("coupling_pressure_peak", pressure_peak_);
    f.keep_value("coupling_force_peak", force_peak_);
    f.keep_value("coupling_force_max", force_max_);
    f.keep<Dim, 1>("coupling_force_max_at", std::span<Vec<Dim>>(&force_max_at_, 1));
    register_frame_fields(f);
}

template <int Dim> void HydroCoupling<Dim>::restored() {
    run_->restored();
    model_->seepage->set_permeability(kappa_restored_);
    run_->permeability_changed(); // the implicit operator of the restored permeability
    solid_.solid->set_particle_load(load_);
}

template <int Dim> void HydroCoupling<Dim>::register_frame_fields(FieldStore &store) {
    const Index n = solid_.particles.owned;
    store.add_frame_field("pressure", "pressure_Pa", 1, [this, n](auto &v) {
        fill_scalars(v, n, [&](Index i) { return pressure(i); });
    });
    store.add_frame_field("darcy_velocity", "darcy_velocity_m_per_s", 3, [this, n](auto &v) {
        fill_vectors<Dim>(v, n, [&](Index i) { return darcy(i); });
    });
    store.add_frame_field("osmotic_force", "osmotic_force_N_per_m3", 3, [this, n](auto &v) {
        fill_vectors<Dim>(v, n, [&](Index i) { return seepage_force(i); });
    });
    store.add_frame_field("permeability", "permeability_m_per_s", 1, [this, n](auto &v) {
        fill_scalars(v, n, [&](Index i) { return permeability(i); });
    });
}

template <int Dim> void HydroCoupling<Dim>::add_maps(FrameWriter<Dim> &writer) const {
    constexpr int up = Dim - 1;
    writer.add_map({"pressure", "pressure", "pore pressure (MPa)", "pressure_Pa", 0, 1e-6});
    writer.add_map(
        {"darcy_velocity", "darcy_speed", "Darcy speed (m/s)", "darcy_velocity_m_per_s", -1, 1.0});
    writer.add_map({"darcy_velocity", "darcy_vertical", "vertical Darcy velocity (m/s)",
                    "darcy_velocity_m_per_s", up, 1.0});
    writer.add_map({"osmotic_force", "osmotic_force", "osmotic force, magnitude (MN/m3)",
                    "osmotic_force_N_per_m3", -1, 1e-6});
}

template <int Dim> void HydroCoupling<Dim>::summary(nlohmann::json &j) const {
    const auto &run = *run_;
    j["pore_pressure_peak_Pa"] = pressure_peak_;
    j["osmotic_force_peak_N_per_m3"] = force_peak_;
    j["osmotic_force_max_N_per_m3"] = force_max_;
    j["osmotic_force_max_at_m"] =
        std::vector<double>(force_max_at_.data(), force_max_at_.data() + Dim);
    j["coupling"] = {{"biot_coefficient", biot_},
                     {"osmotic_force_applied", sc_.coupling.osmotic_force},
                     {"seepage_particles", model_->particles.owned},
                     {"reservoir_particles", model_->reservoirs},
                     {"near_flaw_particles", near_flaw_particles()},
                     {"seepage_steps", run.steps()},
                     {"seepage_time_s", run.time()},
                     {"seepage_dt_s", dt_},
                     {"smallest_seepage_dt_s", dt_smallest_},
                     {"stable_seepage_dt_s", run.stable_dt()},
                     {"integration", run.is_implicit() ? "implicit" : "explicit"},
                     {"linear_iterations", run.linear_iterations()},
                     {"seconds", seconds_}};
    if (run.is_implicit())
        j["coupling"]["linear_solver"] = run.linear_solver();
}

template class HydroCoupling<2>;
template class HydroCoupling<3>;

} // namespace ehm
