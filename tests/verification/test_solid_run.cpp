// A solid scenario end to end through the library (platens, nominal stress and strain, the
// curve fit, probes, the output folder). Checks: the nominal strain is the platens'
// kinematics; the nominal stress (platen reaction / width) equals the stress the probe
// reads in the middle of the sample (equilibrium); the nominal modulus is within 10 % of
// E / (1 - nu^2). It is lower than that by about 8 % here because the rock rows bonded to a
// platen compress about 3.5 times more than the bulk (docs/validation.md); the 1 % modulus
// check reads strain gauges away from the platens (tests/unit/test_solid_dynamics.cpp).
#include "ehm/sim/driver.hpp"
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace ehm;
using ehm::testing::run_quietly;

namespace {

// Column k (0-based) of the last row of a CSV file.
double last_row_field(const std::filesystem::path &csv, int k) {
    std::ifstream in(csv);
    std::string line, last;
    while (std::getline(in, line))
        last = line;
    std::stringstream ss(last);
    std::string cell;
    for (int i = 0; i <= k; ++i)
        std::getline(ss, cell, ',');
    return std::stod(cell);
}

// A 16 x 32 mm block between platens closing at 0.05 m/s each, slowly (damped), with a probe
// in the middle.
std::string small_block(const std::string &name, const char *spacing, const char *interface) {
    return fmt::format(R"(
name = "{}"
[domain]
box = [["0 mm", "0 mm"], ["16 mm", "32 mm"]]
spacing = "{}"
[material]
density = "2260 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.2
[mechanics]
damping = "2e4 1/s"
[loading]
platens = {{ top = "-0.05 m/s", bottom = "0.05 m/s", interface = "{}" }}
[time]
end_time = "3.2e-4 s"
[output]
every = 400
images = false
probes = [{{ name = "middle", at = ["8 mm", "16 mm"] }}]
)",
                       name, spacing, interface);
}

} // namespace

TEST(SolidRun, PlatenCompressionEndToEnd) {
    const auto sc = ehm::testing::scenario_from(small_block("small-block", "1 mm", "bonded"));
    nlohmann::json summary;
    const auto out = run_quietly(sc, &summary);
    const double want = 10e9 / (1 - 0.04);
    const double got = summary["elastic_modulus_Pa"].get<double>();
    std::printf(
        "small block: nominal modulus %.4g Pa (plane strain E/(1-nu^2) = %.4g), peak strain %.3g\n",
        got, want, summary["peak_strain"].get<double>());
    EXPECT_NEAR(got, want, 0.10 * want);
    // The gauge (rows at a quarter and three quarters of the height) leaves out the compliant
    // rows bonded to the platens.
    const double gauge = summary["gauge_modulus_Pa"].get<double>();
    std::printf("small block: gauge modulus %.4g Pa (%+.2f %%)\n", gauge, 100 * (gauge / want - 1));
    EXPECT_NEAR(gauge, want, 0.02 * want); // measured -0.35 % (the platens: -7.6 %)
    // Equilibrium: the reaction-based stress against the probe in the middle, last output.
    const double nominal = last_row_field(out / "history.csv", 3),
                 middle = -last_row_field(out / "probes" / "middle.csv", 2); // compression positive
    std::printf("small block: nominal stress %.4g Pa, probe sigma_yy %.4g Pa\n", nominal, middle);
    EXPECT_NEAR(nominal, middle, 0.03 * nominal);
    EXPECT_NEAR(summary["peak_strain"].get<double>(), 2 * 0.05 * 3.2e-4 / 0.032, 1e-3);
    for (const char *f : {"summary.json", "history.csv", "fields.pvd", "probes/middle.csv",
                          "scenario.resolved.toml"})
        EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
    std::filesystem::remove_all(out);
}

// Contact platens (loading.platens.interface = "contact"): the rock's end rows are free
// surfaces that the platens press, so the ends are not the compliant bonded rows above. The
// nominal modulus against E / (1 - nu^2) at 2, 1 and 0.5 mm spacing: the error is what is
// left of the free surfaces' boundary layer (about 0.7 spacings, as under edge tractions,
// docs/model.md) and must fall with the spacing; bonded platens at 1 mm beside it. Measured:
// contact -6.2 / -2.4 / -1.0 %, bonded -7.6 % at 1 mm.
TEST(SolidRun, ContactPlatensDoNotSoftenTheEnds) {
    const double want = 10e9 / (1 - 0.04);
    const auto error = [&](const char *spacing, const char *interface) {
        nlohmann::json summary;
        const auto out = run_quietly(
            ehm::testing::scenario_from(small_block("contact-platens", spacing, interface)),
            &summary);
        std::filesystem::remove_all(out);
        const double e = summary["elastic_modulus_Pa"].get<double>() / want - 1;
        std::printf("%s platens at %s: nominal modulus %+.2f %%\n", interface, spacing, 100 * e);
        return e;
    };
    const double coarse = error("2 mm", "contact"), mid = error("1 mm", "contact"),
                 fine = error("0.5 mm", "contact"), bonded = error("1 mm", "bonded");
    EXPECT_LT(std::abs(fine), 0.015);
    EXPECT_LT(std::abs(mid), 0.03);
    EXPECT_LT(std::abs(mid), 0.5 * std::abs(bonded)); // the bonded rows: -7.6 %
    // First order: each halving of the spacing at least 1.8 times smaller (measured 2.6, 2.4).
    EXPECT_GT(std::abs(coarse), 1.8 * std::abs(mid));
    EXPECT_GT(std::abs(mid), 1.8 * std::abs(fine));
}

// A column standing on a fixed base under its own weight (body force b per unit volume,
// free sides, damped to rest): equilibrium alone gives sigma_yy(y) = -b (H - y) away from the
// base, whatever the constants.
TEST(SolidRun, ColumnUnderBodyForceCarriesItsWeight) {
    const auto sc = ehm::testing::scenario_from(R"(
name = "column"
[domain]
box = [["0 m", "0 m"], ["0.08 m", "0.4 m"]]
spacing = "0.01 m"
[material]
density = "1000 kg/m3"
young_modulus = "10 MPa"
poisson_ratio = 0.25
[mechanics]
damping = "200 1/s"
[loading]
body_force = ["0 N/m3", "-2e4 N/m3"]
fixed = [{ box = [["0 m", "0 m"], ["0.08 m", "0.03 m"]] }]
[time]
end_time = "0.3 s"
[output]
every = 100000
images = false
probes = [{ name = "mid", at = ["0.04 m", "0.2 m"] }, { name = "upper", at = ["0.04 m", "0.3 m"] }]
)");
    const auto out = run_quietly(sc);
    for (const auto &[name, y] : {std::pair{"mid", 0.2}, std::pair{"upper", 0.3}}) {
        const double syy = last_row_field(out / "probes" / (std::string(name) + ".csv"), 2),
                     want = -2e4 * (0.4 - y);
        std::printf("column under its weight, y = %.2f m: sigma_yy %.4g Pa (equilibrium %.4g Pa)\n",
                    y, syy, want);
        EXPECT_NEAR(syy, want, 0.05 * std::abs(want));
    }
    std::filesystem::remove_all(out);
}
