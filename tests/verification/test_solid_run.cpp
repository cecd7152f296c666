// A solid scenario end to end through the library (platens, nominal stress and strain, the
// curve fit, probes, the output folder). Checks: the nominal strain is the platens'
// kinematics; the nominal stress (platen reaction / width) equals the stress the probe
// reads in the middle of the sample (equilibrium); the nominal modulus is within 10 % of
// E / (1 - nu^2). It is lower than that by about 8 % here because the rock rows bonded to a
// platen compress about 3.5 times more than the bulk (docs/validation.md); the 1 % modulus
// check reads strain gauges away from the platens (tests/unit/test_solid_dynamics.cpp).
#include "ehm/sim/driver.hpp"
#include "scenario_text.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <gtest/gtest.h>

using namespace ehm;

TEST(SolidRun, PlatenCompressionEndToEnd) {
    const auto sc = ehm::testing::scenario_from(R"(
name = "small-block"
[domain]
box = [["0 mm", "0 mm"], ["16 mm", "32 mm"]]
spacing = "1 mm"
[material]
density = "2260 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.2
[mechanics]
damping = "2e4 1/s"
[loading]
platens = { top = "-0.05 m/s", bottom = "0.05 m/s" }
[time]
end_time = "3.2e-4 s"
[output]
every = 400
images = false
probes = [{ name = "middle", at = ["8 mm", "16 mm"] }]
)");
    const auto out = std::filesystem::temp_directory_path() / "ehm-solid-run-test";
    std::filesystem::remove_all(out);
    RunOptions opt;
    opt.out = out;
    opt.quiet = true;
    const auto summary = run_scenario(sc, opt);
    const double want = 10e9 / (1 - 0.04);
    const double got = summary["elastic_modulus_Pa"].get<double>();
    std::printf("small block: nominal modulus %.4g Pa (plane strain E/(1-nu^2) = %.4g), peak strain %.3g\n", got, want,
                summary["peak_strain"].get<double>());
    EXPECT_NEAR(got, want, 0.10 * want);
    // Equilibrium: the reaction-based stress against the probe in the middle, last output.
    std::ifstream history(out / "history.csv"), probe(out / "probes" / "middle.csv");
    std::string line, last_history, last_probe;
    while (std::getline(history, line)) last_history = line;
    while (std::getline(probe, line)) last_probe = line;
    auto field = [](const std::string& row, int k) {
        std::stringstream ss(row);
        std::string cell;
        for (int i = 0; i <= k; ++i) std::getline(ss, cell, ',');
        return std::stod(cell);
    };
    const double nominal = field(last_history, 3), middle = -field(last_probe, 2); // syy, compression positive
    std::printf("small block: nominal stress %.4g Pa, probe sigma_yy %.4g Pa\n", nominal, middle);
    EXPECT_NEAR(nominal, middle, 0.03 * nominal);
    EXPECT_NEAR(summary["peak_strain"].get<double>(), 2 * 0.05 * 3.2e-4 / 0.032, 1e-3);
    for (const char* f : {"summary.json", "history.csv", "fields.pvd", "probes/middle.csv", "scenario.resolved.toml"})
        EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
    std::filesystem::remove_all(out);
}
