// Breakdown of a pressurised flaw (sim/breakdown.hpp) on a small hand-built lattice: which
// particles are the wall, which breaks are wall breaks, the pressure and direction recorded at
// the first of them, and the checkpoint state.
#include "ehm/geom/lattice.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/setup/slot_setup.hpp"
#include "ehm/sim/breakdown.hpp"
#include "ehm/time/ramp.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace ehm;

namespace {

// A 20 x 20 lattice of unit spacing with a hole of radius 3 at (10, 10): particle centres at
// half-integers, so the rows y = 9.5 and 10.5 lie either side of the hole's x axis.
struct Borehole {
    std::vector<Slot<2>> slots;
    Particles<2> particles;
    LinkList<2> links;
    std::vector<std::uint8_t> rock;

    Borehole() {
        Box<2> box;
        box.lo = Vec<2>(0, 0);
        box.hi = Vec<2>(20, 20);
        FlawSpec hole;
        hole.circle = true;
        hole.radius = 3.0;
        hole.center = {10, 10, 0};
        slots.push_back(make_slot<2>(hole, box));
        particles = fill_lattice(make_lattice(box, 1.0), slots);
        links = build_links(particles, 3.015, slots, box);
        rock.assign(particles.owned, 1);
    }
    [[nodiscard]] Index at(double x, double y) const {
        for (Index i = 0; i < particles.owned; ++i)
            if ((particles.position[i] - Vec<2>(x, y)).norm() < 1e-9)
                return i;
        ADD_FAILURE() << "no particle at " << x << ", " << y;
        return 0;
    }
    // The break of the link between the particles at a and b.
    [[nodiscard]] BreakEvent link(Vec<2> a, Vec<2> b) const {
        BreakEvent e;
        e.i = at(a.x(), a.y()), e.j = at(b.x(), b.y());
        if (e.i > e.j)
            std::swap(e.i, e.j);
        e.mode = FailureMode::Tension;
        for (LinkIndex k = links.offset[e.i]; k < links.offset[e.i + 1]; ++k)
            if (links.partner[k] == e.j)
                e.link = k;
        return e;
    }
    [[nodiscard]] WallBreakdown<2> breakdown(long direction_links = 3) const {
        return {slots, particles, links, rock, 1.0, {{0, 20e6, 1e-3}}, direction_links};
    }
};

} // namespace

TEST(Breakdown, SurfaceDistanceOfCircleAndSlot) {
    Slot<2> circle;
    circle.center = Vec<2>(1, 2);
    circle.axes.setIdentity();
    circle.half = Vec<2>(3, 3);
    circle.circle = true;
    EXPECT_NEAR(circle.surface_distance(Vec<2>(5, 2)), 1.0, 1e-12); // outside
    EXPECT_NEAR(circle.surface_distance(Vec<2>(1, 0)), 1.0, 1e-12); // inside
    EXPECT_NEAR(circle.surface_distance(Vec<2>(1, 2)), 3.0, 1e-12); // the centre
    Slot<2> slot;                                                   // 4 x 1 at 90 deg: along y
    slot.center = Vec<2>(0, 0);
    slot.axes << 0, -1, 1, 0;
    slot.half = Vec<2>(2, 0.5);
    EXPECT_NEAR(slot.surface_distance(Vec<2>(1.5, 0)), 1.0, 1e-12);   // beside a face
    EXPECT_NEAR(slot.surface_distance(Vec<2>(0, 3)), 1.0, 1e-12);     // beyond an end
    EXPECT_NEAR(slot.surface_distance(Vec<2>(3.5, 6)), 5.0, 1e-12);   // off a corner: 3, 4
    EXPECT_NEAR(slot.surface_distance(Vec<2>(0.25, 0)), 0.25, 1e-12); // inside
}

TEST(Breakdown, WallParticlesAreThoseWithinOneSpacingOfTheHoleOrWithACutNearestLink) {
    const Borehole b;
    const auto bd = b.breakdown();
    Index expected = 0;
    for (Index i = 0; i < b.particles.owned; ++i) {
        const double d = b.slots[0].surface_distance(b.particles.position[i]);
        bool cut = false;
        for (LinkIndex k = b.links.offset[i]; k < b.links.offset[i + 1]; ++k)
            cut = cut || (reference_vector(b.particles, b.links, i, k).norm() < 1.5 &&
                          b.slots[0].crosses(b.particles.position[i],
                                             b.particles.position[b.links.partner[k]]));
        EXPECT_EQ(bd.is_wall(0, i), d <= 1.0 || cut) << "particle " << i << " at distance " << d;
        EXPECT_FALSE(bd.is_wall(0, i) && d > 1.5) << "a wall particle is next to the hole";
        expected += d <= 1.0 || cut;
    }
    EXPECT_EQ(bd.wall_particles(0), expected);
    EXPECT_GT(expected, 16); // a ring around the hole
    EXPECT_TRUE(bd.is_wall(0, b.at(13.5, 10.5)));
    EXPECT_FALSE(bd.is_wall(0, b.at(15.5, 10.5)));
}

