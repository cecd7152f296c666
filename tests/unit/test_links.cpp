#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "scenario_text.hpp"

#include <gtest/gtest.h>

using namespace ehm;
using ehm::testing::box_scenario;
using ehm::testing::scenario_from;

namespace {
// A free-standing lattice (no ghosts): every edge particle has a truncated neighbourhood.
template <int Dim> Particles<Dim> bare_lattice(int n) {
    Box<Dim> box;
    box.hi = Vec<Dim>::Constant(n);
    return fill_lattice(make_lattice(box, 1.0), {});
}
} // namespace

TEST(Kernel, IsNormalisedAndItsDerivativeMatchesFiniteDifferences) {
    const CubicSpline<2> w2(3.015);
    const CubicSpline<3> w3(3.015);
    double i2 = 0, i3 = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        const double r = (k + 0.5) * 3.015 / n, dr = 3.015 / n;
        i2 += 2 * M_PI * r * w2.value(r) * dr;
        i3 += 4 * M_PI * r * r * w3.value(r) * dr;
        if (k % 997 == 0) {
            const double fd = (w2.value(r + 1e-6) - w2.value(r - 1e-6)) / 2e-6;
            EXPECT_NEAR(w2.derivative(r), fd, 1e-6 * std::abs(fd) + 1e-9);
        }
    }
    EXPECT_NEAR(i2, 1.0, 1e-6);
    EXPECT_NEAR(i3, 1.0, 1e-6);
}

TEST(Links, InteriorParticleHasEveryLatticeNeighbourWithinTheHorizon) {
    auto sc = scenario_from(box_scenario(12, 12));
    auto m = build_seepage_sample<2>(sc);
    // Count lattice offsets with |r| <= 3.015 independently.
    int expected = 0;
    for (int a = -3; a <= 3; ++a)
        for (int b = -3; b <= 3; ++b)
            expected += (a || b) && a * a + b * b <= 3.015 * 3.015;
    EXPECT_EQ(expected, 28);
    const auto &L = m->links;
    for (Index i = 0; i < m->particles.owned; ++i) {
        EXPECT_EQ(L.offset[i + 1] - L.offset[i], expected)
            << "mirror ghosts complete every neighbourhood";
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            if (L.partner[k] >= m->particles.owned)
                continue;
            ASSERT_GE(L.reverse[k], 0);
            EXPECT_EQ(L.partner[L.reverse[k]], i);
            EXPECT_EQ(reference_vector(m->particles, L, L.partner[k], L.reverse[k]),
                      -reference_vector(m->particles, L, i, k));
        }
    }
}

TEST(Links, CorrectedGradientsAreExactForLinearFieldsAtFreeEdgesAndCorners) {
    auto p = bare_lattice<2>(7);
    auto links = build_links(p, 3.015, {}, Box<2>{});
    EXPECT_EQ(correct_gradients(p, links), 0);
    const Vec<2> a(0.7, -1.3);
    for (Index i = 0; i < p.owned; ++i) {
        Vec<2> grad = Vec<2>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            grad += p.volume[j] * (a.dot(p.position[j]) - a.dot(p.position[i])) * links.grad(i, k);
        }
        EXPECT_NEAR((grad - a).norm(), 0.0, 1e-12) << "particle " << i;
    }
}

TEST(Links, CorrectedGradientsAreExactIn3D) {
    auto p = bare_lattice<3>(5);
    auto links = build_links(p, 3.015, {}, Box<3>{});
    correct_gradients(p, links);
    const Vec<3> a(0.3, 0.2, -0.9);
    for (Index i = 0; i < p.owned; ++i) {
        Vec<3> grad = Vec<3>::Zero();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            grad += p.volume[j] * (a.dot(p.position[j]) - a.dot(p.position[i])) * links.grad(i, k);
        }
        EXPECT_NEAR((grad - a).norm(), 0.0, 1e-12);
    }
}

// Shared gradient rows (LinkGradients): at a spacing with no exact binary form, X_j - X_i
// varies in its last bits along the lattice; built from the lattice offsets instead, the rows
// of the interior particles are equal and stored once, and every value stays within 1e-13
// (relative) of the row made from the positions.
TEST(Links, InteriorGradientRowsAreStoredOnceAndAgreeWithThePositionsRows) {
    Box<2> box;
    box.hi = Vec<2>::Constant(40 * 0.37);
    const auto p = fill_lattice(make_lattice(box, 0.37), {});
    auto shared = build_links(p, 3.015 * 0.37, {}, box);
    auto own = shared;
    correct_gradients(p, shared, 0.37);
    correct_gradients(p, own);
    // 40 x 40 particles: the 34 x 34 interior ones share one row; the rest are near the edges.
    EXPECT_LT(shared.grad.pool.size(), 0.2 * static_cast<double>(shared.size()));
    EXPECT_LT(shared.grad.pool.size(), own.grad.pool.size());
    double worst = 0.0, largest = 0.0;
    for (Index i = 0; i < p.owned; ++i)
        for (LinkIndex k = shared.offset[i]; k < shared.offset[i + 1]; ++k) {
            worst = std::max(worst, (shared.grad(i, k) - own.grad(i, k)).cwiseAbs().maxCoeff());
            largest = std::max(largest, own.grad(i, k).cwiseAbs().maxCoeff());
        }
    EXPECT_GT(worst, 0.0); // the positions' rows did differ in their last bits
    EXPECT_LT(worst, 1e-13 * largest);
}

