// Coupling pieces against independent expectations: the seepage force of steady flow through a
// block is -n^2 grad p (guide, Eq 16 with Darcy's law), and Eq 20's sign.
#include "ehm/coupling/pore_pressure_force.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/mechanics/solid_model.hpp"
#include "solid_fixtures.hpp"
#include "ehm/coupling/seepage_force.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/seepage/implicit_solver.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "scenario_text.hpp"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>

using namespace ehm;

namespace {
// Steady flow left (2 MPa) to right (0) through a 40 x 20 m block whose permeability is
// 1e-6 m/s except where `low` says 1e-8; returns the model, its heads and the seepage force.
struct LayeredFlow {
    std::unique_ptr<SeepageSample<2>> m;
    std::vector<double> head;
    std::vector<Vec<2>> force;
};
LayeredFlow layered_flow(const std::function<bool(const Vec<2> &)> &low) {
    const auto sc = ehm::testing::scenario_from(ehm::testing::box_scenario(
        40, 20, 0,
        "porosity = 0.2\n"
        "[[hydraulics.boundaries]]\nwhere = { edge = \"left\" }\npressure = \"2 MPa\"\n"
        "[[hydraulics.boundaries]]\nwhere = { edge = \"right\" }\npressure = \"0 MPa\"\n"
        "[seepage]\nscheme = \"brookshaw\"\nintegration = \"steady\"\ntolerance = 1e-13\n"));
    LayeredFlow f;
    f.m = build_seepage_sample<2>(sc);
    auto &m = *f.m;
    std::vector<double> kappa(m.particles.owned);
    for (Index i = 0; i < m.particles.owned; ++i)
        kappa[i] = low(m.particles.position[i]) ? 1e-8 : 1e-6;
    m.seepage->set_permeability(kappa);
    f.head = m.initial_head;
    ImplicitSeepage<2> solver(*m.seepage, 1e-13);
    solver.steady(f.head);
    std::vector<Vec<2>> darcy(m.particles.size());
    m.seepage->darcy_velocity(f.head, darcy);
    f.force.resize(m.particles.owned);
    const double w0 = CubicSpline<2>(sc.horizon * sc.spacing).value(0.0);
    seepage_force<2>(m.particles, m.links, w0, 0.2, m.seepage->permeability(), f.head, {}, f.force);
    return f;
}
} // namespace

TEST(SeepageForce, SteadyFlowThroughABlockGivesMinusPorositySquaredTimesThePressureGradient) {
    // Uniform permeability: p falls linearly by 2 MPa over the 40 m between the held edges.
    auto f = layered_flow([](const Vec<2> &) { return false; });
    const auto &m = *f.m;
    const double expected = -0.2 * 0.2 * (0.0 - 2e6) / 40.0; // N/m^3, along +x
    double worst = 0.0;
    for (Index i = 0; i < m.particles.owned; ++i) {
        worst = std::max(worst, std::abs(f.force[i].x() / expected - 1.0));
        EXPECT_LT(std::abs(f.force[i].y()), 1e-6 * expected) << i;
    }
    EXPECT_LT(worst, 1e-6); // the issue asks for 2 %; linear heads make it exact
    // The skeleton's own velocity counts against the water's: a skeleton moving with the
    // Darcy velocity (uniform here) feels no force.
    std::vector<Vec<2>> darcy(m.particles.size());
    m.seepage->darcy_velocity(f.head, darcy);
    std::vector<Vec<2>> moving(darcy.begin(), darcy.begin() + m.particles.owned);
    const double w0 = CubicSpline<2>(3.015).value(0.0);
    seepage_force<2>(m.particles, m.links, w0, 0.2, m.seepage->permeability(), f.head, moving,
                     f.force);
    for (Index i = 0; i < m.particles.owned; ++i)
        EXPECT_LT(f.force[i].norm(), 1e-9 * expected) << i;
}

