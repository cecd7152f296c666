#include "ehm/config/units.hpp"

#include <gtest/gtest.h>
#include <numbers>

using ehm::parse_quantity;

TEST(Units, ConvertsTheIssueExamplesToSI) {
    EXPECT_DOUBLE_EQ(parse_quantity("8 MPa")->si, 8e6);
    EXPECT_NEAR(parse_quantity("0.0342 m/d")->si, 0.0342 / 86400.0, 1e-20);
    EXPECT_DOUBLE_EQ(parse_quantity("0.75 mm")->si, 0.75e-3);
    EXPECT_DOUBLE_EQ(parse_quantity("45 deg")->si, std::numbers::pi / 4);
    EXPECT_DOUBLE_EQ(parse_quantity("1e-7 s")->si, 1e-7);
    EXPECT_DOUBLE_EQ(parse_quantity("2260 kg/m3")->si, 2260.0);
    EXPECT_DOUBLE_EQ(parse_quantity("2.1e-10 1/Pa")->si, 2.1e-10);
    EXPECT_DOUBLE_EQ(parse_quantity("1e-3 Pa*s")->si, 1e-3);
    EXPECT_DOUBLE_EQ(parse_quantity("10.2 GPa")->si, 10.2e9);
    EXPECT_DOUBLE_EQ(parse_quantity("12 ms")->si, 0.012);
    EXPECT_DOUBLE_EQ(parse_quantity("3d")->si, 3 * 86400.0);
    EXPECT_DOUBLE_EQ(parse_quantity("2 m^2")->si, 2.0);
}

TEST(Units, TracksDimensions) {
    const auto pressure = parse_quantity("1 MPa")->dim;
    EXPECT_EQ(pressure, parse_quantity("1 N/m2")->dim);
    EXPECT_EQ(parse_quantity("1 m/d")->dim, parse_quantity("1 m/s")->dim);
    EXPECT_NE(parse_quantity("1 deg")->dim, parse_quantity("1")->dim);
    EXPECT_EQ(parse_quantity("1 Pa*s")->dim.str(), "m^-1 kg s^-1");
}

TEST(Units, RefusesNonsenseWithAReason) {
    std::string why;
    EXPECT_FALSE(parse_quantity("8 MPascal", &why));
    EXPECT_NE(why.find("unknown unit"), std::string::npos);
    EXPECT_FALSE(parse_quantity("MPa", &why));
    EXPECT_FALSE(parse_quantity("1 kdeg", &why));
    EXPECT_FALSE(parse_quantity("1 m//s", &why));
    EXPECT_FALSE(parse_quantity("inf m", &why));
    EXPECT_FALSE(parse_quantity("1_m", &why));
}
