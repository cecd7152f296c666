#include "ehm/config/units.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace ehm {
namespace {

struct BaseUnit {
    std::string_view name;
    double factor;
    Dimension dim;
};

constexpr Dimension L{{1, 0, 0, 0}}, M{{0, 1, 0, 0}}, T{{0, 0, 1, 0}}, A{{0, 0, 0, 1}};
constexpr Dimension PRESSURE{{-1, 1, -2, 0}}, FORCE{{1, 1, -2, 0}}, ENERGY{{2, 1, -2, 0}};
constexpr Dimension NONE{{0, 0, 0, 0}};

// Order matters only for readability; lookup tries an exact name before a prefix split.
constexpr std::array base_units{
    BaseUnit{"m", 1.0, L},
    BaseUnit{"g", 1e-3, M},
    BaseUnit{"s", 1.0, T},
    BaseUnit{"min", 60.0, T},
    BaseUnit{"h", 3600.0, T},
    BaseUnit{"d", 86400.0, T},
    BaseUnit{"Pa", 1.0, PRESSURE},
    BaseUnit{"bar", 1e5, PRESSURE},
    BaseUnit{"N", 1.0, FORCE},
    BaseUnit{"J", 1.0, ENERGY},
    BaseUnit{"rad", 1.0, A},
    BaseUnit{"deg", std::numbers::pi / 180.0, A},
    BaseUnit{"L", 1e-3, Dimension{{3, 0, 0, 0}}},
};

struct Prefix {
    char symbol;
    double factor;
};
constexpr std::array prefixes{Prefix{'n', 1e-9}, Prefix{'u', 1e-6}, Prefix{'m', 1e-3},
                              Prefix{'c', 1e-2}, Prefix{'k', 1e3},  Prefix{'M', 1e6},
                              Prefix{'G', 1e9}};
// Prefixes make no sense on these (a "md" is not a millday, "kdeg" is nonsense).
constexpr std::array<std::string_view, 5> unprefixable{"min", "h", "d", "deg", "bar"};

Dimension scaled(Dimension d, int power) {
    for (int &e : d.exp)
        e *= power;
    return d;
}
Dimension combined(Dimension a, Dimension b) {
    for (std::size_t k = 0; k < a.exp.size(); ++k)
        a.exp[k] += b.exp[k];
    return a;
}

std::optional<BaseUnit> find_base(std::string_view name) {
    for (const auto &u : base_units)
        if (u.name == name)
            return u;
    if (name.size() < 2)
        return std::nullopt;
    for (const auto &p : prefixes) {
        if (name.front() != p.symbol)
            continue;
        const auto rest = name.substr(1);
        for (const auto &u : base_units) {
            if (u.name != rest)
                continue;
            for (auto bad : unprefixable)
                if (bad == rest)
                    return std::nullopt;
            return BaseUnit{name, p.factor * u.factor, u.dim};
        }
    }
    return std::nullopt;
}

// One factor: "MPa", "m3", "m^3", "1".
std::optional<Quantity> parse_factor(std::string_view f, std::string *why) {
    if (f == "1")
        return Quantity{1.0, NONE};
    std::size_t end = f.size();
    while (end > 0 && (std::isdigit(static_cast<unsigned char>(f[end - 1])) || f[end - 1] == '-'))
        --end;
    int power = 1;
    if (end < f.size()) {
        const auto digits = f.substr(end);
        auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), power);
        // |power| <= 12 keeps every exponent sum far from int overflow (fuzz/findings).
        if (ec != std::errc{} || ptr != digits.data() + digits.size() || power == 0 ||
            power > 12 || power < -12) {
            if (why)
                *why = fmt::format("bad power in unit '{}'", f);
            return std::nullopt;
        }
    }
    auto name = f.substr(0, end);
    if (!name.empty() && name.back() == '^')
        name.remove_suffix(1);
    const auto base = find_base(name);
    if (!base) {
        if (why)
            *why = fmt::format("unknown unit '{}' (known: m, g, s, min, h, d, Pa, bar, N, J, rad, "
                               "deg, L with prefixes n u m c k M G)",
                               name);
        return std::nullopt;
    }
    return Quantity{std::pow(base->factor, power), scaled(base->dim, power)};
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
        s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.remove_suffix(1);
    return s;
}

} // namespace

std::string Dimension::str() const {
    static constexpr std::array<std::string_view, 4> names{"m", "kg", "s", "rad"};
    std::string out;
    for (std::size_t k = 0; k < exp.size(); ++k) {
        if (exp[k] == 0)
            continue;
        if (!out.empty())
            out += ' ';
        out += exp[k] == 1 ? std::string(names[k]) : fmt::format("{}^{}", names[k], exp[k]);
    }
    return out.empty() ? "dimensionless" : out;
}

std::optional<Quantity> parse_unit(std::string_view unit, std::string *why) {
    unit = trim(unit);
    Quantity total{1.0, NONE};
    if (unit.empty())
        return total;
    int sign = 1;
    std::size_t pos = 0;
    while (pos <= unit.size()) {
        std::size_t next = unit.find_first_of("*/.", pos);
        const auto piece =
            trim(unit.substr(pos, next == std::string_view::npos ? next : next - pos));
        if (piece.empty()) {
            if (why)
                *why = fmt::format("malformed unit '{}'", unit);
            return std::nullopt;
        }
        const auto factor = parse_factor(piece, why);
        if (!factor)
            return std::nullopt;
        total.si *= sign > 0 ? factor->si : 1.0 / factor->si;
        total.dim = combined(total.dim, scaled(factor->dim, sign));
        if (next == std::string_view::npos)
            break;
        sign = unit[next] == '/' ? -1 : 1;
        pos = next + 1;
    }
    return total;
}

std::optional<Quantity> parse_quantity(std::string_view text, std::string *why) {
    text = trim(text);
    double value = 0.0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || ptr == text.data()) {
        if (why)
            *why = fmt::format("'{}' does not start with a number", text);
        return std::nullopt;
    }
    if (!std::isfinite(value)) {
        if (why)
            *why = fmt::format("'{}' is not a finite number", text);
        return std::nullopt;
    }
    const std::string_view rest(ptr, text.data() + text.size() - ptr);
    // "3d" and "8MPa" are accepted as well as "3 d"; "3_d" or "3.d" are not.
    if (!rest.empty() && !std::isspace(static_cast<unsigned char>(rest.front())) &&
        !std::isalpha(static_cast<unsigned char>(rest.front()))) {
        if (why)
            *why = fmt::format("cannot read a unit after the number in '{}'", text);
        return std::nullopt;
    }
    auto unit = parse_unit(rest, why);
    if (!unit)
        return std::nullopt;
    unit->si *= value;
    return unit;
}

} // namespace ehm