TEST(SeepageForce, FlowAlongAPermeableChannelGivesTheSameForceInsideAndBesideIt) {
    // A channel 100 times more permeable than the rock, along the flow (y in [8, 12] m low
    // everywhere else): the head is still linear in x, so -n^2 grad p is uniform. Dividing an
    // averaged Darcy velocity by the rock's permeability would inflate the force beside the
    // channel 6.5-fold (the discrete Darcy velocity carries the link permeability average);
    // the head gradient does not.
    const auto f = layered_flow([](const Vec<2> &x) { return x.y() < 8 || x.y() > 12; });
    const double expected = 0.2 * 0.2 * 2e6 / 40.0;
    double worst = 0.0;
    for (Index i = 0; i < f.m->particles.owned; ++i)
        worst = std::max(worst, std::abs(f.force[i].x() / expected - 1.0));
    EXPECT_LT(worst, 0.02);
}

TEST(SeepageForce, FlowAcrossAPermeabilityJumpMatchesTheLocalPressureGradient) {
    // The right half 100 times less permeable: the gradient jumps at x = 20 m. Beyond two
    // horizons from the jump the force is -n^2 grad p of the computed heads (central
    // differences along x, independent of the SPH gradients); within them the kernel average
    // blends the two sides (documented in docs/model.md).
    const auto f = layered_flow([](const Vec<2> &x) { return x.x() > 20; });
    const auto &p = f.m->particles;
    auto at = [&](int ix, int iy) { return static_cast<Index>(iy * 40 + ix); };
    double worst = 0.0;
    for (int iy = 0; iy < 20; ++iy)
        for (int ix = 1; ix < 39; ++ix) {
            const Index i = at(ix, iy);
            if (std::abs(p.position[i].x() - 20.0) < 2 * 3.015)
                continue;
            const double grad_p =
                water_unit_weight * (f.head[at(ix + 1, iy)] - f.head[at(ix - 1, iy)]) / 2.0;
            worst = std::max(worst, std::abs(f.force[i].x() / (-0.04 * grad_p) - 1.0));
        }
    EXPECT_LT(worst, 0.02);
}

TEST(SeepageForce, StressPermeabilityFallsUnderCompressiveEffectiveMeanStress) {
    const double k0 = 1e-8;
    EXPECT_EQ(stress_permeability(k0, 0.0, 1e9, -50e6, 1.0, 0.0), k0); // a = 0: off
    // Compression-positive Eq 20: sigma_m = 10 MPa, p = 2 MPa, alpha = 1, a = 1, H' = 100 MPa:
    // kappa = k0 exp(-(10 - 2) / 100).
    EXPECT_NEAR(stress_permeability(k0, 1.0, 100e6, -10e6, 1.0, 2e6), k0 * std::exp(-0.08),
                1e-15 * k0);
    EXPECT_GT(stress_permeability(k0, 1.0, 100e6, +5e6, 1.0, 0.0), k0); // tension opens
}

namespace {
// A 30 x 20 m block (no-flow walls: mirror ghosts everywhere) whose particles left of x = 10 m
// are taken as flaw water; the pore pressure force for a given pressure field.
struct PressureBlock {
    std::unique_ptr<SeepageSample<2>> m;
    std::vector<std::uint8_t> water;
    PressureBlock() {
        m = build_seepage_sample<2>(ehm::testing::scenario_from(ehm::testing::box_scenario(30, 20)));
        const auto &p = m->particles;
        water.resize(p.size());
        for (Index i = 0; i < p.size(); ++i) {
            const Index source = i < p.owned ? i : p.ghost[i - p.owned].source;
            water[i] = p.position[source].x() < 10.0;
        }
    }
    std::vector<Vec<2>> force(double biot, const std::function<double(const Vec<2> &, bool)> &pr,
                              bool with_water = true) const {
        const auto &p = m->particles;
        std::vector<double> pressure(p.size());
        std::vector<std::uint8_t> mask(p.size(), 0);
        for (Index i = 0; i < p.size(); ++i) {
            const Index source = i < p.owned ? i : p.ghost[i - p.owned].source;
            mask[i] = with_water && water[i];
            pressure[i] = pr(p.position[source], water[i]);
        }
        std::vector<Vec<2>> f(p.owned);
        pore_pressure_force<2>(p, m->links, biot, pressure, mask, f);
        return f;
    }
    // Sum of V_i f_i over the rock particles of the rows at least a horizon from the walls,
    // per unit height, and the rows' extent.
    [[nodiscard]] Vec<2> face_push(const std::vector<Vec<2>> &f) const {
        const auto &p = m->particles;
        Vec<2> sum = Vec<2>::Zero();
        for (Index i = 0; i < p.owned; ++i) {
            const double y = p.position[i].y();
            if (!water[i] && y > 4.0 && y < 16.0)
                sum += p.volume[i] * f[i];
        }
        return sum / 12.0;
    }
};
} // namespace

