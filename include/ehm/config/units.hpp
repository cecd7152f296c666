#pragma once
// Physical quantities written as "8 MPa", "0.0342 m/d", "2.1e-10 1/Pa": a number, a space,
// and a unit expression of products ('*' or '.') and quotients ('/') of prefixed base units
// with optional integer powers ("m3", "m^3"). Values are converted to SI.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace ehm {

// Exponents of metre, kilogram, second and radian. Angles are tracked as a dimension of
// their own so that "45 m" is refused where an angle is expected.
struct Dimension {
    std::array<int, 4> exp{0, 0, 0, 0};
    bool operator==(const Dimension &) const = default;
    [[nodiscard]] std::string str() const; // "m kg^-1 s^-2"
};

struct Quantity {
    double si = 0.0;
    Dimension dim;
};

// Parses a unit expression alone ("MPa", "m/d", "1/Pa", "" for dimensionless).
// Returns nullopt (and sets *why) when the expression is not understood.
std::optional<Quantity> parse_unit(std::string_view unit, std::string *why = nullptr);

// Parses "NUMBER UNIT". A bare number is dimensionless.
std::optional<Quantity> parse_quantity(std::string_view text, std::string *why = nullptr);

} // namespace ehm
