// A held box holds its pressure at its faces (docs/model.md, Boundaries): a column with a
// held box at its left end and a held right edge has the steady linear profile that runs
// from the box's face, H = H1 (L - x) / (L - a), wherever the face a falls between
// particle centres. Shortley-Weller placement is exact for a linear field, so the SPH
// steady state matches to the solver's tolerance; holding the outermost centres instead
// would shift the profile by half a spacing (here 3 % of H1).
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "column_scenario.hpp"
#include "scenario_text.hpp"

#include <cmath>
#include <fmt/format.h>
#include <gtest/gtest.h>

using namespace ehm;

namespace {

constexpr double length = ehm::testing::column_length, head_box = 100.0;
constexpr int cells = 20; // dx = 0.05 m

// The column with a box [0, face] x [0, 3 dx] held at its left end instead of the edge.
std::string column_with_box(double face) {
    const double dx = length / cells;
    return ehm::testing::column_scenario(cells, "brookshaw", "steady", 2,
                                         head_box * water_unit_weight,
                                         fmt::format("{{ box = [[0, 0], [{}, {}]] }}", face, 3 * dx));
}

// Max |H - H_exact| / H1 over the free particles, steady state.
double profile_error(double face) {
    const auto sc = ehm::testing::scenario_from(column_with_box(face));
    auto m = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *m);
    run.solve_steady();
    double worst = 0;
    for (Index i = 0; i < m->particles.owned; ++i) {
        if (m->seepage->fixed()[i])
            continue;
        const double x = m->particles.position[i].x();
        const double exact = head_box * (length - x) / (length - face);
        worst = std::max(worst, std::abs(run.head()[i] - exact) / head_box);
    }
    return worst;
}

} // namespace

TEST(HeldBox, HoldsItsPressureAtItsFaceNotAtItsOutermostCentres) {
    // Face midway between centres (0.175 held, 0.225 free) and off the mid-plane (s = 0.3
    // for the nearest links): the same four held particles, two exact profiles 1.3 % of H1
    // apart at the face; only a model that places the face can match both.
    for (double face : {0.2, 0.21}) {
        const double err = profile_error(face);
        std::printf("held box, face at %.3f m: max |H - H_exact| / H1 = %.3g\n", face, err);
        EXPECT_LT(err, 1e-6) << face;
    }
}
