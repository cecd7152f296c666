// End-to-end checks of the hydro-mechanical coupling (sim/hydro_coupling.hpp) against
// independent solutions.
#include "ehm/config/document.hpp"
#include "ehm/coupling/hydro_coupling.hpp"
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <sstream>

using namespace ehm;
using ehm::testing::scenario_from;

namespace {

// A square plate with a water-filled circular hole; the rock is impermeable (kappa_s = 0 and no
// damaged-domain permeability), so the hole's water acts on the plate only through the pore
// pressure force on the particles next to it, and the plate relaxes (mass damping) to the
// static state.
std::string pressurised_hole(double radius_mm, double half_mm, double end_time,
                             const std::string &extra = "") {
    return fmt::format(R"(name = "lame"
[domain]
box = [["0 mm", "0 mm"], ["{0} mm", "{0} mm"]]
spacing = "1 mm"
[hydraulics]
permeability = "0 m/s"
aperture = "0 m"
[material]
density = "2500 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.25
[mechanics]
damping = "1e5 1/s"
[[flaws]]
shape = "circle"
center = ["{1} mm", "{1} mm"]
radius = "{2} mm"
water_pressure = "1 MPa"
[time]
end_time = "{4} s"
{3}
)",
                       2 * half_mm, half_mm, radius_mm, extra, end_time);
}

struct Relaxed {
    std::unique_ptr<SolidSetup<2>> setup;
    std::unique_ptr<HydroCoupling<2>> coupling;
};

Relaxed relax(const Scenario &sc) {
    Relaxed r;
    r.setup = build_solid<2>(sc);
    auto &solid = *r.setup->solid;
    const double dt = 0.5 * solid.stable_step();
    r.coupling = std::make_unique<HydroCoupling<2>>(sc, *r.setup, dt);
    solid.evaluate_forces();
    for (long s = 1; s * dt <= *sc.end_time; ++s) {
        r.coupling->advance_to(s * dt);
        solid.step(dt);
    }
    return r;
}

} // namespace

// coupling.flaw_water = "pore_pressure" (the paper's reading): water in a hole of dry,
// impermeable rock has no pore pressure to act through, so the plate does not move at all.
TEST(CoupledRun, WaterFilledHoleInImpermeableRockDoesNotMoveInThePorePressureReading) {
    const auto sc = scenario_from(
        pressurised_hole(8.0, 40.0, 2e-4, "[coupling]\nflaw_water = \"pore_pressure\"\n"));
    const auto r = relax(sc);
    const auto &parts = r.setup->particles;
    double largest = 0.0;
    for (Index i = 0; i < parts.owned; ++i)
        largest = std::max(largest, (r.setup->solid->position()[i] - parts.position[i]).norm());
    // The same plate with the face load opens (the Lame test below checks by how much).
    const auto t = relax(scenario_from(pressurised_hole(8.0, 40.0, 2e-4)));
    double opened = 0.0;
    for (Index i = 0; i < parts.owned; ++i)
        opened = std::max(opened, (t.setup->solid->position()[i] - parts.position[i]).norm());
    std::printf("largest displacement: %.3g m (the face load: %.3g m)\n", largest, opened);
    EXPECT_GT(opened, 1e-7);
    EXPECT_LT(largest, 1e-9 * opened); // round-off of F = I in the reference state
}

