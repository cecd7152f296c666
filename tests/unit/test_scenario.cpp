#include "ehm/config/document.hpp"
#include "ehm/config/schema.hpp"
#include "scenario_text.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace ehm;
using ehm::testing::box_scenario;
using ehm::testing::scenario_from;

namespace {
std::string error_of(const std::string &text) {
    try {
        scenario_from(text);
    } catch (const InputError &e) {
        return e.formatted();
    }
    return "";
}
} // namespace

TEST(Scenario, FillsDefaultsAndResolvesAutoStorage) {
    auto sc =
        scenario_from("name = \"d\"\n[domain]\nbox = [[0, 0], [4, 4]]\nspacing = \"1 m\"\n"
                      "[hydraulics]\npermeability = \"0.0342 m/d\"\n[time]\nend_time = \"1 d\"\n");
    EXPECT_EQ(sc.dimension, 2);
    EXPECT_DOUBLE_EQ(sc.horizon, 3.015);
    // Guide: S = 1000 x 9.81 x (2.1e-10 + 0.05 x 4.76e-10) = 2.29e-6 1/m
    EXPECT_NEAR(sc.hydraulics.specific_storage, 2.2935e-6, 1e-9);
    EXPECT_NEAR(damaged_permeability(sc.hydraulics), 5.1e-4, 0.01e-4); // guide: about 5.1e-4 m/s
    EXPECT_DOUBLE_EQ(sc.end_time.value(), 86400.0);
    const auto *hy = sc.resolved["hydraulics"].as_table();
    ASSERT_NE(hy, nullptr);
    EXPECT_NEAR(hy->get("specific_storage")->value<double>().value(), 2.2935e-6, 1e-9);
    EXPECT_NEAR(hy->get("permeability")->value<double>().value(), 0.0342 / 86400, 1e-15);
    EXPECT_TRUE(hy->contains("viscosity")); // a default, echoed
}

TEST(Scenario, ErrorsNameFileLineColumnAndKey) {
    const auto base = box_scenario(4, 4);
    auto e = error_of(base + "[seepage]\nschem = \"paper\"\n");
    EXPECT_NE(e.find("test.toml:"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'scheme'"), std::string::npos) << e;
    e = error_of(std::string(base).replace(base.find("spacing = 1.0"), 13, "spacing = \"1 MPa\""));
    EXPECT_NE(e.find("test.toml:5:11: key 'domain.spacing'"), std::string::npos) << e;
    e = error_of(base + "[[flaws]]\ncenter = [9, 1]\nlength = 1\n");
    EXPECT_NE(e.find("outside the sample"), std::string::npos) << e;
}

TEST(Scenario, OverridesReachArraysAndUnitStrings) {
    auto doc =
        parse_document(box_scenario(4, 4) + "[[flaws]]\ncenter = [2, 2]\nlength = 1\n", "t.toml");
    apply_override(doc, "flaws.0.water_pressure=2 MPa");
    apply_override(doc, "domain.horizon=2.5");
    apply_override(doc, "seepage.scheme=brookshaw");
    const auto sc = read_scenario(doc, "t.toml");
    EXPECT_DOUBLE_EQ(sc.flaws.at(0).water_pressure.value(), 2e6);
    EXPECT_DOUBLE_EQ(sc.horizon, 2.5);
    EXPECT_EQ(sc.seepage.scheme, SeepageScheme::Brookshaw);
    EXPECT_THROW(apply_override(doc, "flaws.3.angle=1"), InputError);
}

TEST(Scenario, DocsScenarioMdIsGeneratedFromTheSchema) {
    std::ifstream in(std::string(EHM_SOURCE_DIR) + "/docs/scenario.md");
    ASSERT_TRUE(in) << "docs/scenario.md is missing: run `ehmsph schema > docs/scenario.md`";
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), schema_markdown())
        << "docs/scenario.md is stale: run `ehmsph schema > docs/scenario.md`";
}

TEST(Scenario, NonAsciiIsAcceptedInCommentsOnly) {
    // Comments may hold any UTF-8, also glued to a value (a toml++ 3.3 scan of a date or number
    // runs into such a comment; fuzz/findings/f3-*).
    const auto base = box_scenario(4, 4);
    EXPECT_NO_THROW(parse_document(base + "# \xcf\x83 = 4 MPa, 30\xc2\xb0\n", "t.toml"));
    EXPECT_NO_THROW(parse_document("b = 1#\xef\xb8\xbf\xe2\xb8\x80\n", "t.toml"));
    EXPECT_THROW(parse_document("a = 2000-01-01 1#\xef\xb8\xbf\n", "t.toml"), InputError);
    try {
        parse_document(base + "name2 = \"\xcf\x83\"\n", "t.toml");
        FAIL() << "non-ASCII inside a string was accepted";
    } catch (const InputError &e) {
        EXPECT_NE(e.formatted().find("non-ASCII"), std::string::npos) << e.formatted();
    }
}
