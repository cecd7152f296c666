// Reads [output]: checkpoints, the output times or interval, the fields written (their
// defaults by kind of run, and which fields a run can write), images, probes and lines.
#include "scenario_read.hpp"

#include <algorithm>
#include <array>
#include <fmt/format.h>

namespace ehm::scenario_read {
namespace {

void read_output_times(Scenario &sc, const toml::table &out) {
    const auto *t = out.get("times");
    if (!t)
        return;
    for (auto &e : *t->as_array()) {
        const double v = si(e);
        if (v <= 0)
            throw InputError(place_of(e), "key 'output.times': times must be > 0");
        if (sc.end_time && v > *sc.end_time * (1 + 1e-12))
            throw InputError(place_of(e),
                             fmt::format("key 'output.times': {} s is after time.end_time = {} s",
                                         v, *sc.end_time));
        if (!sc.output.times.empty() && v <= sc.output.times.back())
            throw InputError(place_of(e), "key 'output.times': times must increase");
        sc.output.times.push_back(v);
    }
}

// The fields given, or by default those of the kind of run.
void read_output_fields(Scenario &sc, const toml::table &out) {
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
}

// A field given in output.fields must be one this kind of run writes.
void check_output_field(const Scenario &sc, const toml::node &e) {
    static constexpr std::array seepage_fields{"pressure", "head",         "darcy_velocity",
                                               "damage",   "permeability", "osmotic_force"};
    const auto &name = e.as_string()->get();
    const bool is_seepage =
        std::find(seepage_fields.begin(), seepage_fields.end(), name) != seepage_fields.end();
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

// The name of entry `k` of output.`list` (probes, lines) names a file: no '/', '\', '.', ' '.
const std::string &output_name(const toml::table &t, std::string_view list, std::size_t k) {
    const auto &name = t.get("name")->as_string()->get();
    if (name.empty() || name.find_first_of("/\\. ") != std::string::npos)
        throw InputError(
            place_of(*t.get("name")),
            fmt::format("key 'output.{}.{}.name': use letters, digits, '-' or '_'", list, k));
    return name;
}

// Entry `k` of output.probes: a point whose values are written over time.
ProbeSpec read_probe(const Scenario &sc, const toml::table &t, std::size_t k) {
    ProbeSpec probe;
    probe.name = output_name(t, "probes", k);
    probe.at = point(*t.get("at"));
    check_point_inside(sc, probe.at, *t.get("at"), fmt::format("output.probes.{}.at", k));
    return probe;
}

// Entry `k` of output.lines: `points` points from `from` to `to`, written at each output.
LineSpec read_line(const Scenario &sc, const toml::table &l, std::size_t k) {
    LineSpec line;
    line.name = output_name(l, "lines", k);
    line.from = point(*l.get("from"));
    line.to = point(*l.get("to"));
    check_point_inside(sc, line.from, *l.get("from"), fmt::format("output.lines.{}.from", k));
    check_point_inside(sc, line.to, *l.get("to"), fmt::format("output.lines.{}.to", k));
    line.points = static_cast<int>(integer_of(l, "output.lines[].points"));
    if (line.points < 2)
        throw InputError(place_of(given_or(l, "points")),
                         fmt::format("key 'output.lines.{}.points': need at least 2", k));
    return line;
}

} // namespace

void read_output(Scenario &sc, const toml::table &doc) {
    const auto &out = sub(doc, "output");
    sc.output.checkpoint_keep = integer_of(sub(out, "checkpoint"), "output.checkpoint.keep");
    if (const auto *c = out.get("checkpoint"))
        sc.output.checkpoint_every = c->as_table()->get("every")->as_integer()->get();
    read_output_times(sc, out);
    if (const auto *e = out.get("every")) {
        if (e->is_integer())
            sc.output.every_steps = e->as_integer()->get();
        else
            sc.output.every_time = si(*e);
    }
    read_output_fields(sc, out);
    if (const auto *f = out.get("fields"))
        for (auto &e : *f->as_array())
            check_output_field(sc, e);
    sc.output.images = flag_of(out, "output.images");
    for_each_entry(out, "probes", [&](const toml::table &t, std::size_t k) {
        sc.output.probes.push_back(read_probe(sc, t, k));
    });
    for_each_entry(out, "lines", [&](const toml::table &l, std::size_t k) {
        sc.output.lines.push_back(read_line(sc, l, k));
    });
}

} // namespace ehm::scenario_read
