// The run-time guards (docs/reliability.md) end to end: runs that legitimately reach heads far
// above their initial ones, or that nothing but flaw water loads, run to their end; a diverging
// explicit seepage step and a runaway skeleton are still stopped.
#include "column_scenario.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "ehm/sim/head_bounds.hpp"
#include "ehm/sim/seepage_stage.hpp"
#include "ehm/sim/solid_stage.hpp"
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tuple>

using namespace ehm;
using ehm::testing::csv_column;
using ehm::testing::run_quietly;
using ehm::testing::scenario_from;

namespace {

// The column of the column tests (column_scenario.hpp) from a dry start, 20 particles long,
// its left edge held at `pressure` (mirror ghosts: no particle holds it), output every 0.01 s.
Scenario held_column(double pressure, const std::string &scheme, const std::string &integration) {
    auto sc = scenario_from(ehm::testing::column_scenario(20, scheme, integration, 2, pressure) +
                            "[output]\nevery = \"0.01 s\"\nimages = false\n");
    sc.name = fmt::format("guard-column-{:.0f}-{}-{}", pressure * 1e-6, scheme, integration);
    return sc;
}

using ColumnCase = std::tuple<double, std::string, std::string>; // pressure, scheme, integration

class HeldColumn : public ::testing::TestWithParam<ColumnCase> {};

// Failed before the guard took its scale from the held edges: with the largest initial head
// (1 m) as its scale, 20 MPa (2039 m) was read as divergence at the first output.
TEST_P(HeldColumn, RunsToItsEnd) {
    const auto &[pressure, scheme, integration] = GetParam();
    const auto sc = held_column(pressure, scheme, integration);
    nlohmann::json summary;
    const auto start = std::chrono::steady_clock::now();
    const auto out = run_quietly(sc, &summary);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto max_p = csv_column(out / "history.csv", "max_pressure_Pa");
    const double highest = *std::max_element(max_p.begin(), max_p.end());
    std::printf("column held at %.0f MPa (%s, %s): %ld steps, max pressure %.4g MPa, %.2f s\n",
                pressure * 1e-6, scheme.c_str(), integration.c_str(), summary["steps"].get<long>(),
                highest * 1e-6, wall);
    EXPECT_EQ(summary["status"], "completed");
    EXPECT_NEAR(summary["simulated_time_s"].get<double>(), 0.05, 1e-12);
    EXPECT_GT(highest, 0.5 * pressure); // the held edge's water has come in
    // The maximum principle, with the scheme's overshoot (head_bounds.hpp).
    EXPECT_LT(highest, (scheme == "brookshaw" ? 1.001 : 3.0) * pressure);
    std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Guard, HeldColumn,
                         ::testing::Combine(::testing::Values(20e6, 100e6),
                                            ::testing::Values("paper", "brookshaw"),
                                            ::testing::Values("implicit", "explicit")));

// An explicit step above the stable one (the permeability raised 4-fold after the step was
// chosen, which the scenario reader would refuse) diverges, and the guard stops it.
TEST(Guard, ExplicitStepAboveTheStableOneIsStopped) {
    const auto sc = held_column(20e6, "brookshaw", "explicit");
    auto sample = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *sample);
    SeepageStage<2> stage(sc, *sample, run);
    auto raised = sample->seepage->permeability();
    for (double &k : raised)
        k *= 4.0;
    sample->seepage->set_permeability(raised);
    GuardFailure failure;
    long steps = 0;
    for (; steps < 2000 && !failure.failed(); ++steps) {
        run.step(1e30);
        stage.guard(failure);
    }
    std::printf("explicit step %.3g s at 4x the permeability: stopped after %ld steps: %s\n",
                run.planned_dt(), steps, failure.what.c_str());
    EXPECT_EQ(failure.who, "seepage");
    EXPECT_LT(steps, 200);
    EXPECT_NE(failure.what.find("a stable run reaches"), std::string::npos);
}

// The same column at its own stable step never trips the guard, step by step.
TEST(Guard, StableExplicitStepIsNeverStopped) {
    const auto sc = held_column(100e6, "paper", "explicit");
    auto sample = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *sample);
    SeepageStage<2> stage(sc, *sample, run);
    GuardFailure failure;
    for (long s = 0; s < 2000 && !failure.failed(); ++s) {
        run.step(1e30);
        stage.guard(failure);
    }
    EXPECT_FALSE(failure.failed()) << failure.what;
}

