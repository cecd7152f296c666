// Fracture end to end against independent expectations (docs/validation.md, "Fracture"):
// a homogeneous bar pulled apart fails when the nominal stress reaches the tensile strength,
// across the bar; a homogeneous block compressed with only the shear criterion fails at the
// Mohr-Coulomb strength 2 c cos(phi) / (1 - sin(phi)); the same seed gives the same crack log
// on one and two threads.
#include "ehm/sim/driver.hpp"
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <omp.h>
#include <sstream>

using namespace ehm;
using ehm::testing::csv_column;
using ehm::testing::run_quietly;

namespace {

// A 20 x 40 mm block between platens, 0.5 mm spacing, quasi-static (mass damping, slow
// platens).
std::string block(const std::string &name, const std::string &criteria, double platen_speed) {
    return "name = \"" + name + R"("
[domain]
box = [["0 mm", "0 mm"], ["20 mm", "40 mm"]]
spacing = "0.5 mm"
[material]
density = "2500 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.2
tensile_strength = "4 MPa"
cohesion = "10 MPa"
friction_angle = "30 deg"
[damage]
criteria = )" +
           criteria + R"(
[mechanics]
damping = "1e5 1/s"
[loading]
platens = { top = ")" +
           std::to_string(platen_speed) + R"( m/s", bottom = ")" + std::to_string(-platen_speed) +
           R"( m/s" }
[output]
every = 100000
images = false
fields = ["damage"]
)";
}

} // namespace

TEST(FractureRun, BarInTensionBreaksAtTheTensileStrengthAcrossTheBar) {
    const auto sc = ehm::testing::scenario_from(block("tension-bar", "[\"tension\"]", 0.02) +
                                                "[time]\nend_time = \"6e-4 s\"\n");
    nlohmann::json summary;
    const auto out = run_quietly(sc, &summary);
    const auto stress = csv_column(out / "history.csv", "stress_Pa"); // compression positive
    const double peak = -*std::min_element(stress.begin(), stress.end());
    EXPECT_NEAR(peak / 4e6, 1.0, 0.05) << "peak tensile nominal stress " << peak;
    EXPECT_LT(std::abs(stress.back()), 0.05 * 4e6) << "the bar is not separated";
    // The breaks form planes normal to the load: in each half of the bar they span the width
    // and lie within two horizons (6 spacings) along the load axis.
    const auto x = csv_column(out / "cracks.csv", "x_m"), y = csv_column(out / "cracks.csv", "y_m");
    ASSERT_GT(x.size(), 40u);
    for (int half = 0; half < 2; ++half) {
        double xlo = 1, xhi = -1, ylo = 1, yhi = -1;
        int count = 0;
        for (std::size_t k = 0; k < x.size(); ++k) {
            if ((y[k] > 0.02) != (half == 1))
                continue;
            ++count;
            xlo = std::min(xlo, x[k]), xhi = std::max(xhi, x[k]);
            ylo = std::min(ylo, y[k]), yhi = std::max(yhi, y[k]);
        }
        if (count == 0)
            continue;
        EXPECT_LT(xlo, 0.0005) << "half " << half;
        EXPECT_GT(xhi, 0.0195) << "half " << half;
        EXPECT_LT(yhi - ylo, 6 * 0.0005) << "half " << half;
    }
    EXPECT_EQ(summary["fracture"]["shear_breaks"], 0);
}

// Eq 27 as written (damage.broken_links = "free"): the homogeneous block breaks everywhere at
// once and, with nothing left between the broken pairs, carries nothing after the peak. With
// contact the broken lattice stays a closed, aligned stack that carries compression (see
// test_contact_run.cpp for what contact must do).
TEST(FractureRun, BlockInCompressionFailsInShearAtTheMohrCoulombStrength) {
    const auto sc = ehm::testing::scenario_from(
        block("shear-block", "[\"shear\"]\nbroken_links = \"free\"", -0.05) +
        "[time]\nend_time = \"2e-3 s\"\n");
    nlohmann::json summary;
    const auto out = run_quietly(sc, &summary);
    const double ucs = 2 * 10e6 * std::cos(M_PI / 6) / (1 - std::sin(M_PI / 6)); // 34.64 MPa
    EXPECT_NEAR(summary["fracture"]["intact_compressive_strength_Pa"].get<double>(), ucs,
                1e-6 * ucs);
    const double peak = summary["peak_stress_Pa"];
    EXPECT_NEAR(peak / ucs, 1.0, 0.10) << "peak " << peak;
    EXPECT_EQ(summary["fracture"]["tension_breaks"], 0);
    EXPECT_GT(summary["fracture"]["shear_breaks"].get<long>(), 100);
    const auto stress = csv_column(out / "history.csv", "stress_Pa");
    EXPECT_LT(stress.back(), 0.2 * peak) << "the block did not fail";
}

TEST(FractureRun, SameSeedGivesTheSameCrackLogOnOneAndTwoThreads) {
    const std::string file = std::string(EHM_SOURCE_DIR) + "/tests/data/small_crack.toml";
    std::string logs[2], histories[2];
    long breaks = 0;
    double dissipated = 0.0;
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        nlohmann::json summary;
        const auto out = run_quietly(
            load_scenario(file, {"name=threads-" + std::to_string(threads), "time.steps=2500"}),
            &summary);
        const auto text = [&](const char *name) {
            std::ifstream in(out / name);
            return std::string(std::istreambuf_iterator<char>(in), {});
        };
        logs[threads - 1] = text("cracks.csv");
        // The contacts' energies and counts too: summed per slot in slot order, not by an
        // OpenMP reduction.
        histories[threads - 1] = text("history.csv");
        breaks = summary["fracture"]["tension_breaks"].get<long>() +
                 summary["fracture"]["shear_breaks"].get<long>();
        if (summary.contains("contact"))
            dissipated = summary["contact"]["dissipated_J"].get<double>();
    }
    omp_set_num_threads(2);
    EXPECT_GT(breaks, 50);
    EXPECT_GT(dissipated, 0.0) << "the contacts of the broken links never slid";
    EXPECT_EQ(logs[0], logs[1]);
    EXPECT_EQ(histories[0], histories[1]);
}