// Lame: a hole of radius a under internal pressure p in a plate (outer radius b, free): in
// plane strain sigma_theta = A + B / r^2, sigma_r = A - B / r^2, u_r = (1 + nu)/E ((1 - 2 nu) A r
// + B / r), A = p a^2 / (b^2 - a^2), B = A b^2; at the edge sigma_theta = p (b^2 + a^2)/(b^2 -
// a^2). The square plate is read as the circle of its area, b = 2 half / sqrt(pi) (a 96 and a
// 160 mm plate moved the fitted edge value by 0.4 and 0.8 %), the hole as the circle of its
// lattice cells. Hoop stress on the line through the centre (sigma_yy there), the mean of the
// two particle rows either side, both sides of the hole; the opening at the face (further out
// the displacements pair up column by column, an odd-even pattern of up to 14 %, so only the
// face is compared).
TEST(CoupledRun, PressurisedHoleOpensAndItsHoopStressFollowsLame) {
    const double a_nominal = 8.0, half = 40.0, p = 1e6, nu = 0.25, young = 10e9;
    const double b = 2.0 * half / std::sqrt(M_PI); // the circle of the plate's area
    const auto sc = scenario_from(pressurised_hole(a_nominal, half, 8e-4));
    const auto r = relax(sc);
    const auto &parts = r.setup->particles;
    const auto &solid = *r.setup->solid;
    // The hole as discretised: the lattice cells whose centres lie inside the circle (208 for
    // a radius of 8 spacings), read as a circle of the same area.
    const double a = std::sqrt(double(r.coupling->model().reservoirs) / M_PI);
    const double big_a = p * a * a / (b * b - a * a), big_b = big_a * b * b;
    auto hoop = [&](double x) { return big_a + big_b / (x * x); };
    auto opening = [&](double x) {
        return (1 + nu) / young * ((1 - 2 * nu) * big_a * x + big_b / x) * 1e-3; // m (x in mm)
    };
    std::printf("hole radius %.0f spacings, as discretised %.3f; plate %.0f x %.0f spacings\n",
                a_nominal, a, 2 * half, 2 * half);
    double fit_sum = 0.0;
    int fit_count = 0;
    for (int k = 8; k < 20; ++k) {
        const double x = k + 0.5; // particle column, mm from the centre
        double stress = 0.0, u = 0.0;
        int count = 0;
        for (Index i = 0; i < parts.owned; ++i) {
            const Vec<2> q = parts.position[i] * 1e3 - Vec<2>(half, half);
            if (std::abs(std::abs(q.x()) - x) < 0.01 && std::abs(q.y()) < 0.51) {
                stress += solid.cauchy()[i](1, 1) - r.coupling->pressure(i);
                u += (solid.position()[i].x() - parts.position[i].x()) * (q.x() > 0 ? 1 : -1);
                ++count;
            }
        }
        ASSERT_EQ(count, 4);
        stress /= count, u /= count;
        const double rr = std::hypot(x, 0.5);
        std::printf("r = %5.2f mm: hoop %.4f MPa (Lame %.4f, %+.1f %%), opening %.4g m (Lame "
                    "%.4g, %+.1f %%)\n",
                    rr, stress * 1e-6, hoop(rr) * 1e-6, 100 * (stress / hoop(rr) - 1), u,
                    opening(rr), 100 * (u / opening(rr) - 1));
        EXPECT_GT(u, 0.0) << "the pressure pushes the hole's faces apart";
        if (k == 8) // the face itself
            EXPECT_NEAR(u, opening(rr), 0.10 * opening(rr));
        if (rr >= a + 3.0) { // three spacings from the edge and beyond: outside the loaded rows
            EXPECT_NEAR(stress, hoop(rr), 0.10 * hoop(rr)) << "r = " << rr;
            fit_sum += (stress - big_a) * rr * rr, ++fit_count;
        }
    }
    // The edge value of the fitted A + C / r^2 against Lame's p (b^2 + a^2)/(b^2 - a^2).
    const double edge = big_a + fit_sum / fit_count / (a * a);
    std::printf("hoop stress at the edge, fitted: %.4f MPa (Lame %.4f, %+.1f %%)\n", edge * 1e-6,
                hoop(a) * 1e-6, 100 * (edge / hoop(a) - 1));
    EXPECT_NEAR(edge, hoop(a), 0.10 * hoop(a));
}

namespace {
using ehm::testing::slurp;
} // namespace

// The shared small fracture run with its flaw water-filled at 1 MPa (the damaged-domain
// permeability lowered, by a smaller aperture, so that the seepage takes one or two steps per
// mechanical step): 600 steps equal 300 resumed to 600, and 1 thread equals 2, bit for bit. The
// flaw's pressure cracks the sample between steps 200 and 400, so the split falls while links
// break and the permeability follows them.
namespace {
Scenario small_coupled(const std::string &name, long steps, bool implicit = false) {
    const std::string file = std::string(EHM_SOURCE_DIR) + "/tests/data/small_crack.toml";
    std::vector<std::string> sets{"name=" + name,
                                  "time.steps=" + std::to_string(steps),
                                  "hydraulics.permeability=1e-8 m/s",
                                  "hydraulics.aperture=2.5e-6 m",
                                  "flaws.0.water_pressure=1 MPa",
                                  "output.every=150",
                                  "output.checkpoint.every=1000",
                                  "output.fields=[\"pressure\", \"stress\", \"osmotic_force\"]"};
    if (implicit) // the operator is assembled again after breaks and on resume
        sets.insert(sets.end(), {"seepage.integration=implicit", "coupling.seepage_dt=5e-7 s"});
    return load_scenario(file, sets);
}
} // namespace

