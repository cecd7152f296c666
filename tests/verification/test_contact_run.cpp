// Contact of broken links end to end (docs/validation.md, "Contact"), against expectations
// that need no earlier output: a block cut through its width by a closed flaw normal to the
// load carries compression with the intact block's modulus (with damage.broken_links = "free"
// it carries none); a closed cut whose normal lies 20 deg from the load (below phi_r = 30 deg)
// holds, at 45 deg it slides; a frictionless impact across a closed cut conserves energy, and
// friction only dissipates.
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <gtest/gtest.h>

using namespace ehm;
using ehm::testing::csv_column;
using ehm::testing::run_quietly;

namespace {

// A 20 x 40 mm block between platens, 0.5 mm spacing, quasi-static; `flaw` is a [[flaws]]
// table or empty.
std::string cut_block(const std::string &name, const std::string &flaw,
                      const std::string &extra = "") {
    return fmt::format(R"(name = "{}"
[domain]
box = [["0 mm", "0 mm"], ["20 mm", "40 mm"]]
spacing = "0.5 mm"
[material]
density = "2500 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.2
friction_angle = "30 deg"
tensile_strength = "1 GPa"
[mechanics]
damping = "1e5 1/s"
[loading]
platens = {{ top = "-0.05 m/s", bottom = "0.05 m/s" }}
[time]
end_time = "1e-3 s"
[output]
every = 100000
images = false
fields = ["displacement"]
{}
{}
)",
                       name, extra, flaw);
}

std::string closed_cut(double angle_deg) {
    return fmt::format("[[flaws]]\ncenter = [\"10 mm\", \"20 mm\"]\nlength = \"{:.3f} mm\"\n"
                       "width = \"0 mm\"\nangle = \"{} deg\"\n",
                       20.0 / std::cos(angle_deg * M_PI / 180.0) + 2.0, angle_deg);
}

double modulus_of(const std::string &text) {
    nlohmann::json summary;
    run_quietly(ehm::testing::scenario_from(text), &summary);
    return summary["elastic_modulus_Pa"].get<double>();
}

} // namespace

TEST(ContactRun, ClosedCutNormalToTheLoadCarriesCompressionWithTheIntactModulus) {
    const double intact = modulus_of(cut_block("contact-intact", ""));
    const double contact = modulus_of(cut_block("contact-cut", closed_cut(0.0)));
    nlohmann::json free_summary;
    run_quietly(ehm::testing::scenario_from(cut_block(
                    "contact-cut-free", closed_cut(0.0), "[damage]\nbroken_links = \"free\"\n"
                                                         "criteria = [\"tension\"]\n")),
                &free_summary);
    std::printf("nominal modulus: intact %.4g GPa, closed cut with contact %.4g GPa, free %.4g "
                "GPa (peak %.3g MPa)\n",
                intact * 1e-9, contact * 1e-9, free_summary["elastic_modulus_Pa"].get<double>() * 1e-9,
                free_summary["peak_stress_Pa"].get<double>() * 1e-6);
    EXPECT_NEAR(contact / intact, 1.0, 0.05);
    // Free: the halves do not touch, the platens push nothing (the peak is the start's wave).
    EXPECT_LT(free_summary["peak_stress_Pa"].get<double>(), 0.02 * 10e9 * 2.5e-3);
}

// The normal of the cut 20 deg from the load axis: the cut's shear over normal traction is
// tan 20 deg, below tan 30 deg, so it holds; at 45 deg (tan 45 = 1) it slides and the block
// carries little.
TEST(ContactRun, ClosedCutBelowTheFrictionAngleHoldsAndAboveItSlides) {
    const double intact = modulus_of(cut_block("contact-intact-20", ""));
    nlohmann::json held, slid;
    run_quietly(ehm::testing::scenario_from(cut_block("contact-cut-20", closed_cut(20.0))), &held);
    run_quietly(ehm::testing::scenario_from(cut_block("contact-cut-45", closed_cut(45.0))), &slid);
    const double held_peak = held["peak_stress_Pa"], slid_peak = slid["peak_stress_Pa"];
    std::printf("cut at 20 deg: modulus %.4g GPa (intact %.4g), peak %.3g MPa, sliding contacts "
                "%ld; at 45 deg: peak %.3g MPa, sliding %ld\n",
                held["elastic_modulus_Pa"].get<double>() * 1e-9, intact * 1e-9, held_peak * 1e-6,
                held["contact"]["sliding"].get<long>(), slid_peak * 1e-6,
                slid["contact"]["sliding"].get<long>());
    EXPECT_NEAR(held["elastic_modulus_Pa"].get<double>() / intact, 1.0, 0.10);
    EXPECT_LT(slid_peak, 0.35 * held_peak);
    // Where the cut slides, the friction's work on the slip takes a large part of the work put
    // in; where it holds, almost none.
    const double held_share = held["contact"]["dissipated_J"].get<double>() /
                              held["external_work_J"].get<double>();
    const double slid_share = slid["contact"]["dissipated_J"].get<double>() /
                              slid["external_work_J"].get<double>();
    std::printf("friction's share of the work: %.3g at 20 deg, %.3g at 45 deg\n", held_share,
                slid_share);
    EXPECT_LT(held_share, 0.01);
    EXPECT_GT(slid_share, 0.25);
}