// A water-filled hole in permeable rock, no platens, no tractions: the flaw water is the only
// load. Read as pore pressure (and without Eq 16's force of the initial jump) it reaches the
// rock only at the first seepage step, a few mechanical steps in, so the first steps' work is
// zero and their kinetic energy round-off (2.4e-26 J), which the guard once read as a runaway
// at step 1.
std::string flaw_water_alone(const std::string &reading, bool biot) {
    return fmt::format(R"(name = "guard-flaw-water-{0}{1}"
[domain]
box = [["0 mm", "0 mm"], ["32 mm", "32 mm"]]
spacing = "1 mm"
[hydraulics]
permeability = "1e-6 m/s"
[[hydraulics.boundaries]]
where = {{ edge = "left" }}
pressure = 0
[[hydraulics.boundaries]]
where = {{ edge = "right" }}
pressure = 0
[material]
density = "2500 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.25
[mechanics]
damping = "1e4 1/s"
[seepage]
integration = "implicit"
[coupling]
flaw_water = "{0}"
osmotic_force = false
biot_source = {2}
seepage_dt = "{3}"
[[flaws]]
shape = "circle"
center = ["16 mm", "16 mm"]
radius = "4 mm"
water_pressure = "2 MPa"
[time]
steps = 300
[output]
every = 100
images = false
)",
                       reading, biot ? "-biot" : "", biot ? "true" : "false",
                       biot ? "1e-7 s" : "1e-6 s");
}

class FlawWaterAlone : public ::testing::TestWithParam<std::tuple<std::string, bool>> {};

TEST_P(FlawWaterAlone, RunsWithoutBeingStopped) {
    const auto &[reading, biot] = GetParam();
    nlohmann::json summary;
    const auto out = run_quietly(scenario_from(flaw_water_alone(reading, biot)), &summary);
    const auto work = csv_column(out / "history.csv", "external_work_J");
    const auto kinetic = csv_column(out / "history.csv", "kinetic_energy_J");
    std::printf("flaw water alone (%s%s): %ld steps, work %.3g J, kinetic energy %.3g J at the "
                "end, first step %.3g J\n",
                reading.c_str(), biot ? ", Biot source" : "", summary["steps"].get<long>(),
                work.back(), kinetic.back(), kinetic.at(1));
    EXPECT_EQ(summary["status"], "completed");
    EXPECT_EQ(summary["steps"].get<long>(), 300);
    EXPECT_GT(work.back(), 0.0); // the water did push
    EXPECT_GT(kinetic.back(), 0.0);
    std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Guard, FlawWaterAlone,
                         ::testing::Values(std::tuple{std::string("pore_pressure"), false},
                                           std::tuple{std::string("traction"), false},
                                           std::tuple{std::string("pore_pressure"), true}));

// A dry 12 x 12 mm block at 1 mm (E = 10 GPa, nu = 0.25, 2500 kg/m3: c_p = 2191 m/s in plane
// strain) with `extra` (a [loading] table) added.
Scenario dry_block(const std::string &name, const std::string &extra) {
    return scenario_from(fmt::format(R"(name = "{}"
[domain]
box = [["0 mm", "0 mm"], ["12 mm", "12 mm"]]
spacing = "1 mm"
[material]
density = "2500 kg/m3"
young_modulus = "10 GPa"
poisson_ratio = 0.25
{}[time]
steps = 1
)",
                                     name, extra));
}

// Steps a solid stage at dt until its guard fails or max_steps pass; returns the steps taken.
long step_until_guard(SolidStage<2> &stage, double dt, long max_steps, GuardFailure &failure) {
    long step = 0;
    while (step < max_steps && !failure.failed()) {
        StepWindow w;
        w.step = ++step;
        w.dt = dt;
        stage.begin_step(w);
        stage.drift(w);
        stage.kick(w);
        stage.guard(failure);
    }
    return step;
}