TEST(CoupledRun, ResumesBitIdenticallyAndDoesNotDependOnTheThreadCount) {
    auto scenario = [](const std::string &name, long steps) { return small_coupled(name, steps); };
    nlohmann::json summary;
    const auto whole = ehm::testing::run_quietly(scenario("coupled-whole", 600), &summary);
    EXPECT_GT(summary["fracture"]["tension_breaks"].get<long>(), 100);
    EXPECT_GT(summary["coupling"]["seepage_steps"].get<long>(), 600);
    EXPECT_NEAR(summary["pore_pressure_peak_Pa"].get<double>(), 1e6, 0.01e6);
    const auto split = ehm::testing::run_quietly(scenario("coupled-split", 300));
    RunOptions opt;
    opt.out = split;
    opt.quiet = true;
    opt.resume = true;
    const auto resumed = run_scenario(scenario("coupled-split", 600), opt);
    EXPECT_EQ(resumed["resumed_from_step"].get<long>(), 300);
    const auto sc1 = scenario("coupled-one-thread", 600);
    const auto one = std::filesystem::temp_directory_path() / "ehm-test-coupled-one-thread";
    std::filesystem::remove_all(one);
    RunOptions serial;
    serial.out = one;
    serial.quiet = true;
    serial.threads = 1;
    run_scenario(sc1, serial);
    for (const char *f :
         {"history.csv", "cracks.csv", "probes/tip.csv", "fields/frame_000600.vtu", "fields.pvd"}) {
        EXPECT_EQ(slurp(whole / f), slurp(split / f)) << f;
        EXPECT_EQ(slurp(whole / f), slurp(one / f)) << f;
    }
}

// The same split with implicit seepage, a step every few mechanical steps.
TEST(CoupledRun, ImplicitSeepageResumesBitIdentically) {
    const auto whole =
        ehm::testing::run_quietly(small_coupled("coupled-implicit-whole", 600, true));
    const auto split =
        ehm::testing::run_quietly(small_coupled("coupled-implicit-split", 300, true));
    RunOptions opt;
    opt.out = split;
    opt.quiet = true;
    opt.resume = true;
    const auto resumed = run_scenario(small_coupled("coupled-implicit-split", 600, true), opt);
    EXPECT_EQ(resumed["resumed_from_step"].get<long>(), 300);
    EXPECT_GT(resumed["coupling"]["linear_iterations"].get<long>(), 0);
    for (const char *f : {"history.csv", "cracks.csv", "fields/frame_000600.vtu"})
        EXPECT_EQ(slurp(whole / f), slurp(split / f)) << f;
}

// Paper 4.1 at 2 mm (the example's 0.75 mm coarsened): the largest seepage force after 1 ms scales
// with the flaw pressure exactly (the seepage is linear in the held heads) and falls as the
// permeability rises (the pressure front is wider), as the paper reports.
TEST(FlawSeepage, SeepageForceIsLinearInThePressureAndFallsAsThePermeabilityRises) {
    const std::string file = std::string(EHM_SOURCE_DIR) + "/examples/flaw_seepage.toml";
    auto largest = [&](const std::string &name, const std::string &set) {
        nlohmann::json s;
        ehm::testing::run_quietly(load_scenario(file, {"name=" + name, "domain.spacing=2 mm",
                                                       "output.images=false", set}),
                                  &s);
        return s["osmotic_force_max_N_per_m3"].get<double>();
    };
    const double low = largest("flaw-seepage-low", "hydraulics.permeability=1e-9 m/s");
    const double mid = largest("flaw-seepage-mid", "hydraulics.permeability=1e-8 m/s");
    const double high = largest("flaw-seepage-high", "hydraulics.permeability=1e-7 m/s");
    const double tripled = largest("flaw-seepage-tripled", "flaws.0.water_pressure=1.5 MPa");
    std::printf("largest seepage force: %.4g, %.4g, %.4g N/m^3 at 1e-9, 1e-8, 1e-7 m/s; %.4g at "
                "1.5 MPa\n",
                low, mid, high, tripled);
    EXPECT_NEAR(tripled, 3.0 * mid, 1e-6 * tripled);
    EXPECT_GT(low, mid);
    EXPECT_GT(mid, high);
}

