#include "ehm/setup/slot_setup.hpp"
#include "ehm/setup/seepage_setup.hpp"

#include "ehm/boundary/ghosts.hpp"

#include <fmt/format.h>

namespace ehm {

namespace {

// The lattice of domain.box (trimmed to whole cells, with a warning), the flaws' slots and
// the particles outside them.
template <int Dim> void fill_sample(const Scenario &sc, SeepageSample<Dim> &m) {
    Box<Dim> box;
    for (int d = 0; d < Dim; ++d)
        box.lo[d] = sc.box_lo[d], box.hi[d] = sc.box_hi[d];
    bool trimmed = false;
    m.lattice = make_lattice(box, sc.spacing, &trimmed);
    if (trimmed) {
        std::string hi;
        for (int d = 0; d < Dim; ++d)
            hi += fmt::format("{}{:.6g}", d ? ", " : "", m.lattice.box.hi[d]);
        m.warnings.push_back(
            fmt::format("domain.box is not a whole number of spacings: the sample is "
                        "trimmed to the last whole cell, upper corner [{}] m",
                        hi));
    }
    for (const auto &f : sc.flaws)
        m.slots.push_back(make_slot<Dim>(f, m.lattice.box));
    m.particles = fill_lattice(m.lattice, m.slots);
    if (m.particles.owned == 0)
        throw InputError(sc.flaws.empty() ? SourcePlace{sc.source, 1, 1} : sc.flaws.front().place,
                         "the flaws leave no particle in the sample (empty domain)");
}

// Walls: fixed-pressure edges get antisymmetric ghosts, the rest symmetric (no flow).
template <int Dim> WallConditions<Dim> hydraulic_walls(const Scenario &sc) {
    WallConditions<Dim> walls;
    for (std::size_t k = 0; k < sc.hydraulics.boundaries.size(); ++k) {
        const auto &b = sc.hydraulics.boundaries[k];
        if (!b.is_edge)
            continue;
        auto &slot = walls.head[edge_axis(b.edge, Dim)][edge_is_high(b.edge) ? 1 : 0];
        if (slot)
            throw InputError(
                b.place,
                fmt::format(
                    "hydraulics.boundaries.{}: edge '{}' is already held by an earlier entry", k,
                    edge_name(b.edge)));
        slot = b.pressure / water_unit_weight;
    }
    return walls;
}

// Fixed-pressure boxes of hydraulics.boundaries: reservoirs at their pressure.
template <int Dim> void hold_boundary_boxes(const Scenario &sc, SeepageSample<Dim> &m) {
    for (std::size_t b = 0; b < sc.hydraulics.boundaries.size(); ++b) {
        const auto &pb = sc.hydraulics.boundaries[b];
        if (pb.is_edge)
            continue;
        Box<Dim> region;
        for (int d = 0; d < Dim; ++d)
            region.lo[d] = pb.box_lo[d], region.hi[d] = pb.box_hi[d];
        Index held = 0;
        for (Index i = 0; i < m.particles.owned; ++i) {
            if (!region.contains(m.particles.position[i], 1e-12 * sc.spacing))
                continue;
            m.seepage->hold(i, pb.pressure / water_unit_weight);
            m.initial_head[i] = pb.pressure / water_unit_weight;
            ++held;
        }
        if (held == 0)
            throw InputError(
                pb.place, fmt::format("hydraulics.boundaries.{}: the box holds no particle centre "
                                      "(particles sit at lo + (i + 1/2) x spacing)",
                                      b));
    }
}

// Water-filled slots: reservoirs at the flaw's head, or rising from 0 along its ramp.
template <int Dim> void hold_flaw_water(const Scenario &sc, SeepageSample<Dim> &m) {
    for (std::size_t f = 0; f < m.slots.size(); ++f) {
        const auto &s = m.slots[f];
        if (!s.has_water)
            continue;
        Index held = 0;
        const double ramp = sc.flaws[f].water_ramp;
        for (Index i = 0; i < m.particles.owned; ++i) {
            if (!s.contains(m.particles.position[i]))
                continue;
            const double head = ramp > 0.0 ? 0.0 : s.head; // a ramp starts from 0
            m.seepage->hold(i, head);
            m.initial_head[i] = head;
            if (ramp > 0.0)
                m.ramped.push_back({i, s.head, ramp});
            ++held;
        }
        if (held == 0)
            throw InputError(sc.flaws[f].place,
                             fmt::format("flaws.{}: a water-filled flaw must contain particles; "
                                         "make it at least one spacing wide",
                                         f));
    }
}

} // namespace

template <int Dim> std::unique_ptr<SeepageSample<Dim>> build_seepage_sample(const Scenario &sc) {
    auto owner = std::make_unique<SeepageSample<Dim>>();
    SeepageSample<Dim> &m = *owner;
    fill_sample(sc, m);
    const double radius = sc.horizon * sc.spacing;
    add_mirror_ghosts(m.particles, m.lattice.box, hydraulic_walls<Dim>(sc), radius);

    m.links = build_links(m.particles, radius, m.slots, m.lattice.box);
    m.singular_corrections = correct_gradients(m.particles, m.links);
    m.damage.assign(m.particles.owned, 0.0);
    link_damage(m.particles, m.links, std::span<double>(m.damage));

    m.seepage = std::make_unique<SeepageModel<Dim>>(m.particles, m.links, sc.seepage.scheme);
    const PermeabilityLaw law{sc.hydraulics.permeability, damaged_permeability(sc.hydraulics),
                              sc.hydraulics.c1, sc.hydraulics.c2};
    std::vector<double> kappa(m.particles.owned);
    for (Index i = 0; i < m.particles.owned; ++i)
        kappa[i] = law(m.damage[i]);
    m.seepage->set_permeability(kappa);
    m.seepage->set_storage(std::vector<double>(m.particles.owned, sc.hydraulics.specific_storage));

    m.initial_head.assign(m.particles.size(), sc.hydraulics.initial_pressure / water_unit_weight);
    // Reservoirs: boundary boxes first, then water-filled slots (a slot wins where they overlap).
    hold_boundary_boxes(sc, m);
    hold_flaw_water(sc, m);
    for (auto h : m.seepage->fixed())
        m.reservoirs += h;
    return owner;
}

template std::unique_ptr<SeepageSample<2>> build_seepage_sample(const Scenario &);
template std::unique_ptr<SeepageSample<3>> build_seepage_sample(const Scenario &);

} // namespace ehm
