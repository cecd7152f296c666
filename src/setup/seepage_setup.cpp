#include "ehm/setup/slot_setup.hpp"
#include "ehm/setup/seepage_setup.hpp"

#include "ehm/boundary/ghosts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

namespace ehm {

std::optional<std::string> paper_scheme_warning(const Scenario &sc) {
    // Measured on the assembled operator: beside a cut line, a dry or a water-filled slot the
    // largest real part of its eigenvalues is 2e-4 to 3.4 kappa / (S dx^2), Brookshaw's 0.
    if (sc.seepage.scheme != SeepageScheme::Paper || sc.flaws.empty())
        return std::nullopt;
    return "seepage.scheme = \"paper\" with flaws: beside a flaw's faces the two-pass operator "
           "has modes that grow under explicit and implicit steps alike, so the heads may "
           "diverge (docs/developer.md); the default \"brookshaw\" has none";
}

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
    if (auto w = paper_scheme_warning(sc))
        m.warnings.push_back(*w);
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

template <int Dim> Box<Dim> region_of(const PressureBoundary &pb) {
    Box<Dim> region;
    for (int d = 0; d < Dim; ++d)
        region.lo[d] = pb.box_lo[d], region.hi[d] = pb.box_hi[d];
    return region;
}

// Fixed-pressure boxes of hydraulics.boundaries: reservoirs at their pressure. held_by[i] is
// the index of the box that holds particle i (-1: none).
template <int Dim>
void hold_boundary_boxes(const Scenario &sc, SeepageSample<Dim> &m, std::vector<int> &held_by) {
    held_by.assign(m.particles.owned, -1);
    for (std::size_t b = 0; b < sc.hydraulics.boundaries.size(); ++b) {
        const auto &pb = sc.hydraulics.boundaries[b];
        if (pb.is_edge)
            continue;
        const Box<Dim> region = region_of<Dim>(pb);
        Index held = 0;
        for (Index i = 0; i < m.particles.owned; ++i) {
            if (!region.contains(m.particles.position[i], 1e-12 * sc.spacing))
                continue;
            m.seepage->hold(i, pb.pressure / water_unit_weight);
            m.initial_head[i] = pb.pressure / water_unit_weight;
            held_by[i] = static_cast<int>(b);
            ++held;
        }
        if (held == 0)
            throw InputError(
                pb.place, fmt::format("hydraulics.boundaries.{}: the box holds no particle centre "
                                      "(particles sit at lo + (i + 1/2) x spacing)",
                                      b));
    }
}

// Water-filled slots: reservoirs at the flaw's head, or rising from 0 along its ramp; a slot
// takes its particles from any box that held them.
template <int Dim>
void hold_flaw_water(const Scenario &sc, SeepageSample<Dim> &m, std::vector<int> &held_by) {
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
            held_by[i] = -1;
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

// Where the segment a -> b first enters the box, as a fraction of its length (slab method);
// nullopt when it misses the box.
template <int Dim>
std::optional<double> entry_fraction(const Box<Dim> &box, const Vec<Dim> &a, const Vec<Dim> &b) {
    double enter = 0.0, leave = 1.0;
    for (int d = 0; d < Dim; ++d) {
        const double step = b[d] - a[d];
        if (step == 0.0) {
            if (a[d] < box.lo[d] || a[d] > box.hi[d])
                return std::nullopt;
            continue;
        }
        double t0 = (box.lo[d] - a[d]) / step, t1 = (box.hi[d] - a[d]) / step;
        if (t0 > t1)
            std::swap(t0, t1);
        enter = std::max(enter, t0);
        leave = std::min(leave, t1);
    }
    if (enter > leave)
        return std::nullopt;
    return enter;
}

// Brookshaw's scheme holds a box's pressure at the box's faces (docs/model.md, Boundaries):
// every link from a free particle to a particle held by a box, or to its no-flow mirror
// image, has its held head placed where the link first enters the held region: the box, or
// for an image, the box or any of its mirror images across the walls that made the ghost (a
// box against a wall continues through it). The fraction is floored at 0.1 (a free particle
// closer than a tenth of the link to the face) to bound the operator.
template <int Dim>
void hold_boxes_at_their_faces(const Scenario &sc, SeepageSample<Dim> &m,
                               const std::vector<int> &held_by) {
    const auto &p = m.particles;
    const auto &L = m.links;
    for (Index i = 0; i < p.owned; ++i) {
        if (held_by[i] >= 0 || m.seepage->fixed()[i])
            continue;
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Index j = L.partner[k];
            const Index source = p.source_of(j);
            if (held_by[source] < 0)
                continue;
            std::uint8_t flip = 0;
            if (j >= p.owned) {
                const auto &g = p.ghost[j - p.owned];
                if (g.sign != 1.0 || g.offset != 0.0)
                    continue; // the image across a held edge does not carry the box's head
                flip = g.flip;
            }
            const auto box = region_of<Dim>(sc.hydraulics.boundaries[held_by[source]]);
            double s = 1.0;
            for (unsigned images = 0; images < (1u << Dim); ++images) {
                if (images & ~flip)
                    continue; // reflect only across the ghost's walls
                Box<Dim> image = box;
                for (int d = 0; d < Dim; ++d)
                    if (images & (1u << d)) {
                        const double wall = 0.5 * (p.position[j][d] + p.position[source][d]);
                        image.lo[d] = 2.0 * wall - box.hi[d];
                        image.hi[d] = 2.0 * wall - box.lo[d];
                    }
                if (const auto t = entry_fraction(image, p.position[i], p.position[j]))
                    s = std::min(s, *t);
            }
            if (s < 1.0)
                m.seepage->hold_at_crossing(k, std::max(s, 0.1));
        }
    }
}

} // namespace

template <int Dim> std::unique_ptr<SeepageSample<Dim>> build_seepage_sample(const Scenario &sc) {
    auto owner = std::make_unique<SeepageSample<Dim>>();
    SeepageSample<Dim> &m = *owner;
    fill_sample(sc, m);
    const double radius = sc.horizon * sc.spacing;
    add_mirror_ghosts(m.particles, m.lattice.box, hydraulic_walls<Dim>(sc), radius);

    // The kernel values only where a coupled run averages with them every step.
    m.links = build_links(m.particles, radius, m.slots, m.lattice.box, sc.coupled());
    m.singular_corrections = correct_gradients(m.particles, m.links, m.lattice.spacing);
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
    std::vector<int> held_by;
    hold_boundary_boxes(sc, m, held_by);
    hold_flaw_water(sc, m, held_by);
    if (sc.seepage.scheme == SeepageScheme::Brookshaw)
        hold_boxes_at_their_faces(sc, m, held_by);
    for (auto h : m.seepage->fixed())
        m.reservoirs += h;
    return owner;
}

template std::unique_ptr<SeepageSample<2>> build_seepage_sample(const Scenario &);
template std::unique_ptr<SeepageSample<3>> build_seepage_sample(const Scenario &);

} // namespace ehm