// water_pressure = { value, ramp }: the flaw's held pressure is value (1 - cos(pi t / ramp)) / 2
// until the ramp ends, then value (the largest pressure of the sample, the Brookshaw scheme
// being monotone).
TEST(FlawSeepage, RampedFlawPressureRisesAsACosineToItsValue) {
    const std::string file = std::string(EHM_SOURCE_DIR) + "/examples/flaw_seepage.toml";
    const auto out = ehm::testing::run_quietly(load_scenario(
        file, {"name=flaw-seepage-ramp", "domain.spacing=1.5 mm", "output.images=false",
               "flaws.0.water_pressure={ value = \"2 MPa\", ramp = \"0.5 ms\" }",
               "time.end_time=0.6 ms", "output.times=[\"0.25 ms\"]"}));
    const auto time = ehm::testing::csv_column(out / "history.csv", "time_s");
    const auto largest = ehm::testing::csv_column(out / "history.csv", "max_pressure_Pa");
    ASSERT_EQ(time.size(), 3u);
    EXPECT_NEAR(largest[0], 0.0, 1e-9);
    EXPECT_NEAR(time[1], 0.25e-3, 1e-12);
    EXPECT_NEAR(largest[1], 2e6 * 0.5 * (1 - std::cos(M_PI * 0.5)), 1e-6 * 2e6);
    EXPECT_NEAR(largest[2], 2e6, 1e-6 * 2e6);
}

// Eqs 20-22 in a coupled run: under a uniform strain (no damage) every rock particle's
// permeability is kappa_s exp(a sigma'_m / H'), sigma'_m the mean effective stress (tension
// positive, plane strain sigma_zz included) computed here from the Almansi strain of the
// imposed F and Lame's constants, and it follows the stress at the next seepage step. A pore
// pressure of 1 MPa everywhere changes nothing: Eq 20 reads the effective stress.
TEST(CoupledRun, PermeabilityFollowsTheMeanEffectiveStress) {
    const double kappa0 = 1e-8, a = 2.0, modulus = 10e6, young = 10e9, nu = 0.25;
    const auto sc = scenario_from(fmt::format(R"(name = "eq20"
[domain]
box = [["0 mm", "0 mm"], ["10 mm", "10 mm"]]
spacing = "1 mm"
[hydraulics]
permeability = "{} m/s"
initial_pressure = "1 MPa"
stress_permeability = {{ a = {}, biot_modulus = "{} Pa" }}
[material]
density = "2500 kg/m3"
young_modulus = "{} Pa"
poisson_ratio = {}
[time]
steps = 10
)",
                                              kappa0, a, modulus, young, nu));
    const double lambda = young * nu / ((1 + nu) * (1 - 2 * nu)), shear = young / (2 * (1 + nu));
    auto expected = [&](double sx, double sy) { // stretches of F = diag(sx, sy)
        const double ex = 0.5 * (1 - 1 / (sx * sx)), ey = 0.5 * (1 - 1 / (sy * sy));
        const double tr = ex + ey;
        const double mean = (2 * shear * tr + 3 * lambda * tr) / 3.0; // xx + yy + zz, over 3
        return kappa0 * std::exp(a * mean / modulus);
    };
    auto setup = build_solid<2>(sc);
    auto &solid = *setup->solid;
    auto strain = [&](double sx, double sy) {
        for (Index i = 0; i < setup->particles.owned; ++i) {
            const auto &x0 = setup->particles.position[i];
            solid.position()[i] = Vec<2>(sx * x0.x(), sy * x0.y());
        }
        solid.evaluate_forces();
    };
    strain(0.999, 0.998); // compression: the pores close
    const double dt = 0.5 * solid.stable_step();
    HydroCoupling<2> coupling(sc, *setup, dt);
    const double closed = expected(0.999, 0.998);
    EXPECT_LT(closed, 0.5 * kappa0);
    for (Index i = 0; i < setup->particles.owned; ++i)
        ASSERT_NEAR(coupling.permeability(i), closed, 1e-6 * closed) << i;
    strain(1.0005, 1.0); // tension: they open, from the next seepage step on
    coupling.advance_to(2.0 * coupling.seepage_dt());
    const double open = expected(1.0005, 1.0);
    EXPECT_GT(open, kappa0);
    for (Index i = 0; i < setup->particles.owned; ++i)
        ASSERT_NEAR(coupling.permeability(i), open, 1e-6 * open) << i;
}

