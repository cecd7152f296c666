// The borehole example (examples/borehole_breakdown.toml) at reduced size, end to end: the
// face-loaded hole in impermeable rock breaks down near the Hubbert-Willis pressure, and the
// crack leaves the wall along sigma_H. The full-size comparison, at three confinements and two
// spacings, is bench/cases/borehole_breakdown.sh (docs/validation.md, "Borehole breakdown").
#include "run_helpers.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace ehm;

namespace {

// The example's rock, confinement (6 / 3 MPa), hole (a = 5 mm at dx = 1 mm) and ramp in a block
// of 40 mm instead of 80 (8 hole radii across), stopped soon after breakdown.
Scenario small_borehole(const std::string &name) {
    const std::vector<std::string> sets = {
        "name=" + name,
        R"(domain.box=[["0 mm","0 mm"],["40 mm","40 mm"]])",
        R"(flaws.0.center=["20 mm","20 mm"])",
        "output.images=false",
        "output.every=2e-4 s",
        R"(output.probes=[{name="wall-east",at=["25.5 mm","20 mm"]}])",
        "time.end_time=1.15e-3 s"};
    return load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/borehole_breakdown.toml", sets);
}

} // namespace

// Hubbert-Willis: p_b = 3 sigma_h - sigma_H + sigma_t = 3 x 3 - 6 + 26 = 29 MPa. Measured on this
// block: 28.84 MPa (-0.5 %), the wall breaking at four points 27 deg either side of the x axis
// (the corners of the stepped hole), direction 0 deg. The agreement is partly a cancellation:
// the 80 mm block of the example breaks 11 % above Hubbert-Willis at this spacing, and the
// smaller block adds (b^2 + a^2)/(b^2 - a^2) - 1 = 10 % (Lame, b = 40 mm / sqrt(pi)) to the
// hoop tension of the hole's pressure. The tolerance, 5 %, is half the validation's target:
// it holds this measured state (a change of the hoop stress at the wall, of the face load or
// of the detection moves it by more) without asking for more than the model gives.
TEST(BreakdownRun, BoreholeBreaksDownNearHubbertWillisAlongSigmaH) {
    nlohmann::json summary;
    ehm::testing::run_quietly(small_borehole("breakdown-small"), &summary);
    ASSERT_TRUE(summary["fracture"].contains("breakdown")) << summary.dump(2);
    const auto &all = summary["fracture"]["breakdown"];
    ASSERT_EQ(all.size(), 1u);
    const auto &bd = all[0];
    ASSERT_FALSE(bd["step"].is_null()) << "the wall never broke: " << bd.dump();
    const double hubbert_willis = 3 * 3e6 - 6e6 + 26e6;
    const double pb = bd["pressure_Pa"].get<double>();
    const double time = bd["time_s"].get<double>();
    std::printf("breakdown at step %ld, t = %.4g s: p = %.3f MPa (Hubbert-Willis %.1f, %+.1f %%), "
                "direction %.1f deg (concentration %.2f), %ld wall breaks; %ld wall particles\n",
                bd["step"].get<long>(), time, pb * 1e-6, hubbert_willis * 1e-6,
                100 * (pb / hubbert_willis - 1), bd["direction_deg"].get<double>(),
                bd["direction_concentration"].get<double>(), bd["wall_breaks"].get<long>(),
                bd["wall_particles"].get<long>());
    // The pressure is the ramp's at the breakdown time (60 MPa over 2 ms).
    EXPECT_NEAR(pb, 60e6 * 0.5 * (1 - std::cos(M_PI * time / 2e-3)), 1.0);
    EXPECT_NEAR(pb / hubbert_willis, 1.0, 0.05);
    EXPECT_LT(std::abs(bd["direction_deg"].get<double>()), 15.0);
    ASSERT_FALSE(bd["early"].is_null());
    EXPECT_LT(std::abs(bd["early"]["direction_deg"].get<double>()), 15.0);
}