TEST(PorePressureForce, IsMinusAlphaTimesTheGradientOfALinearPressure) {
    const PressureBlock b;
    const auto f = b.force(
        0.8, [](const Vec<2> &x, bool) { return 1e5 * x.x() - 3e4 * x.y(); }, false);
    const auto &p = b.m->particles;
    int checked = 0;
    for (Index i = 0; i < p.owned; ++i) {
        const auto &x = p.position[i];
        if (x.x() < 4 || x.x() > 26 || x.y() < 4 || x.y() > 16)
            continue; // interior: no ghost in the neighbourhood
        EXPECT_NEAR(f[i].x(), -0.8 * 1e5, 1e-9 * 1e5) << i;
        EXPECT_NEAR(f[i].y(), 0.8 * 3e4, 1e-9 * 1e5) << i;
        ++checked;
    }
    EXPECT_GT(checked, 200);
}

TEST(PorePressureForce, FlawWaterPushesItsFaceWithItsFullPressure) {
    const PressureBlock b;
    // Impermeable rock (p = 0) beside water at 1 MPa: the face's rock particles together get
    // 1 MPa per unit height, normal to the face, on the first two rows only.
    const double pw = 1e6;
    const auto f = b.force(1.0, [&](const Vec<2> &, bool water) { return water ? pw : 0.0; });
    const auto push = b.face_push(f);
    EXPECT_NEAR(push.x(), pw, 1e-9 * pw);
    EXPECT_NEAR(push.y(), 0.0, 1e-9 * pw);
    const auto &p = b.m->particles;
    for (Index i = 0; i < p.owned; ++i)
        if (!b.water[i] && p.position[i].x() > 12.0)
            EXPECT_LT(f[i].norm(), 1e-4 * pw) << "beyond the first two rows (the third: 2e-5)";
    // Water and rock at the same pressure, alpha = 1: nothing moves the face or the rock.
    const auto same = b.force(1.0, [&](const Vec<2> &, bool) { return pw; });
    for (Index i = 0; i < p.owned; ++i)
        if (!b.water[i])
            EXPECT_LT(same[i].norm(), 1e-9 * pw) << i;
    // alpha = 0.6: the face keeps (1 - alpha) p, the effective-stress face condition.
    const auto partial = b.force(0.6, [&](const Vec<2> &, bool) { return pw; });
    EXPECT_NEAR(b.face_push(partial).x(), 0.4 * pw, 1e-9 * pw);
}

// coupling.flaw_water = "pore_pressure": a free block (no platens, no walls) whose pore
// pressure is p everywhere carries no total stress, so its skeleton relaxes to
// sigma' = alpha p I: the surface term of the link form is the free faces' condition.
TEST(PorePressureLinkForce, FreeBlockAtUniformPressureRelaxesToSigmaPrimeAlphaP) {
    Box<2> box;
    box.lo = Vec<2>(0, 0);
    box.hi = Vec<2>(16, 12);
    const auto particles = fill_lattice(make_lattice(box, 1.0), {});
    const auto links = build_links(particles, 3.015, {}, box);
    auto params = ehm::testing::unit_rock(0.25, Plane::Strain, 0.1);
    params.damping = 0.2;
    SolidModel<2> solid(particles, links, params);
    const double alpha = 0.8, p = 1e-4; // E = 1
    const std::vector<double> pressure(particles.owned, p);
    std::vector<Vec<2>> load(particles.owned);
    pore_pressure_link_force<2>(particles, links, solid.rows(), alpha, pressure, load);
    solid.set_particle_load(load);
    solid.evaluate_forces();
    const double dt = 0.5 * solid.stable_step();
    for (int s = 0; s < static_cast<int>(200.0 / dt); ++s)
        solid.step(dt);
    double worst = 0.0;
    for (Index i = 0; i < particles.owned; ++i) {
        const Mat<2> total = solid.cauchy()[i] - alpha * p * Mat<2>::Identity();
        worst = std::max(worst, total.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-3 * alpha * p) << "largest total stress component, every particle";
}
