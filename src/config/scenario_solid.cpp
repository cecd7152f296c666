// Reads the solid side of a scenario: [material] (with its Weibull scatter), the failure
// criteria of [damage], [mechanics], and [loading] (initial velocity, body force, fixed
// supports, edge tractions and platens). Without [material] none of them may be given.
#include "scenario_read.hpp"

#include <cstdint>
#include <fmt/format.h>
#include <tuple>

namespace ehm::scenario_read {
namespace {

void read_weibull(Scenario &sc, const toml::table &mat) {
    sc.material.weibull_seed =
        static_cast<unsigned long>(integer_of(sub(mat, "weibull"), "material.weibull.seed"));
    if (const auto *w = mat.get("weibull")) {
        const auto &wt = *w->as_table();
        sc.material.weibull_shape = si(*wt.get("shape"));
        if (!sc.material.tensile_strength && !sc.material.cohesion)
            throw InputError(place_of(*w), "table 'material.weibull': there is no tensile_strength "
                                           "or cohesion to draw");
    }
}

void read_material(Scenario &sc, const toml::table &mat) {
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
    read_weibull(sc, mat);
}

// damage.broken_links and damage.contact (link_contact.hpp).
void read_contact(Scenario &sc, const toml::table &dmg) {
    sc.damage.contact = text_of(dmg, "damage.broken_links") == "contact";
    const auto &ct = sub(dmg, "contact");
    if (const auto *phi = ct.get("friction_angle")) {
        sc.damage.contact_friction = si(*phi);
        if (*sc.damage.contact_friction >= 1.5707963)
            throw InputError(place_of(*phi),
                             "key 'damage.contact.friction_angle': must be below 90 deg");
    }
    const auto &stiffness = value_of(ct, "damage.contact.stiffness");
    if (!(stiffness.is_string() && stiffness.as_string()->get() == "auto"))
        sc.damage.contact_modulus = si(stiffness);
    sc.damage.contact_shear_ratio = number_of(ct, "damage.contact.shear_ratio");
    if (sc.damage.contact_shear_ratio > 1.0)
        throw InputError(place_of(given_or(ct, "shear_ratio")),
                         "key 'damage.contact.shear_ratio': must be at most 1 (k_t <= k_n)");
    if (!sc.damage.contact && dmg.get("contact"))
        throw InputError(place_of(*dmg.get("contact")),
                         "table 'damage.contact': needs damage.broken_links = \"contact\"");
}

// The crack analysis and the failure criteria read these with or without a [damage] table.
void read_damage(Scenario &sc, const toml::table &doc) {
    const auto &dmg = sub(doc, "damage");
    sc.damage.nearest = text_of(dmg, "damage.links") == "nearest";
    sc.damage.tension = sc.damage.shear = false;
    for (const auto &c : *value_of(dmg, "damage.criteria").as_array()) {
        const auto &name = c.as_string()->get();
        (name == "tension" ? sc.damage.tension : sc.damage.shear) = true;
    }
    sc.damage.tip_radius = number_of(dmg, "damage.tip_radius");
    sc.damage.initiation_links = integer_of(dmg, "damage.initiation_links");
    read_contact(sc, dmg);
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
}

void read_mechanics(Scenario &sc, const toml::table &mech) {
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
}

// Entry `k` of loading.fixed: velocity components held at zero inside a box.
Scenario::Support read_support(const Scenario &sc, const toml::table &t, std::size_t k) {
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
    return support;
}

// Entry `k` of loading.tractions: a pressure on a sample edge, each edge loaded once.
Scenario::Traction read_traction(const Scenario &sc, const toml::table &t, std::size_t k) {
    Scenario::Traction traction;
    traction.place = place_of(t);
    const auto &edge = *t.get("edge");
    traction.edge = parse_edge(edge.as_string()->get());
    if (sc.dimension == 2 && (traction.edge == Edge::Front || traction.edge == Edge::Back))
        throw InputError(place_of(edge), fmt::format("key 'loading.tractions.{}.edge': '{}' exists "
                                                     "only in 3D",
                                                     k, edge.as_string()->get()));
    for (const auto &other : sc.tractions)
        if (other.edge == traction.edge)
            throw InputError(place_of(edge), fmt::format("key 'loading.tractions.{}.edge': the {} "
                                                         "edge is loaded twice",
                                                         k, edge_name(traction.edge)));
    traction.edge_place = place_of(edge);
    std::tie(traction.pressure, traction.ramp) = quantity_ramp(*t.get("pressure"));
    return traction;
}

// A traction on a loading face takes the place of the platen there: the other platen alone
// holds the sample (a consolidation column on a rigid base). A platen that is given a
// velocity and a traction on its face is a contradiction.
void release_platens_under_tractions(Scenario &sc, const toml::table &pl) {
    for (std::size_t k = 0; k < sc.tractions.size(); ++k) {
        const Edge e = sc.tractions[k].edge;
        if (edge_axis(e, sc.dimension) != sc.dimension - 1)
            continue;
        const bool top = edge_is_high(e);
        if (pl.contains(top ? "top" : "bottom"))
            throw InputError(sc.tractions[k].edge_place,
                             fmt::format("key 'loading.tractions.{}.edge': the {} edge has a "
                                         "platen (loading.platens.{}); load it one way",
                                         k, edge_name(e), top ? "top" : "bottom"));
        (top ? sc.platens.top : sc.platens.bottom).reset();
    }
}

void read_platens(Scenario &sc, const toml::table &pl) {
    if (const auto *t = pl.get("top"))
        sc.platens.top = si(*t);
    if (const auto *b = pl.get("bottom"))
        sc.platens.bottom = si(*b);
    sc.platens.lateral_fixed = text_of(pl, "loading.platens.lateral") == "fixed";
    sc.platens.ramp = number_of(pl, "loading.platens.ramp");
    sc.platens.contact = text_of(pl, "loading.platens.interface") == "contact";
    sc.platens.friction_angle = number_of(pl, "loading.platens.friction_angle");
    if (const auto *phi = pl.get("friction_angle"); phi && sc.platens.friction_angle >= 1.5707963)
        throw InputError(place_of(*phi),
                         "key 'loading.platens.friction_angle': must be below 90 deg");
    if (!sc.platens.any())
        return;
    // A platen that is named without a velocity does not exist; one without the other is held.
    if (!sc.platens.top)
        sc.platens.top = 0.0;
    if (!sc.platens.bottom)
        sc.platens.bottom = 0.0;
    // A contact only pushes: platens that move apart would leave the sample unloaded.
    if (sc.platens.contact && *sc.platens.top > *sc.platens.bottom)
        throw InputError(place_of(*pl.get("interface")),
                         "key 'loading.platens.interface': \"contact\" only pushes, and these "
                         "platens move apart (top faster upwards than bottom); use \"bonded\"");
    release_platens_under_tractions(sc, pl);
}

void read_loading(Scenario &sc, const toml::table &loading) {
    if (const auto *v = loading.get("initial_velocity"))
        sc.initial_velocity = point(*v);
    if (const auto *b = loading.get("body_force"))
        sc.body_force = point(*b);
    for_each_entry(loading, "fixed", [&](const toml::table &t, std::size_t k) {
        sc.supports.push_back(read_support(sc, t, k));
    });
    for_each_entry(loading, "tractions", [&](const toml::table &t, std::size_t k) {
        sc.tractions.push_back(read_traction(sc, t, k));
    });
    read_platens(sc, sub(loading, "platens"));
}

} // namespace

void read_solid(Scenario &sc, const toml::table &doc) {
    if (!doc.contains("material")) {
        for (const char *key : {"mechanics", "loading", "damage"})
            if (const auto *t = doc.get(key))
                throw InputError(place_of(*t),
                                 fmt::format("table '{}' needs a [material] table", key));
        return;
    }
    sc.has_material = true;
    read_material(sc, sub(doc, "material"));
    read_damage(sc, doc);
    read_mechanics(sc, sub(doc, "mechanics"));
    read_loading(sc, sub(doc, "loading"));
}

} // namespace ehm::scenario_read
