// The five-spot (paper 2.2) at reduced resolution (4 m, 100 x 100 particles; the full 2 m
// case is `bench/cases/five_spot_validation.sh`): symmetry about both diagonals, and the
// steady state against an independent finite-difference solve of the same patch wells.
#include "ehm/config/document.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "five_spot_reference.hpp"

#include <gtest/gtest.h>

using namespace ehm;

namespace {

Scenario five_spot(const std::vector<std::string> &sets) {
    std::vector<std::string> all = {"domain.spacing=4 m"};
    all.insert(all.end(), sets.begin(), sets.end());
    return load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/five_spot.toml", all);
}

// Max |p(x, y) - p(y, x)| and |p(x, y) - p(L - y, L - x)| relative to 8 MPa.
double asymmetry(const SeepageSample<2> &m, std::span<const double> head) {
    std::map<std::pair<int, int>, double> at;
    for (Index i = 0; i < m.particles.owned; ++i)
        at[{m.particles.cell[i][0], m.particles.cell[i][1]}] = head[i];
    const int n = m.lattice.count[0];
    double worst = 0;
    for (const auto &[c, h] : at) {
        worst = std::max(worst, std::abs(h - at.at({c.second, c.first})));
        worst = std::max(worst, std::abs(h - at.at({n - 1 - c.second, n - 1 - c.first})));
    }
    return worst * water_unit_weight / 8e6;
}

} // namespace

TEST(FiveSpot, FieldIsSymmetricAboutBothDiagonals) {
    for (const char *scheme : {"paper", "brookshaw"}) {
        const auto sc = five_spot(
            {std::string("seepage.scheme=") + scheme, "time.end_time=0.5 d", "output.times=[]"});
        auto m = build_seepage_sample<2>(sc);
        SeepageStepper<2> run(sc, *m);
        while (run.time() < *sc.end_time)
            run.step(*sc.end_time);
        EXPECT_LT(asymmetry(*m, run.head()), 1e-12) << scheme;
    }
}

// Two references: a five-point solve on the same lattice with the same held cells (the
// difference is the SPH operator's own discretisation error, and must fall under
// refinement), and a fine 1 m solve (the difference adds how a coarse lattice represents a
// 12 m well). Measured: same-lattice max 0.072 / 0.031 / 0.022 and beyond 40 m from the wells
// 0.040 / 0.014 / 0.009 of 8 MPa at 8 / 4 / 2 m (docs/validation.md).
namespace {
struct SteadyDifference {
    double same_all = 0, same_far = 0, fine_far = 0;
};
SteadyDifference steady_difference(double spacing) {
    const auto same =
        reference::five_spot_steady(400, 12, 8e6, -8e6, static_cast<int>(400 / spacing + 0.5));
    const auto fine = reference::five_spot_steady(400, 12, 8e6, -8e6, 400);
    const auto sc = load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/five_spot.toml",
                                  {"domain.spacing=" + std::to_string(spacing),
                                   "seepage.scheme=brookshaw", "seepage.integration=steady"});
    auto m = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *m);
    run.solve_steady();
    SteadyDifference d;
    for (Index i = 0; i < m->particles.owned; ++i) {
        const auto &x = m->particles.position[i];
        const double p = run.head()[i] * water_unit_weight;
        const double to_same = std::abs(p - same.at(x.x(), x.y())) / 8e6;
        const double d_well =
            std::min({x.norm(), (x - Vec<2>(200, 200)).norm(), (x - Vec<2>(400, 400)).norm(),
                      (x - Vec<2>(400, 0)).norm(), (x - Vec<2>(0, 400)).norm()});
        d.same_all = std::max(d.same_all, to_same);
        if (d_well > 40) {
            d.same_far = std::max(d.same_far, to_same);
            d.fine_far = std::max(d.fine_far, std::abs(p - fine.at(x.x(), x.y())) / 8e6);
        }
    }
    return d;
}
} // namespace

TEST(FiveSpot, SteadyStateConvergesToIndependentFiniteDifferenceSolves) {
    const auto coarse = steady_difference(8.0);
    const auto medium = steady_difference(4.0);
    std::printf("five-spot steady (brookshaw), max |p - p_FD| / 8 MPa at 8 m and 4 m: same lattice "
                "%.4f %.4f, "
                "beyond 40 m of the wells %.4f %.4f; against 1 m FD beyond 40 m %.4f %.4f\n",
                coarse.same_all, medium.same_all, coarse.same_far, medium.same_far, coarse.fine_far,
                medium.fine_far);
    EXPECT_LT(medium.same_all, 0.04);
    EXPECT_LT(medium.same_far, 0.02);
    EXPECT_LT(medium.fine_far, 0.06);
    EXPECT_LT(medium.same_far, 0.5 * coarse.same_far); // converges
    EXPECT_LT(medium.fine_far, 0.75 * coarse.fine_far);
}
