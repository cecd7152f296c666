#include "ehm/config/scenario.hpp"

#include "ehm/config/document.hpp"
#include "ehm/config/schema.hpp"
#include "ehm/config/units.hpp"
#include "ehm/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <tuple>

namespace ehm {
namespace {

SourcePlace place_of(const toml::node &n) {
    const auto &src = n.source();
    return {src.path ? *src.path : std::string(), static_cast<int>(src.begin.line),
            static_cast<int>(src.begin.column)};
}

// After validate_document() every value has the right type and unit, so these only convert.
double si(const toml::node &n) {
    if (auto i = n.as_integer())
        return static_cast<double>(i->get());
    if (auto f = n.as_floating_point())
        return f->get();
    return parse_quantity(n.as_string()->get())->si;
}

// A QuantityRamp key: a quantity, or { value, ramp } (ramp 0 when absent).
std::pair<double, double> quantity_ramp(const toml::node &n) {
    if (const auto *t = n.as_table())
        return {si(*t->get("value")), t->contains("ramp") ? si(*t->get("ramp")) : 0.0};
    return {si(n), 0.0};
}

Point3 point(const toml::node &n) {
    Point3 p{};
    const auto &a = *n.as_array();
    for (std::size_t k = 0; k < a.size() && k < 3; ++k)
        p[k] = si(*a.get(k));
    return p;
}

// The value of the key at schema path `path` ("domain.horizon", "flaws[].width") from `t`, the
// table that holds it, or the schema's default where `t` does not give it: a default is
// written once, in schema_keys.cpp, and what runs is what scenario.resolved.toml echoes.
// Only for keys that have a default.
const toml::node &value_of(const toml::table &t, std::string_view path) {
    const auto dot = path.rfind('.');
    if (const auto *n = t.get(dot == std::string_view::npos ? path : path.substr(dot + 1)))
        return *n;
    const auto *fallback = key_default(path);
    if (!fallback)
        throw std::logic_error(fmt::format("schema key '{}' has no default", path));
    return *fallback;
}
double number_of(const toml::table &t, std::string_view path) {
    return si(value_of(t, path));
}
long integer_of(const toml::table &t, std::string_view path) {
    return value_of(t, path).as_integer()->get();
}
bool flag_of(const toml::table &t, std::string_view path) {
    return value_of(t, path).as_boolean()->get();
}
const std::string &text_of(const toml::table &t, std::string_view path) {
    return value_of(t, path).as_string()->get();
}
// The place to name in an error about key `leaf` of `t`: the key where given, else its table.
const toml::node &given_or(const toml::table &t, std::string_view leaf) {
    const auto *n = t.get(leaf);
    return n ? *n : static_cast<const toml::node &>(t);
}

const toml::table &sub(const toml::table &t, std::string_view key) {
    static const toml::table empty;
    const auto *n = t.get(key);
    return n && n->is_table() ? *n->as_table() : empty;
}

Edge parse_edge(std::string_view s) {
    if (s == "left")
        return Edge::Left;
    if (s == "right")
        return Edge::Right;
    if (s == "bottom")
        return Edge::Bottom;
    if (s == "top")
        return Edge::Top;
    if (s == "front")
        return Edge::Front;
    return Edge::Back;
}

void check_box_inside(const Scenario &sc, const Point3 &lo, const Point3 &hi,
                      const toml::node &node, const std::string &key) {
    const double tol = 1e-9 * sc.spacing;
    for (int d = 0; d < sc.dimension; ++d) {
        if (lo[d] >= hi[d])
            throw InputError(
                place_of(node),
                fmt::format("key '{}': lower corner must be below the upper corner on axis {}", key,
                            d));
        if (lo[d] < sc.box_lo[d] - tol || hi[d] > sc.box_hi[d] + tol)
            throw InputError(
                place_of(node),
                fmt::format(
                    "key '{}': the region [{}, {}] m on axis {} lies outside the sample [{}, {}] m",
                    key, lo[d], hi[d], d, sc.box_lo[d], sc.box_hi[d]));
    }
}

void check_point_inside(const Scenario &sc, const Point3 &p, const toml::node &node,
                        const std::string &key) {
    const double tol = 1e-9 * sc.spacing;
    for (int d = 0; d < sc.dimension; ++d)
        if (p[d] < sc.box_lo[d] - tol || p[d] > sc.box_hi[d] + tol)
            throw InputError(place_of(node),
                             fmt::format("key '{}': the point lies outside the sample on axis {} "
                                         "({} m not in [{}, {}] m)",
                                         key, d, p[d], sc.box_lo[d], sc.box_hi[d]));
}

void read_domain(Scenario &sc, const toml::table &doc) {
    const auto &dom = sub(doc, "domain");
    const auto &box = *dom.get("box")->as_array();
    sc.box_lo = point(*box.get(0));
    sc.box_hi = point(*box.get(1));
    sc.spacing = si(*dom.get("spacing"));
    sc.spacing_place = place_of(*dom.get("spacing"));
    sc.horizon = number_of(dom, "domain.horizon");
    for (int d = 0; d < sc.dimension; ++d)
        if (sc.box_hi[d] - sc.box_lo[d] < sc.spacing)
            throw InputError(place_of(*dom.get("box")),
                             fmt::format("key 'domain.box': the sample is thinner than one spacing "
                                         "on axis {} (empty domain)",
                                         d));
    if (sc.horizon <= 1.0)
        throw InputError(
            place_of(given_or(dom, "horizon")),
            fmt::format(
                "key 'domain.horizon': must exceed 1 spacing (got {}); 3.015 is the paper's value",
                sc.horizon));
    if (sc.horizon > 10.0)
        throw InputError(
            place_of(given_or(dom, "horizon")),
            fmt::format("key 'domain.horizon': {} spacings is more than the supported 10",
                        sc.horizon));
}

void read_hydraulics(Scenario &sc, const toml::table &doc) {
    if (!doc.contains("hydraulics"))
        return;
    sc.has_hydraulics = true;
    const auto &hy = sub(doc, "hydraulics");
    auto &h = sc.hydraulics;
    h.rock_compressibility = number_of(hy, "hydraulics.rock_compressibility");
    h.water_compressibility = number_of(hy, "hydraulics.water_compressibility");
    h.porosity = number_of(hy, "hydraulics.porosity");
    h.initial_pressure = number_of(hy, "hydraulics.initial_pressure");
    h.aperture = number_of(hy, "hydraulics.aperture");
    h.viscosity = number_of(hy, "hydraulics.viscosity");
    h.biot = number_of(hy, "hydraulics.biot_coefficient");

    const auto &storage = value_of(hy, "hydraulics.specific_storage");
    if (!(storage.is_string() && storage.as_string()->get() == "auto")) {
        h.specific_storage = si(storage);
    } else {
        h.specific_storage =
            water_unit_weight * (h.rock_compressibility + h.porosity * h.water_compressibility);
        if (h.specific_storage <= 0)
            throw InputError(place_of(given_or(hy, "specific_storage")),
                             "key 'hydraulics.specific_storage': \"auto\" gives S = 0; give "
                             "compressibilities or a value");
    }
    const auto *perm = hy.get("permeability");
    if (perm->is_string() && perm->as_string()->get() == "auto") {
        // Eq 5: kappa_s = gamma_w lambda b0^3 / (24 eta)
        const double lambda = number_of(hy, "hydraulics.flaw_density");
        h.permeability =
            water_unit_weight * lambda * std::pow(h.aperture, 3) / (24.0 * h.viscosity);
        if (h.permeability <= 0)
            throw InputError(
                place_of(*perm),
                "key 'hydraulics.permeability': \"auto\" needs flaw_density > 0 and aperture > 0");
    } else {
        h.permeability = si(*perm);
    }
    {
        const auto &a = *value_of(hy, "hydraulics.damage_thresholds").as_array();
        if (a.size() != 2 || si(*a.get(0)) < 0 || si(*a.get(1)) <= si(*a.get(0)) ||
            si(*a.get(1)) > 1)
            throw InputError(
                place_of(given_or(hy, "damage_thresholds")),
                "key 'hydraulics.damage_thresholds': expected [c1, c2] with 0 <= c1 < c2 <= 1");
        h.c1 = si(*a.get(0));
        h.c2 = si(*a.get(1));
    }
    if (const auto *bs = hy.get("boundaries")) {
        const auto &arr = *bs->as_array();
        for (std::size_t k = 0; k < arr.size(); ++k) {
            const auto &b = *arr.get(k)->as_table();
            const auto &where = *b.get("where")->as_table();
            const std::string key = fmt::format("hydraulics.boundaries.{}.where", k);
            PressureBoundary pb;
            pb.place = place_of(b);
            pb.pressure = si(*b.get("pressure"));
            const bool has_box = where.contains("box"), has_edge = where.contains("edge");
            if (has_box == has_edge)
                throw InputError(place_of(where),
                                 fmt::format("key '{}': give exactly one of 'box' or 'edge'", key));
            if (has_edge) {
                pb.is_edge = true;
                const auto name = where.get("edge")->as_string()->get();
                pb.edge = parse_edge(name);
                if (sc.dimension == 2 && (pb.edge == Edge::Front || pb.edge == Edge::Back))
                    throw InputError(
                        place_of(*where.get("edge")),
                        fmt::format("key '{}.edge': '{}' exists only in 3D", key, name));
            } else {
                const auto &box = *where.get("box")->as_array();
                pb.box_lo = point(*box.get(0));
                pb.box_hi = point(*box.get(1));
                check_box_inside(sc, pb.box_lo, pb.box_hi, *where.get("box"), key + ".box");
            }
            h.boundaries.push_back(pb);
        }
    }
}

void read_solid(Scenario &sc, const toml::table &doc) {
    if (!doc.contains("material")) {
        for (const char *key : {"mechanics", "loading", "damage"})
            if (const auto *t = doc.get(key))
                throw InputError(place_of(*t),
                                 fmt::format("table '{}' needs a [material] table", key));
        return;
    }
    sc.has_material = true;
    const auto &mat = sub(doc, "material");
    sc.material.density = si(*mat.get("density"));
    sc.material.young = si(*mat.get("young_modulus"));
    sc.material.poisson = si(*mat.get("poisson_ratio"));
    if (!(sc.material.poisson > -1.0 && sc.material.poisson < 0.5))
        throw InputError(place_of(*mat.get("poisson_ratio")),
                         fmt::format("key 'material.poisson_ratio': must lie in (-1, 0.5), got {}",
                                     sc.material.poisson));
    if (const auto *t = mat.get("tensile_strength"))
        sc.material.tensile_strength = si(*t);
    if (const auto *c = mat.get("cohesion"))
        sc.material.cohesion = si(*c);
    sc.material.friction_angle = number_of(mat, "material.friction_angle");
    if (const auto *phi = mat.get("friction_angle"); phi && sc.material.friction_angle >= 1.5707963)
        throw InputError(place_of(*phi), "key 'material.friction_angle': must be below 90 deg");
    sc.material.weibull_seed =
        static_cast<unsigned long>(integer_of(sub(mat, "weibull"), "material.weibull.seed"));
    if (const auto *w = mat.get("weibull")) {
        const auto &wt = *w->as_table();
        sc.material.weibull_shape = si(*wt.get("shape"));
        if (!sc.material.tensile_strength && !sc.material.cohesion)
            throw InputError(place_of(*w), "table 'material.weibull': there is no tensile_strength "
                                           "or cohesion to draw");
    }
    // The crack analysis and the failure criteria read these with or without a [damage] table.
    const auto &dmg = sub(doc, "damage");
    sc.damage.nearest = text_of(dmg, "damage.links") == "nearest";
    sc.damage.tension = sc.damage.shear = false;
    for (const auto &c : *value_of(dmg, "damage.criteria").as_array()) {
        const auto &name = c.as_string()->get();
        (name == "tension" ? sc.damage.tension : sc.damage.shear) = true;
    }
    sc.damage.tip_radius = number_of(dmg, "damage.tip_radius");
    sc.damage.initiation_links = integer_of(dmg, "damage.initiation_links");
    if (const auto *d = doc.get("damage")) {
        const auto &dt = *d->as_table();
        sc.damage.enabled = true;
        if (!sc.damage.tension && !sc.damage.shear)
            throw InputError(place_of(given_or(dt, "criteria")),
                             "key 'damage.criteria': name at least one of tension, shear");
        const toml::node &where = given_or(dt, "criteria");
        if (sc.damage.tension && !sc.material.tensile_strength)
            throw InputError(place_of(where), "the tension criterion needs "
                                              "'material.tensile_strength'");
        if (sc.damage.shear && !sc.material.cohesion)
            throw InputError(place_of(where), "the shear criterion needs 'material.cohesion'");
    }
    const auto &mech = sub(doc, "mechanics");
    sc.mechanics.plane_stress = text_of(mech, "mechanics.plane") == "stress";
    if (const auto *plane = mech.get("plane"); plane && sc.dimension == 3)
        throw InputError(place_of(*plane), "key 'mechanics.plane': only for dimension = 2");
    const auto &av = sub(mech, "artificial_viscosity");
    sc.mechanics.alpha = number_of(av, "mechanics.artificial_viscosity.alpha");
    sc.mechanics.beta = number_of(av, "mechanics.artificial_viscosity.beta");
    sc.mechanics.hourglass = number_of(mech, "mechanics.hourglass");
    sc.mechanics.damping = number_of(mech, "mechanics.damping");
    if (const auto *dt = mech.get("dt"))
        sc.mechanics.dt = si(*dt), sc.mechanics.dt_place = place_of(*dt);
    const auto &loading = sub(doc, "loading");
    if (const auto *v = loading.get("initial_velocity"))
        sc.initial_velocity = point(*v);
    if (const auto *b = loading.get("body_force"))
        sc.body_force = point(*b);
    if (const auto *fx = loading.get("fixed")) {
        const auto &arr = *fx->as_array();
        for (std::size_t k = 0; k < arr.size(); ++k) {
            const auto &t = *arr.get(k)->as_table();
            Scenario::Support support;
            support.place = place_of(t);
            const auto &box = *t.get("box")->as_array();
            support.lo = point(*box.get(0));
            support.hi = point(*box.get(1));
            check_box_inside(sc, support.lo, support.hi, *t.get("box"),
                             fmt::format("loading.fixed.{}.box", k));
            const std::string &which = text_of(t, "loading.fixed[].components");
            if (which == "z" && sc.dimension == 2)
                throw InputError(place_of(given_or(t, "components")),
                                 fmt::format("key 'loading.fixed.{}.components': no z in 2D", k));
            support.mask = which == "all" ? static_cast<std::uint8_t>((1u << sc.dimension) - 1)
                                          : static_cast<std::uint8_t>(1u << (which == "x"   ? 0
                                                                             : which == "y" ? 1
                                                                                            : 2));
            sc.supports.push_back(support);
        }
    }
    if (const auto *tr = loading.get("tractions")) {
        const auto &arr = *tr->as_array();
        for (std::size_t k = 0; k < arr.size(); ++k) {
            const auto &t = *arr.get(k)->as_table();
            Scenario::Traction traction;
            traction.place = place_of(t);
            const auto &edge = *t.get("edge");
            traction.edge = parse_edge(edge.as_string()->get());
            if (sc.dimension == 2 && (traction.edge == Edge::Front || traction.edge == Edge::Back))
                throw InputError(place_of(edge),
                                 fmt::format("key 'loading.tractions.{}.edge': '{}' exists only "
                                             "in 3D",
                                             k, edge.as_string()->get()));
            for (const auto &other : sc.tractions)
                if (other.edge == traction.edge)
                    throw InputError(place_of(edge),
                                     fmt::format("key 'loading.tractions.{}.edge': the {} edge "
                                                 "is loaded twice",
                                                 k, edge_name(traction.edge)));
            traction.edge_place = place_of(edge);
            std::tie(traction.pressure, traction.ramp) = quantity_ramp(*t.get("pressure"));
            sc.tractions.push_back(traction);
        }
    }
    const auto &pl = sub(loading, "platens");
    if (const auto *t = pl.get("top"))
        sc.platens.top = si(*t);
    if (const auto *b = pl.get("bottom"))
        sc.platens.bottom = si(*b);
    sc.platens.lateral_fixed = text_of(pl, "loading.platens.lateral") == "fixed";
    sc.platens.ramp = number_of(pl, "loading.platens.ramp");
    if (sc.platens.any()) {
        // A platen that is named without a velocity does not exist; one without the other is held.
        if (!sc.platens.top)
            sc.platens.top = 0.0;
        if (!sc.platens.bottom)
            sc.platens.bottom = 0.0;
        // A traction on a loading face takes the place of the platen there: the other
        // platen alone holds the sample (a consolidation column on a rigid base). A platen
        // that is given a velocity and a traction on its face is a contradiction.
        for (std::size_t k = 0; k < sc.tractions.size(); ++k) {
            const Edge e = sc.tractions[k].edge;
            if (edge_axis(e, sc.dimension) != sc.dimension - 1)
                continue;
            const bool top = edge_is_high(e);
            if (pl.contains(top ? "top" : "bottom"))
                throw InputError(
                    sc.tractions[k].edge_place,
                    fmt::format("key 'loading.tractions.{}.edge': the {} edge has a platen "
                                "(loading.platens.{}); load it one way",
                                k, edge_name(e), top ? "top" : "bottom"));
            (top ? sc.platens.top : sc.platens.bottom).reset();
        }
    }
}

void read_flaws(Scenario &sc, const toml::table &doc) {
    const auto *fs = doc.get("flaws");
    if (!fs)
        return;
    const auto &arr = *fs->as_array();
    for (std::size_t k = 0; k < arr.size(); ++k) {
        const auto &f = *arr.get(k)->as_table();
        FlawSpec flaw;
        flaw.place = place_of(f);
        flaw.center = point(*f.get("center"));
        flaw.circle = text_of(f, "flaws[].shape") == "circle";
        if (flaw.circle) {
            if (!f.contains("radius"))
                throw InputError(place_of(f), fmt::format("flaws.{}: a circle needs 'radius'", k));
            for (const char *key : {"length", "width", "angle"})
                if (const auto *n = f.get(key))
                    throw InputError(
                        place_of(*n),
                        fmt::format("key 'flaws.{}.{}': not used by a circle (give radius)", k,
                                    key));
            flaw.radius = si(*f.get("radius"));
        } else {
            if (!f.contains("length"))
                throw InputError(place_of(f),
                                 fmt::format("missing required key 'flaws.{}.length'", k));
            if (const auto *r = f.get("radius"))
                throw InputError(
                    place_of(*r),
                    fmt::format("key 'flaws.{}.radius': only for shape = \"circle\"", k));
            flaw.length = si(*f.get("length"));
        }
        flaw.width = number_of(f, "flaws[].width");
        flaw.angle = number_of(f, "flaws[].angle");
        if (const auto *d = f.get("depth")) {
            if (sc.dimension == 2)
                throw InputError(place_of(*d),
                                 fmt::format("key 'flaws.{}.depth': only for dimension = 3", k));
            flaw.depth = si(*d);
        }
        if (const auto *wp = f.get("water_pressure")) {
            if (!doc.contains("hydraulics"))
                throw InputError(
                    place_of(*wp),
                    fmt::format("key 'flaws.{}.water_pressure': needs a [hydraulics] table", k));
            std::tie(flaw.water_pressure, flaw.water_ramp) = quantity_ramp(*wp);
        }
        check_point_inside(sc, flaw.center, *f.get("center"), fmt::format("flaws.{}.center", k));
        sc.flaws.push_back(flaw);
    }
}

void read_seepage_and_time(Scenario &sc, const toml::table &doc) {
    const auto &sp = sub(doc, "seepage");
    sc.seepage.scheme = text_of(sp, "seepage.scheme") == "brookshaw" ? SeepageScheme::Brookshaw
                                                                     : SeepageScheme::Paper;
    {
        const auto &v = text_of(sp, "seepage.integration");
        sc.seepage.integration = v == "implicit" ? Integration::Implicit
                                 : v == "steady" ? Integration::Steady
                                                 : Integration::Explicit;
    }
    if (const auto *dt = sp.get("dt")) {
        sc.seepage.dt = si(*dt);
        sc.seepage.dt_place = place_of(*dt);
    }
    sc.seepage.dt_growth = number_of(sp, "seepage.dt_growth");
    if (sc.seepage.dt_growth < 1.0)
        throw InputError(place_of(given_or(sp, "dt_growth")),
                         "key 'seepage.dt_growth': must be >= 1");
    if (const auto *m = sp.get("dt_max"))
        sc.seepage.dt_max = si(*m);
    sc.seepage.tolerance = number_of(sp, "seepage.tolerance");
    if (sc.seepage.integration == Integration::Steady && !sc.has_hydraulics)
        throw InputError(place_of(*sp.get("integration")),
                         "key 'seepage.integration': \"steady\" needs a [hydraulics] table");
    if (sc.seepage.integration == Integration::Steady && sc.seepage.scheme == SeepageScheme::Paper)
        throw InputError(
            place_of(*sp.get("integration")),
            "key 'seepage.integration': \"steady\" needs scheme = \"brookshaw\": the two-pass "
            "paper operator is singular on the lattice's odd-even modes (docs/model.md), so its "
            "steady state is not unique; integrate in time instead (\"implicit\")");
    const bool coupled_dt = sc.coupled() && sub(doc, "coupling").contains("seepage_dt");
    if (sc.seepage.integration == Integration::Steady)
        for (std::size_t k = 0; k < sc.flaws.size(); ++k)
            if (sc.flaws[k].water_ramp > 0.0)
                throw InputError(sc.flaws[k].place,
                                 fmt::format("flaws.{}: a ramped water pressure needs a run in "
                                             "time, not integration = \"steady\"",
                                             k));
    if (sc.seepage.integration == Integration::Implicit && !sc.seepage.dt && !coupled_dt)
        throw InputError(place_of(sp.empty() ? static_cast<const toml::node &>(doc) : sp),
                         "key 'seepage.dt': required with integration = \"implicit\"");

    const auto &tm = sub(doc, "time");
    if (const auto *e = tm.get("end_time"))
        sc.end_time = si(*e);
    if (const auto *s = tm.get("steps"))
        sc.steps = s->as_integer()->get();
    if (sc.end_time && sc.steps)
        throw InputError(place_of(tm), "table 'time': give end_time or steps, not both");
    if (!sc.end_time && !sc.steps && sc.seepage.integration != Integration::Steady)
        throw InputError(place_of(tm.empty() ? static_cast<const toml::node &>(doc) : tm),
                         "missing key 'time.end_time' or 'time.steps'");
}

void read_coupling(Scenario &sc, const toml::table &doc) {
    const auto *ct = doc.get("coupling");
    if (ct && !sc.coupled())
        throw InputError(place_of(*ct), "table 'coupling': needs both [hydraulics] and [material]");
    if (const auto *sp = sub(doc, "hydraulics").get("stress_permeability")) {
        if (!sc.coupled())
            throw InputError(place_of(*sp), "key 'hydraulics.stress_permeability': Eq 20 reads "
                                            "the skeleton's stress, so it needs a [material] "
                                            "table (a coupled run)");
        sc.hydraulics.stress_a = si(*sp->as_table()->get("a"));
        sc.hydraulics.stress_modulus = si(*sp->as_table()->get("biot_modulus"));
    }
    const auto &c = sub(doc, "coupling"); // empty unless coupled (refused above)
    sc.coupling.osmotic_force = flag_of(c, "coupling.osmotic_force");
    sc.coupling.biot_source = flag_of(c, "coupling.biot_source");
    if (!sc.coupled())
        return;
    // J - 1 of the in-plane F misses the out-of-plane strain of plane stress.
    if (sc.coupling.biot_source && sc.mechanics.plane_stress)
        throw InputError(place_of(given_or(c, "biot_source")),
                         "key 'coupling.biot_source': needs plane strain (or "
                         "3D): in plane stress the volume change has an "
                         "out-of-plane part the skeleton does not track");
    if (const auto *dt = c.get("seepage_dt")) {
        if (sc.seepage.dt)
            throw InputError(place_of(*dt), "key 'coupling.seepage_dt': seepage.dt is given too; "
                                            "a coupled run takes its seepage step from here");
        sc.seepage.dt = si(*dt);
        sc.seepage.dt_place = place_of(*dt);
    }
    // The paper's two-pass scheme is not monotone beside a held reservoir (docs/validation.md):
    // next to a pressurised flaw its heads overshoot the flaw's, and the explicit step limit
    // does not follow the permeability as cracks open. Brookshaw's is the coupled default.
    if (!sub(doc, "seepage").contains("scheme"))
        sc.seepage.scheme = SeepageScheme::Brookshaw;
    if (sc.seepage.integration == Integration::Steady)
        throw InputError(place_of(*sub(doc, "seepage").get("integration")),
                         "key 'seepage.integration': a coupled run integrates the seepage in "
                         "time (\"explicit\" or \"implicit\"), not \"steady\"");
    if (sc.seepage.dt_growth != 1.0)
        throw InputError(place_of(*sub(doc, "seepage").get("dt_growth")),
                         "key 'seepage.dt_growth': not used by a coupled run");
    if (const auto *m = sub(doc, "seepage").get("dt_max"))
        throw InputError(place_of(*m), "key 'seepage.dt_max': not used by a coupled run (its "
                                       "step is coupling.seepage_dt)");
}

void read_output(Scenario &sc, const toml::table &doc) {
    const auto &out = sub(doc, "output");
    sc.output.checkpoint_keep = integer_of(sub(out, "checkpoint"), "output.checkpoint.keep");
    if (const auto *c = out.get("checkpoint"))
        sc.output.checkpoint_every = c->as_table()->get("every")->as_integer()->get();
    if (const auto *t = out.get("times")) {
        for (auto &e : *t->as_array()) {
            const double v = si(e);
            if (v <= 0)
                throw InputError(place_of(e), "key 'output.times': times must be > 0");
            if (sc.end_time && v > *sc.end_time * (1 + 1e-12))
                throw InputError(
                    place_of(e),
                    fmt::format("key 'output.times': {} s is after time.end_time = {} s", v,
                                *sc.end_time));
            if (!sc.output.times.empty() && v <= sc.output.times.back())
                throw InputError(place_of(e), "key 'output.times': times must increase");
            sc.output.times.push_back(v);
        }
    }
    if (const auto *e = out.get("every")) {
        if (e->is_integer())
            sc.output.every_steps = e->as_integer()->get();
        else
            sc.output.every_time = si(*e);
    }
    if (sc.coupled())
        sc.output.fields = {"displacement",         "stress",   "effective_stress",
                            "max_principal_stress", "pressure", "darcy_velocity",
                            "osmotic_force",        "damage"};
    else if (sc.has_hydraulics)
        sc.output.fields = {"pressure", "darcy_velocity", "damage"};
    else
        sc.output.fields = {"displacement", "stress", "max_principal_stress", "von_mises"};
    if (const auto *f = out.get("fields")) {
        sc.output.fields.clear();
        for (auto &e : *f->as_array())
            sc.output.fields.push_back(e.as_string()->get());
    }
    static constexpr std::array seepage_fields{"pressure", "head",         "darcy_velocity",
                                               "damage",   "permeability", "osmotic_force"};
    if (const auto *f = out.get("fields"))
        for (auto &e : *f->as_array()) {
            const auto &name = e.as_string()->get();
            const bool is_seepage = std::find(seepage_fields.begin(), seepage_fields.end(), name) !=
                                    seepage_fields.end();
            if (name == "effective_stress" && !sc.coupled())
                throw InputError(place_of(e), "key 'output.fields': 'effective_stress' is a field "
                                              "of a coupled run ([hydraulics] and [material])");
            if (sc.coupled() && name == "head")
                throw InputError(place_of(e), "key 'output.fields': a coupled run writes "
                                              "'pressure', not 'head'");
            if (!sc.coupled() && is_seepage != sc.has_hydraulics && name != "damage")
                throw InputError(place_of(e), fmt::format("key 'output.fields': '{}' is a {} field "
                                                          "and this scenario has no [{}] table",
                                                          name, is_seepage ? "seepage" : "solid",
                                                          is_seepage ? "hydraulics" : "material"));
        }
    sc.output.images = flag_of(out, "output.images");
    if (const auto *ps = out.get("probes")) {
        const auto &arr = *ps->as_array();
        for (std::size_t k = 0; k < arr.size(); ++k) {
            const auto &t = *arr.get(k)->as_table();
            ProbeSpec probe;
            probe.name = t.get("name")->as_string()->get();
            if (probe.name.empty() || probe.name.find_first_of("/\\. ") != std::string::npos)
                throw InputError(
                    place_of(*t.get("name")),
                    fmt::format("key 'output.probes.{}.name': use letters, digits, '-' or '_'", k));
            probe.at = point(*t.get("at"));
            check_point_inside(sc, probe.at, *t.get("at"), fmt::format("output.probes.{}.at", k));
            sc.output.probes.push_back(probe);
        }
    }
    if (const auto *ls = out.get("lines")) {
        const auto &arr = *ls->as_array();
        for (std::size_t k = 0; k < arr.size(); ++k) {
            const auto &l = *arr.get(k)->as_table();
            LineSpec line;
            line.name = l.get("name")->as_string()->get();
            if (line.name.empty() || line.name.find_first_of("/\\. ") != std::string::npos)
                throw InputError(
                    place_of(*l.get("name")),
                    fmt::format("key 'output.lines.{}.name': use letters, digits, '-' or '_'", k));
            line.from = point(*l.get("from"));
            line.to = point(*l.get("to"));
            check_point_inside(sc, line.from, *l.get("from"),
                               fmt::format("output.lines.{}.from", k));
            check_point_inside(sc, line.to, *l.get("to"), fmt::format("output.lines.{}.to", k));
            line.points = static_cast<int>(integer_of(l, "output.lines[].points"));
            if (line.points < 2)
                throw InputError(place_of(given_or(l, "points")),
                                 fmt::format("key 'output.lines.{}.points': need at least 2", k));
            sc.output.lines.push_back(line);
        }
    }
}

} // namespace

int edge_axis(Edge e, int dimension) {
    switch (e) {
    case Edge::Left:
    case Edge::Right:
        return 0;
    case Edge::Front:
    case Edge::Back:
        return 1;
    case Edge::Bottom:
    case Edge::Top:
        return dimension == 3 ? 2 : 1;
    }
    return 0;
}
bool edge_is_high(Edge e) {
    return e == Edge::Right || e == Edge::Top || e == Edge::Back;
}
const char *edge_name(Edge e) {
    static constexpr const char *names[] = {"left", "right", "bottom", "top", "front", "back"};
    return names[static_cast<int>(e)];
}

double damaged_permeability(const Scenario::Hydraulics &h) {
    return water_unit_weight * h.aperture * h.aperture / (12.0 * h.viscosity);
}

Scenario read_scenario(const toml::table &doc, const std::string &source) {
    Scenario sc;
    sc.source = source;
    // Read before the validation, which needs it for the length of points.
    const auto &d = value_of(doc, "dimension");
    if (!d.is_integer() || (d.as_integer()->get() != 2 && d.as_integer()->get() != 3))
        throw InputError(place_of(d), "key 'dimension': must be the integer 2 or 3 (no quotes)");
    const int dimension = static_cast<int>(d.as_integer()->get());
    validate_document(doc, dimension);
    sc.dimension = dimension;
    sc.name = doc.get("name")->as_string()->get();
    if (sc.name.empty() || sc.name.find_first_of("/\\") != std::string::npos || sc.name == "." ||
        sc.name == "..")
        throw InputError(
            place_of(*doc.get("name")),
            "key 'name': must be a non-empty name without '/' (it names the output folder)");
    sc.seed = static_cast<unsigned long>(integer_of(doc, "seed"));
    read_domain(sc, doc);
    read_hydraulics(sc, doc);
    read_solid(sc, doc);
    if (!sc.has_hydraulics && !sc.has_material)
        throw InputError(place_of(doc), "the scenario needs a [hydraulics] table (seepage), a "
                                        "[material] table (solid), or both (coupled)");
    read_flaws(sc, doc);
    read_seepage_and_time(sc, doc);
    read_coupling(sc, doc);
    read_output(sc, doc);

    sc.resolved = resolved_document(doc);
    if (auto *out = sc.resolved.get("output"); out && out->is_table()) {
        toml::array fields;
        for (const auto &f : sc.output.fields)
            fields.push_back(f);
        out->as_table()->insert_or_assign("fields", std::move(fields));
    }
    if (sc.coupled()) {
        if (!sc.resolved.contains("seepage"))
            sc.resolved.insert("seepage", toml::table{});
        sc.resolved.get("seepage")->as_table()->insert_or_assign(
            "scheme", sc.seepage.scheme == SeepageScheme::Paper ? "paper" : "brookshaw");
    }
    if (auto *hy = sc.has_hydraulics ? sc.resolved.get("hydraulics")->as_table() : nullptr) {
        hy->insert_or_assign("specific_storage", sc.hydraulics.specific_storage);
        hy->insert_or_assign("permeability", sc.hydraulics.permeability);
    }
    return sc;
}

InputError locate_override_error(const InputError &e, const std::string &source,
                                 const std::vector<std::string> &overrides) {
    if (!e.place().file.empty())
        return e;
    const std::string message = e.what();
    for (const auto &o : overrides) {
        const auto key = o.substr(0, o.find('='));
        for (const char *end : {"'", ".", ":"})
            if (message.find(key + end) != std::string::npos)
                return InputError({"--set " + o, 0, 0}, message);
    }
    if (overrides.size() == 1)
        return InputError({"--set " + overrides.front(), 0, 0}, message);
    return InputError({source, 0, 0}, message);
}

Scenario load_scenario(const std::string &path, const std::vector<std::string> &overrides) {
    auto doc = load_document(path);
    for (const auto &o : overrides)
        apply_override(doc, o);
    try {
        auto sc = read_scenario(doc, path);
        sc.overrides = overrides;
        return sc;
    } catch (const InputError &e) {
        throw locate_override_error(e, path, overrides);
    }
}

} // namespace ehm
