// The five-spot (paper 2.2) at reduced resolution (4 m, 100 x 100 particles; the full 2 m
// case is `bench/cases/five_spot_validation.sh`): symmetry about both diagonals, and the
// steady state and the transient at 1 d against an independent continuum solution.
#include "ehm/config/document.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "five_spot_reference.hpp"

#include <algorithm>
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

// The operator's symmetry, with the solver's own error made negligible: the incomplete
// Cholesky factor (natural ordering) of the Brookshaw solves is not symmetric about the
// diagonals, so at the example's tolerance (1e-8) each solve leaves an asymmetric error of
// that order (2e-8 of the well pressure at 0.5 d).
TEST(FiveSpot, FieldIsSymmetricAboutBothDiagonals) {
    for (const char *scheme : {"paper", "brookshaw"}) {
        const auto sc = five_spot({std::string("seepage.scheme=") + scheme, "time.end_time=0.5 d",
                                   "output.times=[]", "seepage.tolerance=1e-14"});
        auto m = build_seepage_sample<2>(sc);
        SeepageStepper<2> run(sc, *m);
        while (run.time() < *sc.end_time)
            run.step(*sc.end_time);
        EXPECT_LT(asymmetry(*m, run.head()), 1e-12) << scheme;
    }
}

// The continuum reference (five_spot_reference.hpp: the wells held on their whole squares,
// faces included, on a fine grid whose lines pass through the well faces): its own change
// from 0.5 m to 0.25 m is 4.5 kPa beyond 10 m of the wells (docs/validation.md), so at 0.5 m
// it stands for the converged solution here.
namespace {

// Distance from x to the nearest well square.
double to_wells(const Vec<2> &x) {
    const double lo[5][2] = {{0, 0}, {388, 0}, {0, 388}, {388, 388}, {194, 194}};
    double best = 1e300;
    for (const auto &c : lo) {
        const double dx = std::max({c[0] - x.x(), 0.0, x.x() - c[0] - 12});
        const double dy = std::max({c[1] - x.y(), 0.0, x.y() - c[1] - 12});
        best = std::min(best, std::hypot(dx, dy));
    }
    return best;
}

struct Difference {
    double far_max = 0;     // max |p - p_ref| beyond 10 m of the wells (Pa)
    double relative_l2 = 0; // ||p - p_ref|| / ||p_ref|| over every particle
};

Difference difference(const SeepageSample<2> &m, std::span<const double> head,
                      const reference::FiveSpotField &ref) {
    Difference d;
    double num = 0, den = 0;
    for (Index i = 0; i < m.particles.owned; ++i) {
        const auto &x = m.particles.position[i];
        const double p = head[i] * water_unit_weight, r = ref.at(x.x(), x.y());
        num += (p - r) * (p - r);
        den += r * r;
        if (to_wells(x) >= 10)
            d.far_max = std::max(d.far_max, std::abs(p - r));
    }
    d.relative_l2 = std::sqrt(num / den);
    return d;
}

Difference steady_difference(double spacing, const reference::FiveSpotField &ref) {
    const auto sc =
        load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/five_spot.toml",
                      {"domain.spacing=" + std::to_string(spacing), "seepage.integration=steady"});
    auto m = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *m);
    run.solve_steady();
    return difference(*m, run.head(), ref);
}

} // namespace

TEST(FiveSpot, SteadyStateConvergesToTheContinuumPatchWells) {
    const auto ref = reference::five_spot_steady({}, 0.5);
    const auto coarse = steady_difference(8.0, ref);
    const auto medium = steady_difference(4.0, ref);
    std::printf("five-spot steady (default scheme) against the 0.5 m continuum reference, "
                "8 m / 4 m: max |p - p_ref| beyond 10 m of the wells %.3f / %.3f MPa, "
                "relative L2 %.4f / %.4f\n",
                coarse.far_max / 1e6, medium.far_max / 1e6, coarse.relative_l2, medium.relative_l2);
    EXPECT_LT(medium.far_max, 0.5 * coarse.far_max); // converges, at about second order
    EXPECT_LT(medium.far_max, 0.12e6);               // measured 0.087 MPa (8 m: 0.275)
    EXPECT_LT(medium.relative_l2, 0.04);             // measured 0.028 (8 m: 0.077)
}

// The example's transient (backward Euler from 0.002 d, steps growing by 20 %) at 4 m
// against the continuum reference by BDF2 at 1 m, at 1 d.
TEST(FiveSpot, TransientAtOneDayFollowsTheContinuumPatchWells) {
    const auto sc = load_scenario(std::string(EHM_SOURCE_DIR) + "/examples/five_spot.toml",
                                  {"domain.spacing=4 m", "time.end_time=1 d", "output.times=[]"});
    auto m = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *m);
    while (run.time() < *sc.end_time)
        run.step(*sc.end_time);
    reference::FiveSpotProblem pr;
    pr.diffusivity = sc.hydraulics.permeability / sc.hydraulics.specific_storage;
    const auto ref = reference::five_spot_transient(pr, 1.0, *sc.end_time, 0.005 * 86400);
    const auto d = difference(*m, run.head(), ref);
    std::printf("five-spot at 1 d, 4 m against the 1 m continuum reference: relative L2 %.4f, "
                "max beyond 10 m of the wells %.3f MPa\n",
                d.relative_l2, d.far_max / 1e6);
    EXPECT_LT(d.relative_l2, 0.03); // measured 0.021
}
