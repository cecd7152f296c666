#include "ehm/setup/slot_setup.hpp"
#include "ehm/setup/solid_setup.hpp"

#include "ehm/fracture/weibull.hpp"
#include "ehm/links/kernel.hpp"

#include <algorithm>
#include <limits>

#include <cmath>
#include <fmt/format.h>

namespace ehm {

namespace {

// Per rock particle strengths: the means, or Weibull draws keyed by the lattice cell.
template <int Dim>
std::unique_ptr<LinkFracture<Dim>> make_fracture(const Scenario &sc, SolidSetup<Dim> &s) {
    const Index n = s.particles.owned;
    const double t_mean = sc.material.tensile_strength.value_or(0.0);
    const double c_mean = sc.material.cohesion.value_or(0.0);
    std::vector<double> tensile(n, t_mean), cohesion(n, c_mean);
    std::vector<std::uint8_t> breakable(n, 0);
    for (Index i = 0; i < n; ++i)
        breakable[i] = s.kind[i] == SolidKind::Rock;
    if (sc.material.weibull_shape) {
        const auto wt = Weibull::with_mean(t_mean, *sc.material.weibull_shape);
        const auto wc = Weibull::with_mean(c_mean, *sc.material.weibull_shape);
        const std::uint64_t seed = sc.material.weibull_seed;
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            std::uint64_t cell = 0;
            for (int d = Dim - 1; d >= 0; --d)
                cell = (cell << 21) | static_cast<std::uint64_t>(s.particles.cell[i][d]);
            tensile[i] = wt.quantile(uniform_open(seed, cell, 1));
            cohesion[i] = wc.quantile(uniform_open(seed, cell, 2));
        }
    }
    return std::make_unique<LinkFracture<Dim>>(
        s.particles, s.links, std::move(tensile), std::move(cohesion), std::move(breakable),
        FailureCriteria::with_friction_angle(sc.material.friction_angle, sc.damage.tension,
                                             sc.damage.shear));
}

// The contact of broken links: every rock particle is eligible; the links cut only by closed
// (zero-width) flaws are contacts from the start. Made when fracture can break links or a
// closed flaw cuts some, and for contact platens (whose particles are then eligible too: their
// links to the rock are the platen contacts, and links to a platen never break).
template <int Dim> void make_contact(const Scenario &sc, SolidSetup<Dim> &s) {
    const bool platens = !s.platen_cuts.empty();
    if (!sc.damage.contact && !platens)
        return;
    const Index n = s.particles.owned;
    std::vector<std::uint8_t> eligible(n, 0);
    for (Index i = 0; i < n; ++i)
        eligible[i] = platens || s.kind[i] == SolidKind::Rock;
    std::vector<std::pair<LinkIndex, Vec<Dim>>> closed_cuts; // with the flaw's normal
    for (Index i = 0; i < (sc.damage.contact ? n : 0); ++i)
        for (LinkIndex k = s.links.offset[i]; k < s.links.offset[i + 1]; ++k) {
            const Index j = s.links.partner[k];
            if (j >= n || s.links.factor[k] != 0.0)
                continue;
            const Slot<Dim> *cut = nullptr;
            bool open = false;
            for (const auto &slot : s.slots)
                if (slot.crosses(s.particles.position[i], s.particles.position[j])) {
                    cut = &slot;
                    open = open || slot.circle || slot.half[1] > 0.0;
                }
            if (cut && !open)
                closed_cuts.emplace_back(k, cut->axes.col(1));
        }
    if (!sc.damage.enabled && closed_cuts.empty() && !platens)
        return;
    const auto &law = s.solid->parameters().law;
    ContactParameters params;
    params.shear_ratio = sc.damage.contact_shear_ratio;
    params.friction = std::tan(sc.damage.contact_friction.value_or(sc.material.friction_angle));
    params.platen_friction = std::tan(sc.platens.friction_angle);
    params.cracks = sc.damage.contact;
    params.kappa = contact_kappa<Dim>(s.particles, s.links, eligible,
                                      sc.damage.contact_modulus.value_or(law.p_wave_modulus()),
                                      SolidSetup<Dim>::up());
    s.contact = std::make_unique<LinkContact<Dim>>(s.particles, s.links, std::move(eligible), params);
    for (const auto &[k, normal] : closed_cuts)
        s.contact->enable(k, normal);
    const Vec<Dim> face = Vec<Dim>::Unit(SolidSetup<Dim>::up());
    for (LinkIndex k : s.platen_cuts)
        s.contact->enable_platen(k, face);
    s.solid->set_contact(s.contact.get());
}

// The sample's lattice extended by the platen layers, and the flaws' slots (dry: the skeleton
// has no particles in a flaw; its water lives in the seepage model, hydro_coupling.hpp).
template <int Dim> void make_lattice_and_slots(const Scenario &sc, SolidSetup<Dim> &s) {
    constexpr int up = SolidSetup<Dim>::up();
    Box<Dim> box;
    for (int d = 0; d < Dim; ++d)
        box.lo[d] = sc.box_lo[d], box.hi[d] = sc.box_hi[d];
    bool trimmed = false;
    const auto sample_lattice = make_lattice(box, sc.spacing, &trimmed);
    if (trimmed)
        s.warnings.push_back("domain.box is not a whole number of spacings: the sample is trimmed "
                             "to the last whole cell");
    s.sample = sample_lattice.box;
    if (sc.coupled() && sc.coupling.biot_source && sc.coupling.osmotic_force)
        s.warnings.push_back("coupling.biot_source with coupling.osmotic_force: in Biot's form "
                             "-alpha grad p is the water's whole push, and Eq 16 adds n^2 / "
                             "alpha of it again (docs/model.md); set osmotic_force = false for "
                             "Biot's equations");
    Box<Dim> extended = s.sample;
    if (sc.platens.any()) {
        s.platen_layers = static_cast<int>(std::ceil(sc.horizon - 1e-9));
        s.bottom_platen = sc.platens.bottom.has_value();
        if (sc.platens.bottom)
            extended.lo[up] -= s.platen_layers * sc.spacing;
        if (sc.platens.top)
            extended.hi[up] += s.platen_layers * sc.spacing;
    }
    s.lattice = make_lattice(extended, sc.spacing);
    for (std::size_t k = 0; k < sc.flaws.size(); ++k) {
        s.slots.push_back(make_slot<Dim>(sc.flaws[k], s.sample));
        s.slots.back().has_water = false;
        // A flaw that reaches beyond the loading faces would cut into the platens.
        const auto &slot = s.slots.back();
        double reach = 0.0; // extent of the slot along the loading axis from its centre
        if (slot.circle)
            reach = slot.half[0];
        else
            for (int a = 0; a < Dim; ++a)
                reach += slot.half[a] * std::abs(slot.axes(up, a));
        const bool into_top =
            sc.platens.top && slot.center[up] + reach > s.sample.hi[up] + 1e-9 * sc.spacing;
        const bool into_bottom =
            sc.platens.bottom && slot.center[up] - reach < s.sample.lo[up] - 1e-9 * sc.spacing;
        if (into_top || into_bottom)
            throw InputError(sc.flaws[k].place,
                             fmt::format("flaws.{}: the flaw reaches beyond the sample's {} {}, "
                                         "into the platen",
                                         k, into_top ? "top" : "bottom",
                                         Dim == 2 ? "edge" : "face"));
    }
}

// Links (paper Fig 12: with damage.links = "nearest", only the nearest ring interacts
// mechanically), the initial damage and the particles' kinds.
template <int Dim> void make_links_and_kinds(const Scenario &sc, SolidSetup<Dim> &s) {
    constexpr int up = SolidSetup<Dim>::up();
    const double radius = sc.horizon * sc.spacing;
    s.links = build_links(s.particles, radius, s.slots, s.lattice.box, false);
    s.cut_links = std::count(s.links.factor.begin(), s.links.factor.end(), 0.0);
    s.damage_length = std::numeric_limits<double>::infinity();
    if (sc.damage.enabled && sc.damage.nearest) {
        s.damage_length = 1.5 * sc.spacing;
        for (Index i = 0; i < s.particles.owned; ++i)
            for (LinkIndex k = s.links.offset[i]; k < s.links.offset[i + 1]; ++k)
                if (reference_vector(s.particles, s.links, i, k).norm() > s.damage_length)
                    s.links.factor[k] = 0;
    }
    s.kind.assign(s.particles.owned, SolidKind::Rock);
    for (Index i = 0; i < s.particles.owned; ++i) {
        const double z = s.particles.position[i][up];
        if (z > s.sample.hi[up])
            s.kind[i] = SolidKind::TopPlaten;
        else if (z < s.sample.lo[up])
            s.kind[i] = SolidKind::BottomPlaten;
        else
            ++s.rock_particles;
    }
    if (sc.platens.contact && sc.platens.any()) {
        // Contact platens: the mechanical rock-platen links leave the TLSPH sums (the rock's end
        // rows become free surfaces, the platen rows move rigidly, F = I) and press as contacts.
        s.body.assign(s.particles.owned, 0);
        for (Index i = 0; i < s.particles.owned; ++i)
            s.body[i] = s.kind[i] != SolidKind::Rock;
        for (Index i = 0; i < s.particles.owned; ++i)
            for (LinkIndex k = s.links.offset[i]; k < s.links.offset[i + 1]; ++k) {
                const Index j = s.links.partner[k];
                if (j >= s.particles.owned || s.body[j] == s.body[i] || s.links.factor[k] == 0.0)
                    continue;
                s.links.factor[k] = 0.0;
                s.platen_cuts.push_back(k);
            }
    }
    s.damage.assign(s.particles.owned, 0.0);
    link_damage(s.particles, s.links, std::span<double>(s.damage), s.damage_length,
                std::span<const std::uint8_t>(s.body));
    if (s.rock_particles == 0)
        throw InputError(sc.flaws.empty() ? SourcePlace{sc.source, 1, 1} : sc.flaws.front().place,
                         "the flaws leave no particle in the sample (empty domain)");
}

template <int Dim> SolidParameters solid_parameters(const Scenario &sc) {
    const double radius = sc.horizon * sc.spacing;
    SolidParameters params;
    params.density = sc.material.density;
    params.young = sc.material.young;
    params.law =
        LinearElastic::from_young(sc.material.young, sc.material.poisson, Dim,
                                  sc.mechanics.plane_stress ? Plane::Stress : Plane::Strain);
    params.viscosity.alpha = sc.mechanics.alpha;
    params.viscosity.beta = sc.mechanics.beta;
    params.viscosity.smoothing = 0.5 * radius;
    params.viscosity.sound_speed =
        std::sqrt(4.0 * params.law.shear / (3.0 * params.density)); // Eq 19, paper
    params.viscosity.density = params.density;
    params.hourglass = sc.mechanics.hourglass;
    params.damping = sc.mechanics.damping;
    params.kernel_at_zero = CubicSpline<Dim>(radius).value(0.0);
    return params;
}

// Body force, initial velocity, fixed boxes (loading.fixed) and the platens' velocities.
template <int Dim> void set_loading(const Scenario &sc, SolidSetup<Dim> &s) {
    constexpr int up = SolidSetup<Dim>::up();
    Vec<Dim> body, v0;
    for (int d = 0; d < Dim; ++d)
        body[d] = sc.body_force[d], v0[d] = sc.initial_velocity[d];
    s.solid->set_body_force(body);
    for (Index i = 0; i < s.particles.owned; ++i)
        if (s.kind[i] == SolidKind::Rock)
            s.solid->velocity()[i] = v0;
    for (std::size_t k = 0; k < sc.supports.size(); ++k) {
        const auto &sup = sc.supports[k];
        Box<Dim> region;
        for (int d = 0; d < Dim; ++d)
            region.lo[d] = sup.lo[d], region.hi[d] = sup.hi[d];
        Index held = 0;
        for (Index i = 0; i < s.particles.owned; ++i)
            if (s.kind[i] == SolidKind::Rock &&
                region.contains(s.particles.position[i], 1e-12 * sc.spacing))
                s.solid->prescribe(i, sup.mask, Vec<Dim>::Zero()), ++held;
        if (held == 0)
            throw InputError(sup.place,
                             fmt::format("loading.fixed.{}: the box holds no particle centre", k));
    }
    const auto lateral =
        static_cast<std::uint8_t>(sc.platens.lateral_fixed ? ((1u << Dim) - 1) & ~(1u << up) : 0u);
    for (Index i = 0; i < s.particles.owned; ++i) {
        if (s.kind[i] == SolidKind::Rock)
            continue;
        Vec<Dim> v = Vec<Dim>::Zero();
        v[up] = s.kind[i] == SolidKind::TopPlaten ? *sc.platens.top : *sc.platens.bottom;
        s.solid->prescribe(i, static_cast<std::uint8_t>(lateral | (1u << up)), v);
    }
}

} // namespace

template <int Dim> std::unique_ptr<SolidSetup<Dim>> build_solid(const Scenario &sc) {
    auto owner = std::make_unique<SolidSetup<Dim>>();
    auto &s = *owner;
    make_lattice_and_slots(sc, s);
    s.particles = fill_lattice(s.lattice, s.slots);
    make_links_and_kinds(sc, s);
    auto params = solid_parameters<Dim>(sc);
    params.lattice_spacing = s.lattice.spacing; // the rows are shared along the lattice
    s.solid = std::make_unique<SolidModel<Dim>>(s.particles, s.links, params);
    set_loading(sc, s);
    if (sc.damage.enabled)
        s.fracture = make_fracture(sc, s);
    make_contact(sc, s);
    return owner;
}

template std::unique_ptr<SolidSetup<2>> build_solid(const Scenario &);
template std::unique_ptr<SolidSetup<3>> build_solid(const Scenario &);

} // namespace ehm
