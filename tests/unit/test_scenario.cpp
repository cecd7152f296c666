#include "ehm/config/document.hpp"
#include "ehm/config/schema.hpp"
#include "ehm/core/types.hpp"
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

// A contact platen only pushes: platens moving apart with it are refused at the key.
TEST(Scenario, ContactPlatensThatMoveApartAreRefused) {
    const auto base = box_scenario(4, 4) + "[material]\ndensity = 2500\nyoung_modulus = 1e10\n"
                                           "poisson_ratio = 0.2\n[loading]\n";
    auto e = error_of(base + "platens = { top = 0.05, interface = \"contact\" }\n");
    EXPECT_NE(e.find("key 'loading.platens.interface'"), std::string::npos) << e;
    EXPECT_NE(e.find("move apart"), std::string::npos) << e;
    EXPECT_EQ(error_of(base + "platens = { top = -0.05, interface = \"contact\" }\n"), "");
    e = error_of(base + "platens = { top = -0.05, interface = \"glued\" }\n");
    EXPECT_NE(e.find("loading.platens.interface"), std::string::npos) << e;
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

// An empty array of tables lists nothing (toml++ does not call it an array of tables), so
// `--set output.probes=[]` drops an example's probes.
TEST(Scenario, EmptyArrayOfTablesListsNothing) {
    const auto sc = load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/single_flaw.toml",
                                  {"output.probes=[]"});
    EXPECT_TRUE(sc.output.probes.empty());
    auto doc = parse_document(box_scenario(4, 4) + "[[flaws]]\ncenter = [2, 2]\nlength = 1\n", "t.toml");
    apply_override(doc, "flaws=[1, 2]");
    EXPECT_THROW(read_scenario(doc, "t.toml"), InputError); // not tables: still refused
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

namespace {
// A schema default as a number (schema_keys.cpp is the only place a default is written).
double schema_number(std::string_view path) {
    const auto *n = key_default(path);
    if (!n) {
        ADD_FAILURE() << "schema key '" << path << "' has no default";
        return 0.0;
    }
    if (const auto *i = n->as_integer())
        return static_cast<double>(i->get());
    return n->as_floating_point()->get();
}
std::string schema_text(std::string_view path) {
    const auto *n = key_default(path);
    return n && n->is_string() ? n->as_string()->get() : std::string("<no default>");
}
bool schema_flag(std::string_view path) {
    const auto *n = key_default(path);
    EXPECT_TRUE(n && n->is_boolean()) << path;
    return n && n->is_boolean() && n->as_boolean()->get();
}
} // namespace

// Every default is written once, in the schema: what a minimal scenario reads is the schema's
// fallback, and the resolved echo (scenario.resolved.toml) shows the value that runs.
TEST(Scenario, DefaultsAreTheSchemasFallbacks) {
    const auto sc =
        scenario_from("name = \"d\"\n[domain]\nbox = [[0, 0], [8, 8]]\nspacing = \"1 m\"\n"
                      "[hydraulics]\npermeability = \"1e-7 m/s\"\n"
                      "[material]\ndensity = \"2500 kg/m3\"\nyoung_modulus = \"10 GPa\"\n"
                      "poisson_ratio = 0.25\ntensile_strength = \"4 MPa\"\n"
                      "cohesion = \"20 MPa\"\n[damage]\n"
                      "[[loading.fixed]]\nbox = [[0, 0], [8, 1]]\n"
                      "[[flaws]]\ncenter = [4, 4]\nlength = \"2 m\"\n"
                      "[[output.lines]]\nname = \"mid\"\nfrom = [0, 4]\nto = [8, 4]\n"
                      "[time]\nsteps = 1\n");
    ASSERT_TRUE(sc.coupled());
    EXPECT_EQ(sc.dimension, schema_number("dimension"));
    EXPECT_EQ(static_cast<double>(sc.seed), schema_number("seed"));
    EXPECT_EQ(sc.horizon, schema_number("domain.horizon"));

    const auto &h = sc.hydraulics;
    EXPECT_EQ(h.rock_compressibility, schema_number("hydraulics.rock_compressibility"));
    EXPECT_EQ(h.water_compressibility, schema_number("hydraulics.water_compressibility"));
    EXPECT_EQ(h.porosity, schema_number("hydraulics.porosity"));
    EXPECT_EQ(h.initial_pressure, schema_number("hydraulics.initial_pressure"));
    EXPECT_EQ(h.aperture, schema_number("hydraulics.aperture"));
    EXPECT_EQ(h.viscosity, schema_number("hydraulics.viscosity"));
    EXPECT_EQ(h.biot_coefficient, schema_number("hydraulics.biot_coefficient"));
    const auto *th = key_default("hydraulics.damage_thresholds");
    ASSERT_TRUE(th && th->is_array() && th->as_array()->size() == 2);
    EXPECT_EQ(h.c1, th->as_array()->get(0)->value<double>().value());
    EXPECT_EQ(h.c2, th->as_array()->get(1)->value<double>().value());
    ASSERT_EQ(schema_text("hydraulics.specific_storage"), "auto");
    EXPECT_EQ(h.specific_storage,
              water_unit_weight * (h.rock_compressibility + h.porosity * h.water_compressibility));

    EXPECT_EQ(sc.material.friction_angle, schema_number("material.friction_angle"));
    EXPECT_EQ(static_cast<double>(sc.material.weibull_seed),
              schema_number("material.weibull.seed"));
    EXPECT_TRUE(sc.damage.enabled);
    EXPECT_EQ(sc.damage.tip_radius, schema_number("damage.tip_radius"));
    EXPECT_EQ(static_cast<double>(sc.damage.initiation_links),
              schema_number("damage.initiation_links"));
    EXPECT_EQ(sc.damage.nearest, schema_text("damage.links") == "nearest");
    const auto *criteria = key_default("damage.criteria");
    ASSERT_TRUE(criteria && criteria->is_array());
    bool tension = false, shear = false;
    for (const auto &c : *criteria->as_array())
        (c.value<std::string>() == "tension" ? tension : shear) = true;
    EXPECT_EQ(sc.damage.tension, tension);
    EXPECT_EQ(sc.damage.shear, shear);

    EXPECT_EQ(sc.mechanics.plane_stress, schema_text("mechanics.plane") == "stress");
    EXPECT_EQ(sc.mechanics.alpha, schema_number("mechanics.artificial_viscosity.alpha"));
    EXPECT_EQ(sc.mechanics.beta, schema_number("mechanics.artificial_viscosity.beta"));
    EXPECT_EQ(sc.mechanics.hourglass, schema_number("mechanics.hourglass"));
    EXPECT_EQ(sc.mechanics.damping, schema_number("mechanics.damping"));
    EXPECT_EQ(sc.platens.ramp, schema_number("loading.platens.ramp"));
    EXPECT_EQ(sc.platens.lateral_fixed, schema_text("loading.platens.lateral") == "fixed");
    ASSERT_EQ(sc.supports.size(), 1U);
    ASSERT_EQ(schema_text("loading.fixed[].components"), "all");
    EXPECT_EQ(sc.supports[0].mask, 0b11);

    ASSERT_EQ(sc.flaws.size(), 1U);
    EXPECT_EQ(sc.flaws[0].circle, schema_text("flaws[].shape") == "circle");
    EXPECT_EQ(sc.flaws[0].width, schema_number("flaws[].width"));
    EXPECT_EQ(sc.flaws[0].angle, schema_number("flaws[].angle"));

    EXPECT_EQ(sc.coupling.osmotic_force, schema_flag("coupling.osmotic_force"));
    EXPECT_EQ(sc.coupling.biot_source, schema_flag("coupling.biot_source"));
    EXPECT_EQ(sc.seepage.integration == Integration::Implicit,
              schema_text("seepage.integration") == "implicit");
    EXPECT_EQ(sc.seepage.integration == Integration::Steady,
              schema_text("seepage.integration") == "steady");
    EXPECT_EQ(sc.seepage.dt_growth, schema_number("seepage.dt_growth"));
    EXPECT_EQ(sc.seepage.tolerance, schema_number("seepage.tolerance"));
    EXPECT_EQ(sc.output.images, schema_flag("output.images"));
    EXPECT_EQ(static_cast<double>(sc.output.checkpoint_keep),
              schema_number("output.checkpoint.keep"));
    ASSERT_EQ(sc.output.lines.size(), 1U);
    EXPECT_EQ(sc.output.lines[0].points, schema_number("output.lines[].points"));

    // The echo of the tables the scenario gives holds the same values.
    auto echoed = [&](const char *path) { return sc.resolved.at_path(path).value<double>(); };
    EXPECT_EQ(echoed("domain.horizon"), sc.horizon);
    EXPECT_EQ(echoed("hydraulics.porosity"), h.porosity);
    EXPECT_EQ(echoed("hydraulics.biot_coefficient"), h.biot_coefficient);
    EXPECT_EQ(echoed("hydraulics.aperture"), h.aperture);
    EXPECT_EQ(echoed("material.friction_angle"), sc.material.friction_angle);
    EXPECT_EQ(echoed("damage.tip_radius"), sc.damage.tip_radius);
    EXPECT_EQ(echoed("flaws[0].width"), sc.flaws[0].width);
    EXPECT_EQ(echoed("output.lines[0].points"), sc.output.lines[0].points);

    // The seepage scheme's default holds where the coupled run does not replace it.
    const auto seepage = scenario_from(box_scenario(4, 4));
    EXPECT_EQ(seepage.seepage.scheme == SeepageScheme::Brookshaw,
              schema_text("seepage.scheme") == "brookshaw");
    EXPECT_EQ(seepage.hydraulics.c2, h.c2);
}