// A particle's gradients are a function of its own neighbourhood, not of where the lattice
// starts or which other particles it holds (as a rank's part of a larger sample): the same
// place in a 30 x 30 lattice from 0 and in a 40 x 40 one from -3.7 (10 spacings of 0.37) has
// the same row bit for bit, where the rows made from the positions differ in their last bits.
TEST(Links, AGradientRowDependsOnTheNeighbourhoodAlone) {
    std::vector<std::vector<Vec<2>>> rows, from_positions;
    for (const int n : {30, 40}) {
        Box<2> box;
        box.lo = Vec<2>::Constant(-(n - 30) * 0.37);
        box.hi = box.lo + Vec<2>::Constant(n * 0.37);
        const auto p = fill_lattice(make_lattice(box, 0.37), {});
        auto links = build_links(p, 3.015 * 0.37, {}, box);
        auto plain = links;
        correct_gradients(p, links, 0.37);
        correct_gradients(p, plain);
        const int c = 15 + (n - 30);
        const Index i = static_cast<Index>(c) * n + c;
        ASSERT_EQ(p.cell[i][0], c);
        ASSERT_EQ(p.cell[i][1], c);
        rows.emplace_back();
        from_positions.emplace_back();
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            rows.back().push_back(links.grad(i, k));
            from_positions.back().push_back(plain.grad(i, k));
        }
    }
    EXPECT_EQ(rows[0], rows[1]);
    EXPECT_NE(from_positions[0], from_positions[1]); // what the offsets guard against
}

TEST(Links, ACutLineCutsExactlyTheLinksThatCrossItAndRaisesDamageNextToIt) {
    auto sc = scenario_from(box_scenario(10, 8, 0, "") +
                            "[[flaws]]\ncenter = [5, 4]\nlength = 4\nangle = 0\n");
    auto m = build_seepage_sample<2>(sc);
    const auto &p = m->particles;
    const auto &L = m->links;
    for (Index i = 0; i < p.owned; ++i) {
        for (LinkIndex k = L.offset[i]; k < L.offset[i + 1]; ++k) {
            const Vec<2> a = p.position[i], b = p.position[L.partner[k]];
            // Crosses y = 4 between x = 3 and 7 (the ghosts below/above the walls never do).
            const bool opposite = (a.y() - 4) * (b.y() - 4) < 0;
            const double x_cross =
                opposite ? a.x() + (4 - a.y()) / (b.y() - a.y()) * (b.x() - a.x()) : -1;
            const bool crosses = opposite && x_cross >= 3 && x_cross <= 7;
            EXPECT_EQ(L.factor[k] == 0.0, crosses) << "link " << i << " -> " << L.partner[k];
            if (L.reverse[k] >= 0)
                EXPECT_EQ(L.factor[k], L.factor[L.reverse[k]]);
        }
    }
    // Next to the middle of the cut: a particle at (5.5, 4.5) loses the links to the other side.
    for (Index i = 0; i < p.owned; ++i) {
        const auto &x = p.position[i];
        if (std::abs(x.y() - 4) > 3.1 || x.x() < 2 || x.x() > 8)
            continue;
        if (std::abs(x.x() - 5.5) < 1e-9 && std::abs(x.y() - 4.5) < 1e-9) {
            int across = 0;
            for (int a = -3; a <= 3; ++a)
                for (int b = -3; b <= -1; ++b)
                    across += a * a + b * b <= 3.015 * 3.015;
            EXPECT_NEAR(m->damage[i], across / 28.0, 1e-12);
        }
    }
    EXPECT_EQ(m->damage[0], 0.0);
}

TEST(Links, DrySlotsRemoveParticlesWaterSlotsKeepThemAsReservoirs) {
    const std::string slot = "[[flaws]]\ncenter = [5, 4]\nlength = 4\nwidth = 2\n";
    auto dry = build_seepage_sample<2>(scenario_from(box_scenario(10, 8) + slot));
    EXPECT_EQ(dry->particles.owned, 80 - 8); // 4 x 2 cells inside
    auto wet =
        build_seepage_sample<2>(scenario_from(box_scenario(10, 8) + slot + "water_pressure = \"1 MPa\"\n"));
    EXPECT_EQ(wet->particles.owned, 80);
    EXPECT_EQ(wet->reservoirs, 8);
}
