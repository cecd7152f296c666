#pragma once
// Internal to src/config (not installed, not for other modules): the readers shared by the
// files that turn a validated scenario document into a Scenario, and the per-topic readers
// that read_scenario (scenario.cpp) calls in order:
//   scenario.cpp         the top level, these shared readers, [domain], [[flaws]]
//   scenario_flow.cpp    [hydraulics], [seepage], [time], [coupling]
//   scenario_solid.cpp   [material], [damage], [mechanics], [loading]
//   scenario_output.cpp  [output]
#include "ehm/config/scenario.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <utility>

namespace ehm::scenario_read {

SourcePlace place_of(const toml::node &n);

// After validate_document() every value has the right type and unit, so these only convert.
double si(const toml::node &n);
// A QuantityRamp key: a quantity, or { value, ramp } (ramp 0 when absent).
std::pair<double, double> quantity_ramp(const toml::node &n);
Point3 point(const toml::node &n);

// The value of the key at schema path `path` ("domain.horizon", "flaws[].width") from `t`, the
// table that holds it, or the schema's default where `t` does not give it: a default is
// written once, in schema_keys.cpp, and what runs is what scenario.resolved.toml echoes.
// Only for keys that have a default.
const toml::node &value_of(const toml::table &t, std::string_view path);
double number_of(const toml::table &t, std::string_view path);
long integer_of(const toml::table &t, std::string_view path);
bool flag_of(const toml::table &t, std::string_view path);
const std::string &text_of(const toml::table &t, std::string_view path);
// The place to name in an error about key `leaf` of `t`: the key where given, else its table.
const toml::node &given_or(const toml::table &t, std::string_view leaf);
// The table `key` of `t`, or an empty table where `t` has none.
const toml::table &sub(const toml::table &t, std::string_view key);

// Calls read(entry, k) on each entry k of the array of tables `key` of `t`, if `t` has it.
template <class Read> void for_each_entry(const toml::table &t, std::string_view key, Read read) {
    const auto *n = t.get(key);
    if (!n)
        return;
    const auto &arr = *n->as_array();
    for (std::size_t k = 0; k < arr.size(); ++k)
        read(*arr.get(k)->as_table(), k);
}

Edge parse_edge(std::string_view s);

// Throw InputError at `node` (naming `key`) unless the box or point lies inside the sample.
void check_box_inside(const Scenario &sc, const Point3 &lo, const Point3 &hi,
                      const toml::node &node, const std::string &key);
void check_point_inside(const Scenario &sc, const Point3 &p, const toml::node &node,
                        const std::string &key);

// The topic readers, in the order read_scenario calls them; each throws InputError.
void read_hydraulics(Scenario &sc, const toml::table &doc); // scenario_flow.cpp
void read_solid(Scenario &sc, const toml::table &doc);      // scenario_solid.cpp
void read_seepage(Scenario &sc, const toml::table &doc);    // scenario_flow.cpp
void read_time(Scenario &sc, const toml::table &doc);       // scenario_flow.cpp
void read_coupling(Scenario &sc, const toml::table &doc);   // scenario_flow.cpp
void read_output(Scenario &sc, const toml::table &doc);     // scenario_output.cpp

} // namespace ehm::scenario_read
