// Reads a scenario document into a Scenario: the top level (read_scenario, load_scenario and
// the resolved echo), the readers shared by the topic files (scenario_read.hpp), [domain] and
// [[flaws]]. The other tables are read by scenario_flow.cpp ([hydraulics], [seepage], [time],
// [coupling]), scenario_solid.cpp ([material], [damage], [mechanics], [loading]) and
// scenario_output.cpp ([output]).
#include "ehm/config/scenario.hpp"

#include "scenario_read.hpp"

#include "ehm/config/document.hpp"
#include "ehm/config/schema.hpp"
#include "ehm/config/units.hpp"
#include "ehm/core/types.hpp"

#include <fmt/format.h>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace ehm {
namespace scenario_read {

SourcePlace place_of(const toml::node &n) {
    const auto &src = n.source();
    return {src.path ? *src.path : std::string(), static_cast<int>(src.begin.line),
            static_cast<int>(src.begin.column)};
}

double si(const toml::node &n) {
    if (auto i = n.as_integer())
        return static_cast<double>(i->get());
    if (auto f = n.as_floating_point())
        return f->get();
    return parse_quantity(n.as_string()->get())->si;
}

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

// A default comes from the schema (key_default), so it is written once, in schema_keys.cpp.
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

} // namespace scenario_read

using namespace scenario_read;

namespace {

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

// The outline of flaw `k`: a circle of `radius`, or a slot of `length` (width, angle below).
void read_flaw_shape(FlawSpec &flaw, const toml::table &f, std::size_t k) {
    flaw.circle = text_of(f, "flaws[].shape") == "circle";
    if (flaw.circle) {
        if (!f.contains("radius"))
            throw InputError(place_of(f), fmt::format("flaws.{}: a circle needs 'radius'", k));
        for (const char *key : {"length", "width", "angle"})
            if (const auto *n = f.get(key))
                throw InputError(
                    place_of(*n),
                    fmt::format("key 'flaws.{}.{}': not used by a circle (give radius)", k, key));
        flaw.radius = si(*f.get("radius"));
    } else {
        if (!f.contains("length"))
            throw InputError(place_of(f), fmt::format("missing required key 'flaws.{}.length'", k));
        if (const auto *r = f.get("radius"))
            throw InputError(place_of(*r),
                             fmt::format("key 'flaws.{}.radius': only for shape = \"circle\"", k));
        flaw.length = si(*f.get("length"));
    }
}

FlawSpec read_flaw(const Scenario &sc, const toml::table &doc, const toml::table &f,
                   std::size_t k) {
    FlawSpec flaw;
    flaw.place = place_of(f);
    flaw.center = point(*f.get("center"));
    read_flaw_shape(flaw, f, k);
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
    return flaw;
}

void read_flaws(Scenario &sc, const toml::table &doc) {
    for_each_entry(doc, "flaws", [&](const toml::table &f, std::size_t k) {
        sc.flaws.push_back(read_flaw(sc, doc, f, k));
    });
}

// What runs, for scenario.resolved.toml: the document with its defaults, in SI, and the values
// read_scenario worked out (the output fields, a coupled run's scheme, "auto" hydraulics).
toml::table resolved_of(const Scenario &sc, const toml::table &doc) {
    toml::table resolved = resolved_document(doc);
    if (auto *out = resolved.get("output"); out && out->is_table()) {
        toml::array fields;
        for (const auto &f : sc.output.fields)
            fields.push_back(f);
        out->as_table()->insert_or_assign("fields", std::move(fields));
    }
    if (sc.coupled()) {
        if (!resolved.contains("seepage"))
            resolved.insert("seepage", toml::table{});
        resolved.get("seepage")->as_table()->insert_or_assign(
            "scheme", sc.seepage.scheme == SeepageScheme::Paper ? "paper" : "brookshaw");
    }
    if (auto *hy = sc.has_hydraulics ? resolved.get("hydraulics")->as_table() : nullptr) {
        hy->insert_or_assign("specific_storage", sc.hydraulics.specific_storage);
        hy->insert_or_assign("permeability", sc.hydraulics.permeability);
    }
    return resolved;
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
    read_seepage(sc, doc);
    read_time(sc, doc);
    read_coupling(sc, doc);
    read_output(sc, doc);
    sc.resolved = resolved_of(sc, doc);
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

namespace {

Scenario read_with_overrides(toml::table doc, const std::string &path,
                             const std::vector<std::string> &overrides) {
    for (const auto &o : overrides)
        apply_override(doc, o);
    try {
        auto sc = read_scenario(doc, path);
        sc.overrides = overrides;
        std::ostringstream text;
        text << doc;
        sc.document = text.str();
        return sc;
    } catch (const InputError &e) {
        throw locate_override_error(e, path, overrides);
    }
}

} // namespace

Scenario load_scenario(const std::string &path, const std::vector<std::string> &overrides) {
    return read_with_overrides(load_document(path), path, overrides);
}

Scenario load_scenario_text(const std::string &text, const std::string &source_name,
                            const std::vector<std::string> &overrides) {
    return read_with_overrides(parse_document(text, source_name), source_name, overrides);
}

} // namespace ehm
