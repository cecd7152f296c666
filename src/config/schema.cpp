#include "ehm/config/schema.hpp"

#include "ehm/config/units.hpp"
#include "ehm/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace ehm {
namespace {

std::string_view parent_of(std::string_view path) {
    const auto dot = path.rfind('.');
    return dot == std::string_view::npos ? std::string_view{} : path.substr(0, dot);
}
std::string_view leaf_of(std::string_view path) {
    const auto dot = path.rfind('.');
    return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

SourcePlace place_of(const toml::source_region &src) {
    SourcePlace p;
    p.file = src.path ? *src.path : std::string(); // empty: a --set value (see load_scenario)
    p.line = static_cast<int>(src.begin.line);
    p.column = static_cast<int>(src.begin.column);
    return p;
}

[[noreturn]] void fail(const toml::node &node, const std::string &message) {
    throw InputError(place_of(node.source()), message);
}

std::string kind_text(const KeySpec &s) {
    switch (s.kind) {
    case KeyKind::Table:
        return "a table";
    case KeyKind::TableArray:
        return "an array of tables ([[...]])";
    case KeyKind::Quantity:
        return fmt::format("a quantity in {} (a number in SI or a string such as \"1 {}\")", s.unit,
                           s.unit);
    case KeyKind::QuantityAuto:
        return fmt::format("\"auto\" or a quantity in {}", s.unit);
    case KeyKind::QuantityRamp:
        return fmt::format("a quantity in {}, or {{ value = <quantity>, ramp = <time> }}", s.unit);
    case KeyKind::Number:
        return "a number";
    case KeyKind::Integer:
        return "an integer";
    case KeyKind::Boolean:
        return "true or false";
    case KeyKind::String:
        return s.choices.empty() ? "a string" : fmt::format("one of {}", s.choices);
    case KeyKind::Point:
        return fmt::format("a point [x, y(, z)] of lengths in {}", s.unit);
    case KeyKind::Box:
        return fmt::format("a box [[lo...], [hi...]] of lengths in {}", s.unit);
    case KeyKind::QuantityList:
        return fmt::format("an array of quantities in {}", s.unit);
    case KeyKind::NumberList:
        return "an array of numbers";
    case KeyKind::StringList:
        return s.choices.empty() ? "an array of strings"
                                 : fmt::format("an array with entries from {}", s.choices);
    case KeyKind::StepsOrTime:
        return "an integer step count or a time such as \"1 d\"";
    }
    return "?";
}

bool in_choices(std::string_view value, std::string_view choices) {
    std::size_t pos = 0;
    while (pos <= choices.size()) {
        auto bar = choices.find('|', pos);
        if (choices.substr(pos, bar == std::string_view::npos ? bar : bar - pos) == value)
            return true;
        if (bar == std::string_view::npos)
            break;
        pos = bar + 1;
    }
    return false;
}

void check_range(const toml::node &node, double v, const KeySpec &s, const std::string &key) {
    bool ok = true;
    const char *want = "";
    switch (s.range) {
    case Range::Any:
        break;
    case Range::Positive:
        ok = v > 0;
        want = "> 0";
        break;
    case Range::NonNegative:
        ok = v >= 0;
        want = ">= 0";
        break;
    case Range::Fraction:
        ok = v >= 0 && v <= 1;
        want = "in [0, 1]";
        break;
    case Range::OpenFraction:
        ok = v > 0 && v < 1;
        want = "in (0, 1)";
        break;
    }
    if (!ok)
        fail(node, fmt::format("key '{}': must be {}, got {}", key, want, v));
}

double number_of(const toml::node &node) {
    if (auto i = node.as_integer())
        return static_cast<double>(i->get());
    return node.as_floating_point()->get();
}

double check_quantity(const toml::node &node, const KeySpec &s, const std::string &key) {
    double v = 0;
    if (node.is_number()) {
        v = number_of(node);
        if (!std::isfinite(v))
            fail(node, fmt::format("key '{}': value is not finite", key));
    } else if (auto str = node.as_string()) {
        std::string why;
        auto q = parse_quantity(str->get(), &why);
        if (!q)
            fail(node, fmt::format("key '{}': {}; expected {}", key, why, kind_text(s)));
        const auto want = parse_unit(s.unit);
        if (q->dim != want->dim)
            fail(node, want->dim.str() == s.unit
                           ? fmt::format("key '{}': '{}' has dimension {}, expected {}", key,
                                         str->get(), q->dim.str(), s.unit)
                           : fmt::format("key '{}': '{}' has dimension {}, expected {} ({})", key,
                                         str->get(), q->dim.str(), s.unit, want->dim.str()));
        v = q->si;
    } else {
        fail(node, fmt::format("key '{}': expected {}", key, kind_text(s)));
    }
    check_range(node, v, s, key);
    return v;
}

void check_point(const toml::node &node, const KeySpec &s, const std::string &key, int dim) {
    auto arr = node.as_array();
    if (!arr || static_cast<int>(arr->size()) != dim)
        fail(node, fmt::format("key '{}': expected {} with {} entries (dimension = {})", key,
                               kind_text(s), dim, dim));
    KeySpec plain = s;
    plain.kind = KeyKind::Quantity;
    plain.range = Range::Any;
    for (std::size_t k = 0; k < arr->size(); ++k)
        check_quantity(*arr->get(k), plain, fmt::format("{}[{}]", key, k));
}

void check_table(const toml::table &t, const std::string &pattern, const std::string &display,
                 int dim);

[[noreturn]] void fail_kind(const toml::node &node, const KeySpec &s, const std::string &key) {
    fail(node, fmt::format("key '{}': expected {}", key, kind_text(s)));
}

void check_table_array(const toml::node &node, const KeySpec &s, const std::string &pattern,
                       const std::string &key, int dim) {
    auto arr = node.as_array();
    if (!arr || (!arr->empty() && !arr->is_array_of_tables())) // an empty array lists nothing
        fail_kind(node, s, key);
    for (std::size_t k = 0; k < arr->size(); ++k)
        check_table(*arr->get(k)->as_table(), pattern + "[]", fmt::format("{}.{}", key, k), dim);
}

void check_quantity_ramp(const toml::node &node, const KeySpec &s, const std::string &key) {
    const auto *t = node.as_table();
    if (!t) {
        check_quantity(node, s, key);
        return;
    }
    for (auto &&[k, v] : *t)
        if (k.str() != "value" && k.str() != "ramp")
            fail(v, fmt::format("key '{}.{}': unknown; give value and ramp", key, k.str()));
    const auto *value = t->get("value");
    if (!value)
        fail(node, fmt::format("key '{}': missing 'value'", key));
    check_quantity(*value, s, key + ".value");
    if (const auto *ramp = t->get("ramp")) {
        KeySpec as_time = s;
        as_time.kind = KeyKind::Quantity;
        as_time.unit = "s";
        as_time.range = Range::NonNegative;
        check_quantity(*ramp, as_time, key + ".ramp");
    }
}

void check_integer(const toml::node &node, const KeySpec &s, const std::string &key) {
    if (!node.is_integer())
        fail_kind(node, s, key);
    check_range(node, number_of(node), s, key);
    if (!s.choices.empty() && !in_choices(std::to_string(node.as_integer()->get()), s.choices))
        fail(node, fmt::format("key '{}': must be one of {}, got {}", key, s.choices,
                               node.as_integer()->get()));
}

void check_string(const toml::node &node, const KeySpec &s, const std::string &key) {
    if (!node.is_string())
        fail_kind(node, s, key);
    if (!s.choices.empty() && !in_choices(node.as_string()->get(), s.choices))
        fail(node, fmt::format("key '{}': '{}' is not one of {}", key, node.as_string()->get(),
                               s.choices));
}

void check_box(const toml::node &node, const KeySpec &s, const std::string &key, int dim) {
    auto arr = node.as_array();
    if (!arr || arr->size() != 2)
        fail_kind(node, s, key);
    check_point(*arr->get(0), s, key + ".lo", dim);
    check_point(*arr->get(1), s, key + ".hi", dim);
}

void check_quantity_list(const toml::node &node, const KeySpec &s, const std::string &key) {
    auto arr = node.as_array();
    if (!arr)
        fail_kind(node, s, key);
    KeySpec plain = s;
    plain.kind = KeyKind::Quantity;
    for (std::size_t k = 0; k < arr->size(); ++k)
        check_quantity(*arr->get(k), plain, fmt::format("{}[{}]", key, k));
}

void check_number_list(const toml::node &node, const KeySpec &s, const std::string &key) {
    auto arr = node.as_array();
    if (!arr)
        fail_kind(node, s, key);
    for (auto &e : *arr)
        if (!e.is_number())
            fail_kind(e, s, key);
}

void check_string_list(const toml::node &node, const KeySpec &s, const std::string &key) {
    auto arr = node.as_array();
    if (!arr)
        fail_kind(node, s, key);
    for (auto &e : *arr) {
        if (!e.is_string())
            fail_kind(e, s, key);
        if (!s.choices.empty() && !in_choices(e.as_string()->get(), s.choices))
            fail(e, fmt::format("key '{}': '{}' is not one of {}", key, e.as_string()->get(),
                                s.choices));
    }
}

void check_steps_or_time(const toml::node &node, const KeySpec &s, const std::string &key) {
    if (auto i = node.as_integer()) {
        if (i->get() <= 0)
            fail(node, fmt::format("key '{}': a step count must be > 0", key));
        return;
    }
    KeySpec as_time = s;
    as_time.kind = KeyKind::Quantity;
    as_time.unit = "s";
    as_time.range = Range::Positive;
    check_quantity(node, as_time, key);
}

// Checks one value against its key's spec; `pattern` is the key's schema path, `key` the
// path to name in messages (with array indices).
void check_value(const toml::node &node, const KeySpec &s, const std::string &pattern,
                 const std::string &key, int dim) {
    switch (s.kind) {
    case KeyKind::Table:
        if (!node.is_table())
            fail_kind(node, s, key);
        check_table(*node.as_table(), pattern, key, dim);
        return;
    case KeyKind::TableArray:
        check_table_array(node, s, pattern, key, dim);
        return;
    case KeyKind::Quantity:
        check_quantity(node, s, key);
        return;
    case KeyKind::QuantityAuto:
        if (auto str = node.as_string(); str && str->get() == "auto")
            return;
        check_quantity(node, s, key);
        return;
    case KeyKind::QuantityRamp:
        check_quantity_ramp(node, s, key);
        return;
    case KeyKind::Number:
        if (!node.is_number())
            fail_kind(node, s, key);
        check_range(node, number_of(node), s, key);
        return;
    case KeyKind::Integer:
        check_integer(node, s, key);
        return;
    case KeyKind::Boolean:
        if (!node.is_boolean())
            fail_kind(node, s, key);
        return;
    case KeyKind::String:
        check_string(node, s, key);
        return;
    case KeyKind::Point:
        check_point(node, s, key, dim);
        return;
    case KeyKind::Box:
        check_box(node, s, key, dim);
        return;
    case KeyKind::QuantityList:
        check_quantity_list(node, s, key);
        return;
    case KeyKind::NumberList:
        check_number_list(node, s, key);
        return;
    case KeyKind::StringList:
        check_string_list(node, s, key);
        return;
    case KeyKind::StepsOrTime:
        check_steps_or_time(node, s, key);
        return;
    }
}

void check_table(const toml::table &t, const std::string &pattern, const std::string &display,
                 int dim) {
    for (auto &&[k, node] : t) {
        const std::string name(k.str());
        const std::string child = pattern.empty() ? name : pattern + "." + name;
        const std::string key = display.empty() ? name : display + "." + name;
        const KeySpec *spec = find_key(child);
        if (!spec) {
            std::string best;
            std::size_t best_d = 4;
            for (const auto &s : scenario_keys()) {
                if (parent_of(s.path) != pattern)
                    continue;
                const auto d = edit_distance(name, leaf_of(s.path));
                if (d < best_d)
                    best_d = d, best = std::string(leaf_of(s.path));
            }
            auto msg = fmt::format("unknown key '{}'", key);
            if (!best.empty())
                msg += fmt::format("; did you mean '{}'?", best);
            throw InputError(place_of(k.source()), msg);
        }
        check_value(node, *spec, child, key, dim);
    }
    for (const auto &s : scenario_keys()) {
        if (!s.required || parent_of(s.path) != pattern)
            continue;
        if (!t.contains(leaf_of(s.path))) {
            const std::string key = display.empty() ? std::string(s.path)
                                                    : display + "." + std::string(leaf_of(s.path));
            throw InputError(place_of(t.source()), fmt::format("missing required key '{}': {} ({})",
                                                               key, kind_text(s), s.doc));
        }
    }
}

// Converts one validated value to its SI form for the resolved echo.
void resolve_into(toml::table &out, std::string_view leaf, const toml::node &node, const KeySpec &s,
                  const std::string &pattern);

void resolve_table(toml::table &out, const toml::table &in, const std::string &pattern) {
    for (const auto &s : scenario_keys()) {
        if (parent_of(s.path) != pattern)
            continue;
        const auto leaf = leaf_of(s.path);
        if (const auto *node = in.get(leaf)) {
            resolve_into(out, leaf, *node, s, std::string(s.path));
        } else if (const auto *fallback = key_default(s.path)) {
            out.insert_or_assign(leaf, *fallback);
        }
    }
}

// Only called on validated nodes, so the parse cannot fail here.
double si_of(const toml::node &n) {
    if (n.is_number())
        return number_of(n);
    return parse_quantity(n.as_string()->get())->si;
}

toml::array si_array(const toml::array &a) {
    toml::array out;
    for (auto &e : a)
        out.push_back(si_of(e));
    return out;
}

void resolve_into(toml::table &out, std::string_view leaf, const toml::node &node, const KeySpec &s,
                  const std::string &pattern) {
    switch (s.kind) {
    case KeyKind::Table: {
        toml::table sub;
        resolve_table(sub, *node.as_table(), pattern);
        out.insert_or_assign(leaf, std::move(sub));
        return;
    }
    case KeyKind::TableArray: {
        toml::array arr;
        for (auto &e : *node.as_array()) {
            toml::table sub;
            resolve_table(sub, *e.as_table(), pattern + "[]");
            arr.push_back(std::move(sub));
        }
        out.insert_or_assign(leaf, std::move(arr));
        return;
    }
    case KeyKind::Quantity:
        out.insert_or_assign(leaf, si_of(node));
        return;
    case KeyKind::QuantityAuto:
        if (node.is_string() && node.as_string()->get() == "auto")
            out.insert_or_assign(leaf, "auto");
        else
            out.insert_or_assign(leaf, si_of(node));
        return;
    case KeyKind::QuantityRamp:
        if (const auto *t = node.as_table()) {
            toml::table r;
            r.insert("value", si_of(*t->get("value")));
            r.insert("ramp", t->contains("ramp") ? si_of(*t->get("ramp")) : 0.0);
            out.insert_or_assign(leaf, std::move(r));
        } else {
            out.insert_or_assign(leaf, si_of(node));
        }
        return;
    case KeyKind::StepsOrTime:
        if (node.is_integer())
            out.insert_or_assign(leaf, *node.as_integer());
        else
            out.insert_or_assign(leaf, si_of(node));
        return;
    case KeyKind::Point:
    case KeyKind::QuantityList:
        out.insert_or_assign(leaf, si_array(*node.as_array()));
        return;
    case KeyKind::Box: {
        toml::array box;
        for (auto &corner : *node.as_array())
            box.push_back(si_array(*corner.as_array()));
        out.insert_or_assign(leaf, std::move(box));
        return;
    }
    default: {
        toml::table tmp;
        tmp.insert_or_assign("v", node);
        out.insert_or_assign(leaf, *tmp.get("v"));
    }
    }
}

} // namespace

const KeySpec *find_key(std::string_view pattern) {
    for (const auto &s : scenario_keys())
        if (s.path == pattern)
            return &s;
    return nullptr;
}

const toml::node *key_default(std::string_view pattern) {
    // Parsed once; keyed by the full schema path (a toml key may hold '.' and '[]').
    static const toml::table defaults = [] {
        toml::table t;
        for (const auto &s : scenario_keys())
            if (!s.fallback.empty()) {
                auto parsed = toml::parse(fmt::format("v = {}", s.fallback));
                t.insert_or_assign(s.path, *parsed.get("v"));
            }
        return t;
    }();
    return defaults.get(pattern);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

void validate_document(const toml::table &doc, int dimension) {
    check_table(doc, "", "", dimension);
}

toml::table resolved_document(const toml::table &doc) {
    toml::table out;
    resolve_table(out, doc, "");
    return out;
}

double quantity_si(const toml::node &node, std::string_view unit, std::string_view key) {
    KeySpec s{"", KeyKind::Quantity, unit, "", ""};
    return check_quantity(node, s, std::string(key));
}

std::string schema_markdown() {
    std::string out =
        "# Scenario reference\n\n"
        "Generated by `ehmsph schema` from the one declaration of keys in "
        "`src/config/schema_keys.cpp`; do not edit by hand.\n\n"
        "A quantity is an SI number or a string `\"NUMBER UNIT\"`: units are products (`*`) and "
        "quotients (`/`) of m, g, s, min, h, d, Pa, bar, N, J, rad, deg, L with the prefixes "
        "n u m c k M G and integer powers (`m3`, `1/Pa`, `kg/m3`, `m/d`, `Pa*s`).\n"
        "Array-of-table entries are addressed by index in `--set` (`flaws.0.angle=30 deg`).\n";
    std::string_view section = "-";
    for (const auto &s : scenario_keys()) {
        const auto top = s.path.substr(0, s.path.find_first_of(".["));
        if (top != section) {
            section = top;
            out += fmt::format("\n## `{}`\n\n| key | type | unit | default | description |\n"
                               "|---|---|---|---|---|\n",
                               top);
        }
        std::string fallback =
            s.required ? "required" : (s.fallback.empty() ? "-" : std::string(s.fallback));
        out += fmt::format("| `{}` | {} | {} | {} | {} |\n", s.path, kind_text(s),
                           s.unit.empty() ? "-" : std::string(s.unit), fallback, s.doc);
    }
    return out;
}

} // namespace ehm
