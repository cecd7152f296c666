// Results do not depend on the thread count: every loop is in gather form and every
// reduction that reaches a result is serial.
#include "ehm/setup/slot_setup.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/seepage_stepper.hpp"
#include "scenario_text.hpp"

#include <gtest/gtest.h>
#include <omp.h>

using namespace ehm;

namespace {
std::vector<double> run_with(int threads, const std::string &integration) {
    omp_set_num_threads(threads);
    const auto sc = ehm::testing::scenario_from(
        ehm::testing::box_scenario(
            40, 30, 0,
            "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = \"2 MPa\"\n") +
        "[[flaws]]\ncenter = [20, 15]\nlength = 12\nangle = \"30 deg\"\n"
        "[[flaws]]\ncenter = [30, 10]\nlength = 6\nwidth = 2\nwater_pressure = \"1 MPa\"\n"
        "[seepage]\nintegration = \"" +
        integration + "\"\n" + (integration == std::string("implicit") ? "dt = 0.5\n" : ""));
    auto m = build_seepage_sample<2>(sc);
    SeepageStepper<2> run(sc, *m);
    for (int k = 0; k < 40; ++k)
        run.step(1e30);
    const auto h = run.head();
    std::vector<double> out(h.begin(), h.begin() + m->particles.owned);
    const auto d = run.darcy();
    for (Index i = 0; i < m->particles.owned; ++i)
        out.push_back(d[i].x()), out.push_back(d[i].y());
    return out;
}
} // namespace

TEST(Threads, ExplicitAndImplicitResultsAreBitIdenticalOnOneAndTwoThreads) {
    for (const char *integration : {"explicit", "implicit"}) {
        const auto one = run_with(1, integration);
        const auto two = run_with(2, integration);
        ASSERT_EQ(one.size(), two.size());
        for (std::size_t k = 0; k < one.size(); ++k)
            ASSERT_EQ(one[k], two[k]) << integration << " entry " << k;
    }
}

#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/mechanics/solid_model.hpp"

namespace {
std::vector<double> solid_with(int threads) {
    omp_set_num_threads(threads);
    Box<2> box;
    box.hi = Vec<2>(20, 30);
    FlawSpec flaw;
    flaw.center = {10, 15, 0};
    flaw.length = 8;
    flaw.width = 2;
    flaw.angle = 0.7;
    const std::vector<Slot<2>> slots{make_slot<2>(flaw, box)};
    auto p = fill_lattice(make_lattice(box, 1.0), slots);
    auto links = build_links(p, 3.015, slots, box);
    SolidParameters params;
    params.density = 1.0;
    params.young = 1.0;
    params.law = LinearElastic::from_young(1.0, 0.2, 2, Plane::Strain);
    params.viscosity = {1.0, 1.0, 0.01, 1.5, std::sqrt(4 * params.law.shear / 3), 1.0};
    params.hourglass = 0.1;
    params.kernel_at_zero = CubicSpline<2>(3.015).value(0);
    SolidModel<2> solid(p, links, params);
    for (Index i = 0; i < p.owned; ++i) {
        if (p.position[i].y() > 28)
            solid.prescribe(i, 0b10, Vec<2>(0, -1e-3));
        if (p.position[i].y() < 2)
            solid.prescribe(i, 0b11, Vec<2>::Zero());
    }
    const double dt = 0.5 * solid.stable_step();
    solid.evaluate_forces();
    for (int s = 0; s < 200; ++s)
        solid.step(dt);
    std::vector<double> out;
    for (Index i = 0; i < p.owned; ++i)
        out.insert(out.end(),
                   {solid.position()[i].x(), solid.position()[i].y(), solid.velocity()[i].x()});
    return out;
}
} // namespace

TEST(Threads, SolidStepsAreBitIdenticalOnOneAndTwoThreads) {
    EXPECT_EQ(solid_with(1), solid_with(2));
}