namespace {

// A block whose upper part (above a closed cut at y = 5 mm) moves at `velocity` into its
// lower rows, which are held: no viscosity, no damping, no hourglass term.
std::string impact(const std::string &name, const std::string &velocity, double friction_deg) {
    return fmt::format(R"(name = "{}"
[domain]
box = [["0 mm", "0 mm"], ["20 mm", "40 mm"]]
spacing = "0.5 mm"
[material]
density = "2500 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.2
tensile_strength = "1 GPa"
cohesion = "1 GPa"
[damage]
contact = {{ friction_angle = "{} deg" }}
[mechanics]
artificial_viscosity = {{ alpha = 0, beta = 0 }}
hourglass = 0
[loading]
initial_velocity = {}
fixed = [{{ box = [["0 mm", "0 mm"], ["20 mm", "5 mm"]] }}]
[[flaws]]
center = ["10 mm", "5 mm"]
length = "22 mm"
width = "0 mm"
[time]
end_time = "6e-5 s"
[output]
every = 100000
images = false
fields = ["displacement"]
)",
                       name, friction_deg, velocity);
}

struct Energies {
    double initial = 0.0, worst_error = 0.0, dissipated = 0.0, final_kinetic = 0.0;
    bool dissipation_never_falls = true;
};

Energies energies_of(const std::string &text) {
    const auto out = run_quietly(ehm::testing::scenario_from(text));
    const auto h = out / "history.csv";
    const auto kinetic = csv_column(h, "kinetic_energy_J"), strain = csv_column(h, "strain_energy_J");
    const auto stored = csv_column(h, "contact_energy_J"),
               dissipated = csv_column(h, "contact_dissipated_J");
    Energies e;
    e.initial = kinetic.front();
    for (std::size_t k = 0; k < kinetic.size(); ++k) {
        const double total = kinetic[k] + strain[k] + stored[k] + dissipated[k];
        e.worst_error = std::max(e.worst_error, std::abs(total / e.initial - 1.0));
        if (k > 0 && dissipated[k] < dissipated[k - 1])
            e.dissipation_never_falls = false;
    }
    e.dissipated = dissipated.back();
    e.final_kinetic = kinetic.back();
    return e;
}

} // namespace

TEST(ContactRun, FrictionlessImpactConservesEnergyAndFrictionOnlyDissipates) {
    const auto straight = energies_of(impact("contact-impact", R"(["0 m/s", "-1 m/s"])", 0.0));
    // Sideways at twice the closing speed: the tangential spring reaches the cap while the
    // contact loads (beta 2 > tan 30 deg), so the faces slide.
    const auto oblique =
        energies_of(impact("contact-impact-friction", R"(["2 m/s", "-1 m/s"])", 30.0));
    std::printf("frictionless: energy error %.3g %%, kinetic after %.3g of before; with friction: "
                "error %.3g %%, dissipated %.3g of the initial energy\n",
                100 * straight.worst_error, straight.final_kinetic / straight.initial,
                100 * oblique.worst_error, oblique.dissipated / oblique.initial);
    EXPECT_LT(straight.worst_error, 0.01);
    EXPECT_EQ(straight.dissipated, 0.0);
    EXPECT_LT(oblique.worst_error, 0.01);
    EXPECT_GT(oblique.dissipated, 0.01 * oblique.initial);
    EXPECT_TRUE(oblique.dissipation_never_falls);
}