// A dry block stepped at three times its stable step: the energy check stops it within a few
// steps, with a body force too (which the guard once skipped).
class RunawaySolid : public ::testing::TestWithParam<bool> {};

TEST_P(RunawaySolid, IsStoppedByTheEnergyCheck) {
    const bool body = GetParam();
    const auto sc = dry_block("guard-runaway", body ? "[loading]\nbody_force = [\"0 N/m3\", "
                                                      "\"-2e4 N/m3\"]\n"
                                                    : "");
    auto setup = build_solid<2>(sc);
    const double stable = setup->solid->stable_step();
    FieldStore store;
    SolidStage<2> stage(sc, *setup, store, 3.0 * stable, stable);
    stage.start();
    GuardFailure failure;
    const long step = step_until_guard(stage, 3.0 * stable, 200, failure);
    std::printf("runaway solid%s: stopped at step %ld: %s\n", body ? " under a body force" : "",
                step, failure.what.c_str());
    EXPECT_EQ(failure.who, "solid");
    EXPECT_LT(step, 50);
    EXPECT_NE(failure.what.find("kinetic energy"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Guard, RunawaySolid, ::testing::Bool());

// The speed check: a block translating rigidly faster than its P-wave speed (c_p = 2191 m/s
// for M = 12 GPa, 2500 kg/m3) is stopped at the first check, though nothing else is wrong (no
// work done, no strain: the energy check cannot see it); one at 0.7 c_p runs on.
class FastSolid : public ::testing::TestWithParam<double> {};

TEST_P(FastSolid, IsStoppedAboveThePWaveSpeed) {
    const double speed = GetParam();
    const auto sc =
        dry_block("guard-fast",
                  fmt::format("[loading]\ninitial_velocity = [\"{} m/s\", \"0 m/s\"]\n", speed));
    auto setup = build_solid<2>(sc);
    const double stable = setup->solid->stable_step();
    FieldStore store;
    SolidStage<2> stage(sc, *setup, store, 0.5 * stable, stable);
    stage.start();
    GuardFailure failure;
    const long step = step_until_guard(stage, 0.5 * stable, 20, failure);
    const double cp = std::sqrt(12e9 / 2500.0);
    std::printf("solid at %.0f m/s (c_p %.0f m/s): %s\n", speed, cp,
                failure.failed() ? failure.what.c_str() : "ran its 20 steps");
    if (speed > cp) {
        EXPECT_EQ(step, 1);
        EXPECT_NE(failure.what.find("exceeds the P-wave speed 2191 m/s"), std::string::npos)
            << failure.what;
    } else {
        EXPECT_FALSE(failure.failed()) << failure.what;
    }
}

INSTANTIATE_TEST_SUITE_P(Guard, FastSolid, ::testing::Values(1500.0, 3000.0));

// The guard's scale from the given pressures (head_bounds.hpp): the held edges, a ramped
// flaw's target and the initial pressure all count; the paper scheme's overshoot widens it.
TEST(Guard, ScaleCountsEveryGivenPressure) {
    const auto sc = scenario_from(R"(name = "scale"
[domain]
box = [[0, 0], [1, 1]]
spacing = 0.1
[hydraulics]
permeability = 1e-6
initial_pressure = "-1 MPa"
[[hydraulics.boundaries]]
where = { edge = "left" }
pressure = "20 MPa"
[[flaws]]
center = [0.5, 0.5]
length = 0.3
width = 0.1
angle = 0
water_pressure = { value = "30 MPa", ramp = "1 s" }
[seepage]
scheme = "brookshaw"
[time]
end_time = 1
)");
    const double g = water_unit_weight;
    const auto bounds = given_head_bounds(sc, {});
    EXPECT_DOUBLE_EQ(bounds.low, -1e6 / g);
    EXPECT_DOUBLE_EQ(bounds.high, 30e6 / g);
    EXPECT_DOUBLE_EQ(bounds.reach(), 30e6 / g + 0.5 * 31e6 / g);
    EXPECT_DOUBLE_EQ(bounds.reach(100.0), 30e6 / g + 0.5 * 31e6 / g + 100.0);
    EXPECT_DOUBLE_EQ(HeadBounds{}.reach(), 1.0); // nothing given: 1 m
}

} // namespace
