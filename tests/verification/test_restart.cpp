// A run of N steps equals a run of N/2 steps resumed to N from its checkpoint, bit for bit:
// fields, history and crack log (docs/reliability.md). The split point is an output step of
// both runs, so their output lists agree too.
#include "run_helpers.hpp"
#include "scenario_text.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <iterator>

using namespace ehm;

namespace {

using ehm::testing::slurp;

// Runs `text` for `steps`, then the same run split at steps / 2 and resumed.
// `tag` keeps the output folders of tests that run at the same time apart.
void expect_split_run_identical(const std::string &tag, const std::string &text, long steps,
                                const std::vector<std::string> &files) {
    auto with_steps = [&](const std::string &name, long n) {
        auto t = text;
        t.replace(t.find("NAME"), 4, name);
        t.replace(t.find("STEPS"), 5, std::to_string(n));
        return ehm::testing::scenario_from(t);
    };
    const auto whole = ehm::testing::run_quietly(with_steps(tag + "-whole", steps));
    const auto split_sc = with_steps(tag + "-split", steps / 2);
    const auto split = ehm::testing::run_quietly(split_sc);
    RunOptions opt;
    opt.out = split;
    opt.quiet = true;
    opt.resume = true;
    auto resumed_sc = with_steps(tag + "-split", steps);
    const auto summary = run_scenario(resumed_sc, opt);
    EXPECT_EQ(summary["status"], "completed");
    EXPECT_EQ(summary["resumed_from_step"].get<long>(), steps / 2);
    for (const auto &f : files)
        EXPECT_EQ(slurp(whole / f), slurp(split / f)) << f;
}

} // namespace

TEST(Restart, SeepageImplicitWithGrowingStepsResumesBitIdentically) {
    expect_split_run_identical("restart-seepage", R"(
name = "NAME"
[domain]
box = [[0, 0], [30, 20]]
spacing = 1.0
[hydraulics]
permeability = 1e-6
specific_storage = 1e-5
[[hydraulics.boundaries]]
where = { edge = "left" }
pressure = "2 MPa"
[[flaws]]
center = [15, 10]
length = 8
angle = "30 deg"
[seepage]
integration = "implicit"
dt = 0.5
dt_growth = 1.3
[time]
steps = STEPS
[output]
every = 6
images = false
checkpoint = { every = 4 }
fields = ["pressure", "darcy_velocity"]
lines = [{ name = "mid", from = [0, 10], to = [30, 10], points = 31 }]
)",
                               24,
                               {"history.csv", "lines/mid.csv", "fields/frame_000024.vtu",
                                "fields/frame_000018.vtu", "fields.pvd"});
}

TEST(Restart, SolidFractureResumesBitIdentically) {
    const std::string file = std::string(EHM_SOURCE_DIR) + "/tests/data/small_crack.toml";
    auto scenario = [&](const std::string &name, long steps) {
        return load_scenario(file, {"name=" + name, "time.steps=" + std::to_string(steps),
                                    "output.every=300", "output.checkpoint.every=1000"});
    };
    nlohmann::json whole_summary;
    const auto whole =
        ehm::testing::run_quietly(scenario("restart-solid-whole", 1800), &whole_summary);
    nlohmann::json half;
    const auto split = ehm::testing::run_quietly(scenario("restart-solid-split", 900), &half);
    // The checkpoint carries contacts (their sparse slots, link_contact.hpp): closed and
    // sliding ones, whose springs the resumed run must continue.
    EXPECT_GT(half["contact"]["closed"].get<long>(), 100);
    EXPECT_GT(half["contact"]["sliding"].get<long>(), 10);
    RunOptions opt;
    opt.out = split;
    opt.quiet = true;
    opt.resume = true;
    const auto summary = run_scenario(scenario("restart-solid-split", 1800), opt);
    EXPECT_EQ(summary["resumed_from_step"].get<long>(), 900);
    // Building the run, and for the resumed one reading its checkpoint, is timed apart from
    // the loop.
    EXPECT_GT(half["setup_seconds"].get<double>(), 0.0);
    EXPECT_GT(summary["setup_seconds"].get<double>(), 0.0);
    for (const char *f :
         {"history.csv", "cracks.csv", "probes/tip.csv", "fields/frame_001800.vtu", "fields.pvd"})
        EXPECT_EQ(slurp(whole / f), slurp(split / f)) << f;
    // Resumed again from its last checkpoint, at the last step, with no step left: the
    // summary comes from the restored state alone, the contacts' counts and energies
    // included (their per-slot states are kept, not left to the next force pass).
    const auto again = run_scenario(scenario("restart-solid-split", 1800), opt);
    EXPECT_EQ(again["resumed_from_step"].get<long>(), 1800);
    EXPECT_EQ(again["contact"], whole_summary["contact"]);
    EXPECT_EQ(again["fracture"]["tension_breaks"], whole_summary["fracture"]["tension_breaks"]);
    EXPECT_EQ(slurp(whole / "history.csv"), slurp(split / "history.csv"));
}

// The breakdown of a pressurised hole (fracture.breakdown) is kept in the checkpoint: a run
// resumed after the wall broke reports the same breakdown as the whole run.
TEST(Restart, BreakdownResumesWithTheSameSummary) {
    const std::string file = std::string(EHM_SOURCE_DIR) + "/examples/borehole_breakdown.toml";
    // A 24 mm block with a 3 mm hole, the pressure ramped over 0.6 ms: the wall breaks at step
    // 1272 of 2.5e-7 s; the split is at step 1400 (0.35 ms), the whole run 1800 steps.
    auto scenario = [&](const std::string &name, const std::string &end) {
        return load_scenario(file, {"name=" + name, "time.end_time=" + end, "mechanics.dt=2.5e-7 s",
                                    R"(domain.box=[["0 mm","0 mm"],["24 mm","24 mm"]])",
                                    R"(flaws.0.center=["12 mm","12 mm"])", "flaws.0.radius=3 mm",
                                    "flaws.0.water_pressure.ramp=6e-4 s", "output.every=1400",
                                    "output.images=false",
                                    R"(output.probes=[{name="e",at=["15.5 mm","12 mm"]}])",
                                    "output.checkpoint.every=1400"});
    };
    nlohmann::json whole_summary;
    const auto whole =
        ehm::testing::run_quietly(scenario("restart-breakdown-whole", "4.5e-4 s"), &whole_summary);
    const auto split = ehm::testing::run_quietly(scenario("restart-breakdown-split", "3.5e-4 s"));
    RunOptions opt;
    opt.out = split;
    opt.quiet = true;
    opt.resume = true;
    const auto summary = run_scenario(scenario("restart-breakdown-split", "4.5e-4 s"), opt);
    EXPECT_EQ(summary["resumed_from_step"].get<long>(), 1400);
    const auto &bd = whole_summary["fracture"]["breakdown"];
    ASSERT_EQ(bd.size(), 1u);
    ASSERT_FALSE(bd[0]["step"].is_null());
    EXPECT_LT(bd[0]["step"].get<long>(), 1400) << "the wall breaks before the split";
    EXPECT_EQ(summary["fracture"]["breakdown"], bd);
    EXPECT_EQ(slurp(whole / "cracks.csv"), slurp(split / "cracks.csv"));
}
