// Reads the water side of a scenario: [hydraulics] (its properties, the "auto" storage and
// permeability, the damage thresholds and the pressure boundaries), [seepage], [time] and the
// [coupling] of a run with both [hydraulics] and [material].
#include "scenario_read.hpp"

#include "ehm/core/types.hpp"
#include "ehm/seepage/linear_solver_choice.hpp"

#include <cmath>
#include <fmt/format.h>

namespace ehm::scenario_read {
namespace {

// S from the key, or for "auto" S = gamma_w (c_r + n c_w).
double read_specific_storage(const toml::table &hy, const Scenario::Hydraulics &h) {
    const auto &storage = value_of(hy, "hydraulics.specific_storage");
    if (!(storage.is_string() && storage.as_string()->get() == "auto"))
        return si(storage);
    const double s =
        water_unit_weight * (h.rock_compressibility + h.porosity * h.water_compressibility);
    if (s <= 0)
        throw InputError(place_of(given_or(hy, "specific_storage")),
                         "key 'hydraulics.specific_storage': \"auto\" gives S = 0; give "
                         "compressibilities or a value");
    return s;
}

// kappa_s from the key, or for "auto" from the flaw density and the aperture.
double read_permeability(const toml::table &hy, const Scenario::Hydraulics &h) {
    const auto *perm = hy.get("permeability");
    if (!(perm->is_string() && perm->as_string()->get() == "auto"))
        return si(*perm);
    // Eq 5: kappa_s = gamma_w lambda b0^3 / (24 eta)
    const double lambda = number_of(hy, "hydraulics.flaw_density");
    const double k = water_unit_weight * lambda * std::pow(h.aperture, 3) / (24.0 * h.viscosity);
    if (k <= 0)
        throw InputError(
            place_of(*perm),
            "key 'hydraulics.permeability': \"auto\" needs flaw_density > 0 and aperture > 0");
    return k;
}

void read_damage_thresholds(const toml::table &hy, Scenario::Hydraulics &h) {
    const auto &a = *value_of(hy, "hydraulics.damage_thresholds").as_array();
    if (a.size() != 2 || si(*a.get(0)) < 0 || si(*a.get(1)) <= si(*a.get(0)) || si(*a.get(1)) > 1)
        throw InputError(
            place_of(given_or(hy, "damage_thresholds")),
            "key 'hydraulics.damage_thresholds': expected [c1, c2] with 0 <= c1 < c2 <= 1");
    h.c1 = si(*a.get(0));
    h.c2 = si(*a.get(1));
}

// Entry `k` of hydraulics.boundaries: a pressure held on a sample edge or inside a box.
PressureBoundary read_pressure_boundary(const Scenario &sc, const toml::table &b, std::size_t k) {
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
            throw InputError(place_of(*where.get("edge")),
                             fmt::format("key '{}.edge': '{}' exists only in 3D", key, name));
    } else {
        const auto &box = *where.get("box")->as_array();
        pb.box_lo = point(*box.get(0));
        pb.box_hi = point(*box.get(1));
        check_box_inside(sc, pb.box_lo, pb.box_hi, *where.get("box"), key + ".box");
    }
    return pb;
}

// The rules that tie seepage.integration to the rest of the scenario.
void check_seepage_integration(const Scenario &sc, const toml::table &doc) {
    const auto &sp = sub(doc, "seepage");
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
}

// The seepage step of a coupled run is coupling.seepage_dt, and it integrates in time.
void check_coupled_seepage(Scenario &sc, const toml::table &doc, const toml::table &c) {
    if (const auto *dt = c.get("seepage_dt")) {
        if (sc.seepage.dt)
            throw InputError(place_of(*dt), "key 'coupling.seepage_dt': seepage.dt is given too; "
                                            "a coupled run takes its seepage step from here");
        sc.seepage.dt = si(*dt);
        sc.seepage.dt_place = place_of(*dt);
    }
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

} // namespace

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
    h.biot_coefficient = number_of(hy, "hydraulics.biot_coefficient");
    h.specific_storage = read_specific_storage(hy, h);
    h.permeability = read_permeability(hy, h);
    read_damage_thresholds(hy, h);
    for_each_entry(hy, "boundaries", [&](const toml::table &b, std::size_t k) {
        h.boundaries.push_back(read_pressure_boundary(sc, b, k));
    });
}

void read_seepage(Scenario &sc, const toml::table &doc) {
    const auto &sp = sub(doc, "seepage");
    sc.seepage.scheme = text_of(sp, "seepage.scheme") == "brookshaw" ? SeepageScheme::Brookshaw
                                                                     : SeepageScheme::Paper;
    {
        const auto &v = text_of(sp, "seepage.integration");
        sc.seepage.integration = v == "implicit" ? Integration::Implicit
                                 : v == "steady" ? Integration::Steady
                                                 : Integration::Explicit;
        sc.seepage.integration_place = place_of(given_or(sp, "integration"));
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
    {
        const auto &v = text_of(sp, "seepage.linear_solver");
        sc.seepage.linear_solver = v == "builtin" ? LinearSolver::Builtin
                                   : v == "petsc" ? LinearSolver::Petsc
                                                  : LinearSolver::Auto;
        sc.seepage.linear_solver_place = place_of(given_or(sp, "linear_solver"));
        const auto &pc = text_of(sp, "seepage.preconditioner");
        sc.seepage.preconditioner = pc == "boomeramg" ? PetscPreconditioner::BoomerAmg
                                    : pc == "jacobi"  ? PetscPreconditioner::Jacobi
                                    : pc == "ilu"     ? PetscPreconditioner::Ilu
                                                      : PetscPreconditioner::Auto;
        if (sc.seepage.linear_solver == LinearSolver::Builtin && sp.get("preconditioner"))
            throw InputError(place_of(*sp.get("preconditioner")),
                             "key 'seepage.preconditioner': only with linear_solver = "
                             "\"petsc\" or \"auto\"");
    }
    check_seepage_integration(sc, doc);
}

void read_time(Scenario &sc, const toml::table &doc) {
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
        sc.hydraulics.stress_permeability_place = place_of(*sp);
        sc.hydraulics.stress_permeability_a = si(*sp->as_table()->get("a"));
        sc.hydraulics.stress_permeability_modulus = si(*sp->as_table()->get("biot_modulus"));
    }
    const auto &c = sub(doc, "coupling"); // empty unless coupled (refused above)
    sc.coupling.osmotic_force = flag_of(c, "coupling.osmotic_force");
    sc.coupling.biot_source = flag_of(c, "coupling.biot_source");
    sc.coupling.flaw_traction = text_of(c, "coupling.flaw_water") == "traction";
    if (!sc.coupled())
        return;
    // J - 1 of the in-plane F misses the out-of-plane strain of plane stress.
    if (sc.coupling.biot_source && sc.mechanics.plane_stress)
        throw InputError(place_of(given_or(c, "biot_source")),
                         "key 'coupling.biot_source': needs plane strain (or "
                         "3D): in plane stress the volume change has an "
                         "out-of-plane part the skeleton does not track");
    check_coupled_seepage(sc, doc, c);
}

} // namespace ehm::scenario_read
