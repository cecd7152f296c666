#pragma once
// The scenario schema: every key a scenario may hold is declared once, with its kind, unit,
// default, allowed range and a one-line description. Validation, error messages, the
// resolved echo and docs/scenario.md all come from that one declaration (schema_keys.cpp).
#include <span>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace ehm {

enum class KeyKind {
    Table,        // a [table] or inline { } table
    TableArray,   // [[array.of.tables]]
    Quantity,     // "8 MPa" or an SI number
    QuantityAuto, // a quantity or the string "auto"
    Number,       // a dimensionless float (or integer)
    Integer,
    Boolean,
    String,       // free text, or one of `choices`
    Point,        // [x, y(, z)] quantities, one per dimension
    Box,          // [[lo...], [hi...]]
    QuantityList, // [q, q, ...]
    NumberList,   // [a, b, ...]
    StringList,   // ["a", "b"], each one of `choices` when given
    StepsOrTime,  // an integer step count or a time quantity
    QuantityRamp, // a quantity, or { value = quantity, ramp = time } (reached smoothly)
};

enum class Range { Any, Positive, NonNegative, Fraction, OpenFraction };

struct KeySpec {
    std::string_view path; // "hydraulics.boundaries[].pressure"
    KeyKind kind;
    std::string_view unit;     // expected SI unit of a quantity ("Pa", "m/s"), else ""
    std::string_view fallback; // default as TOML text, "" = no default
    std::string_view doc;
    bool required = false;
    Range range = Range::Any;
    std::string_view choices; // "paper|brookshaw" for strings
};

std::span<const KeySpec> scenario_keys();
const KeySpec *find_key(std::string_view pattern);

// The default of the key at schema path `pattern` ("domain.horizon", "flaws[].width"), parsed
// from its `fallback` text; nullptr for a key without one. The resolved echo and the Scenario
// reader both take defaults from here, so each is written once, in schema_keys.cpp.
const toml::node *key_default(std::string_view pattern);

// Checks every key of the document against the schema: unknown keys (with a suggestion),
// wrong types, unknown or wrong units, values out of range, missing required keys.
// `dimension` sets the expected length of points and boxes. Throws InputError.
void validate_document(const toml::table &doc, int dimension);

// A copy of the document with every default filled in and every quantity in SI.
toml::table resolved_document(const toml::table &doc);

// Markdown reference of all keys, for docs/scenario.md.
std::string schema_markdown();

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);

// Reads a quantity node (string with unit or a bare number) and converts it to SI, checking
// its dimension against `unit`. Throws InputError naming `key`.
double quantity_si(const toml::node &node, std::string_view unit, std::string_view key);

} // namespace ehm