TEST(Breakdown, FirstWallBreakGivesTheStepPressureAndDirection) {
    const Borehole b;
    auto bd = b.breakdown();
    // A break away from the hole is not a wall break.
    bd.record(10, 2e-4, {b.link({16.5, 10.5}, {17.5, 10.5})});
    auto j = bd.json();
    ASSERT_EQ(j.size(), 1u);
    EXPECT_EQ(j[0]["flaw"], 0);
    EXPECT_TRUE(j[0]["step"].is_null());
    EXPECT_TRUE(j[0]["pressure_Pa"].is_null());
    // Two wall breaks on the hole's x axis, either side of it (0 and 180 deg fold to 0), and
    // one not at the wall in the same step.
    bd.record(20, 5e-4,
              {b.link({13.5, 9.5}, {13.5, 10.5}), b.link({6.5, 9.5}, {6.5, 10.5}),
               b.link({2.5, 2.5}, {3.5, 2.5})});
    j = bd.json();
    EXPECT_EQ(j[0]["step"], 20);
    EXPECT_DOUBLE_EQ(j[0]["time_s"].get<double>(), 5e-4);
    EXPECT_NEAR(j[0]["pressure_Pa"].get<double>(), 20e6 * cosine_ramp(5e-4, 1e-3), 1e-6);
    EXPECT_NEAR(j[0]["pressure_Pa"].get<double>(), 10e6, 1e-6); // half-way up the ramp
    EXPECT_NEAR(j[0]["direction_deg"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(j[0]["direction_concentration"].get<double>(), 1.0, 1e-12);
    EXPECT_EQ(j[0]["wall_breaks"], 2);
    EXPECT_TRUE(j[0]["early"].is_null()); // 2 of the 3 wall breaks that it needs
    // A later wall break above the hole leaves the breakdown as it was and completes the
    // early direction: two breaks at 0 deg and one at 90 deg.
    bd.record(30, 6e-4, {b.link({9.5, 13.5}, {10.5, 13.5})});
    j = bd.json();
    EXPECT_EQ(j[0]["step"], 20);
    EXPECT_NEAR(j[0]["direction_deg"].get<double>(), 0.0, 1e-9);
    ASSERT_FALSE(j[0]["early"].is_null());
    EXPECT_EQ(j[0]["early"]["step"], 30);
    EXPECT_EQ(j[0]["early"]["wall_breaks"], 3);
    EXPECT_NEAR(j[0]["early"]["direction_deg"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(j[0]["early"]["direction_concentration"].get<double>(), 1.0 / 3.0, 1e-12);
    // Once complete it stays as it was.
    bd.record(40, 7e-4, {b.link({9.5, 6.5}, {10.5, 6.5})});
    EXPECT_EQ(bd.json(), j);
}

TEST(Breakdown, EarlyDirectionTakesEveryWallBreakOfTheStepThatCompletesIt) {
    const Borehole b;
    auto bd = b.breakdown(3);
    // Four symmetric breaks in one step, N = 3: all four count, and they have no direction.
    bd.record(5, 1e-4,
              {b.link({13.5, 9.5}, {13.5, 10.5}), b.link({6.5, 9.5}, {6.5, 10.5}),
               b.link({9.5, 13.5}, {10.5, 13.5}), b.link({9.5, 6.5}, {10.5, 6.5})});
    const auto j = bd.json();
    EXPECT_EQ(j[0]["wall_breaks"], 4);
    EXPECT_EQ(j[0]["early"]["wall_breaks"], 4);
    EXPECT_NEAR(j[0]["direction_concentration"].get<double>(), 0.0, 1e-12);
    EXPECT_NEAR(j[0]["early"]["direction_concentration"].get<double>(), 0.0, 1e-12);
}

TEST(Breakdown, DirectionFoldsIntoMinus90To90) {
    const Borehole b;
    for (const auto &[a, c, expected] :
         {std::tuple{Vec<2>(9.5, 13.5), Vec<2>(10.5, 13.5), 90.0},    // above: +90
          std::tuple{Vec<2>(9.5, 6.5), Vec<2>(10.5, 6.5), 90.0},      // below: -90 folds to +90
          std::tuple{Vec<2>(12.5, 12.5), Vec<2>(13.5, 13.5), 45.0},   // upper right
          std::tuple{Vec<2>(7.5, 12.5), Vec<2>(6.5, 13.5), -45.0}}) { // upper left
        auto bd = b.breakdown();
        bd.record(1, 1e-4, {b.link(a, c)});
        EXPECT_NEAR(bd.json()[0]["direction_deg"].get<double>(), expected, 1e-9);
    }
}

TEST(Breakdown, StateRestoresTheSameSummary) {
    const Borehole b;
    auto bd = b.breakdown(2);
    bd.record(20, 5e-4, {b.link({13.5, 9.5}, {13.5, 10.5})});
    auto copy = b.breakdown(2);
    copy.restore(bd.state());
    EXPECT_EQ(copy.json(), bd.json());
    // Both go on alike: the restored one completes its early direction at the same step.
    bd.record(25, 5.5e-4, {b.link({6.5, 9.5}, {6.5, 10.5})});
    copy.record(25, 5.5e-4, {b.link({6.5, 9.5}, {6.5, 10.5})});
    EXPECT_EQ(copy.json(), bd.json());
    EXPECT_EQ(copy.json()[0]["early"]["step"], 25);
    EXPECT_THROW(copy.restore(std::vector<double>(3, 0.0)), std::exception);
}