// The Biot source and Eq 20 with fracture, split at a step whose fracture scan broke links: the
// resumed run writes what the whole run writes. Eq 20 without the Biot source reads F and the
// stresses of the last evaluation before the first resumed step (after breaks they belong to
// the gradients before them, so the checkpoint holds them); with it, the particles whose
// volumes are to be re-read come from the checkpoint.
namespace {
void split_across_breaks(const std::string &name, bool biot) {
    auto scenario = [&](const std::string &run, long steps) {
        const std::string file = std::string(EHM_SOURCE_DIR) + "/tests/data/small_crack.toml";
        return load_scenario(file,
                             {"name=" + run, "time.steps=" + std::to_string(steps),
                              "hydraulics.permeability=1e-8 m/s", "hydraulics.aperture=2.5e-6 m",
                              "flaws.0.water_pressure=1 MPa", "output.every=150",
                              "output.checkpoint.every=1000",
                              "output.fields=[\"pressure\", \"permeability\", \"stress\"]",
                              std::string("coupling.biot_source=") + (biot ? "true" : "false"),
                              "coupling.osmotic_force=false", "hydraulics.stress_permeability.a=1",
                              "hydraulics.stress_permeability.biot_modulus=100 MPa"});
    };
    const auto whole = ehm::testing::run_quietly(scenario(name + "-whole", 600));
    const auto break_steps = ehm::testing::csv_column(whole / "cracks.csv", "step");
    long split = 0;
    for (double st : break_steps)
        if (st >= 200 && st <= 450) {
            split = static_cast<long>(st);
            break;
        }
    ASSERT_GT(split, 0) << "no links broke between steps 200 and 450";
    const auto part = ehm::testing::run_quietly(scenario(name + "-split", split));
    RunOptions opt;
    opt.out = part;
    opt.quiet = true;
    opt.resume = true;
    const auto resumed = run_scenario(scenario(name + "-split", 600), opt);
    EXPECT_EQ(resumed["resumed_from_step"].get<long>(), split);
    for (const char *f : {"history.csv", "cracks.csv", "fields/frame_000600.vtu"})
        EXPECT_TRUE(slurp(whole / f) == slurp(part / f)) << f << ", split at step " << split;
    // The first part's last step wrote a frame (and a probe row) the whole run did not write
    // (every 150 steps): without that row the probes agree.
    auto lines = [](const std::string &text) {
        std::vector<std::string> out;
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);)
            out.push_back(l);
        return out;
    };
    const auto a = lines(slurp(whole / "probes/tip.csv"));
    auto b = lines(slurp(part / "probes/tip.csv"));
    if (split % 150 != 0) {
        ASSERT_EQ(b.size(), a.size() + 1);
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a[k] != b[k]) {
                b.erase(b.begin() + static_cast<long>(k));
                break;
            }
        b.resize(a.size());
    }
    EXPECT_TRUE(a == b) << "probes/tip.csv, split at step " << split;
}
} // namespace

TEST(CoupledRun, BiotSourceAndEq20ResumeBitIdenticallyAcrossBreaks) {
    split_across_breaks("biot", true);
}

TEST(CoupledRun, Eq20ResumesBitIdenticallyAcrossBreaks) {
    split_across_breaks("eq20", false);
}

// The summary's modulus of a wet run (docs/model.md, Nominal curve): the flaw water of the
// traction reading pushes the platens before they move (an offset of the whole curve, which
// gave 0.17 GPa for this 10.2 GPa rock when the fit started at zero strain); the loading
// branch's slope must be that of the dry twin. The 4.2 sample at 1.5 mm, elastic (2500
// steps of 1e-7 s: 0.18 % nominal strain, below the first crack). Measured: dry 6.77 GPa, wet
// 6.70 GPa (-1.1 %); the coarse rows next to the platens make both low (docs/validation.md).
TEST(CoupledRun, WetSampleHasTheModulusOfItsDryTwin) {
    auto modulus = [](const std::string &name, const std::string &water) {
        const auto sc = load_scenario(
            std::string(EHM_SOURCE_DIR) + "/examples/single_flaw.toml",
            {"name=" + name, "domain.spacing=1.5 mm", "time.steps=2500", "output.every=2500",
             "output.images=false", "output.fields=[]",
             "coupling.flaw_water=traction", "flaws.0.water_pressure=" + water});
        nlohmann::json summary;
        ehm::testing::run_quietly(sc, &summary);
        return summary["elastic_modulus_Pa"].get<double>();
    };
    const double dry = modulus("modulus-dry-twin", "0 MPa");
    const double wet = modulus("modulus-wet-twin", "2 MPa");
    std::printf("summary modulus: dry %.4g GPa, wet (2 MPa, traction) %.4g GPa\n", dry * 1e-9,
                wet * 1e-9);
    EXPECT_GT(dry, 0.5 * 10.2e9); // a fitted slope, not a degenerate one (the coarse platen rows are compliant)
    EXPECT_NEAR(wet / dry, 1.0, 0.03);
}
