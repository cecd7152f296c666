// Kinematics, stress and internal force of the TLSPH skeleton on hand-built lattices
// (free surfaces everywhere, no ghosts), against exact continuum values.
#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/mechanics/elastic_law.hpp"
#include "ehm/mechanics/internal_force.hpp"
#include "ehm/mechanics/kinematics.hpp"
#include "ehm/setup/slot_setup.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <random>

using namespace ehm;

namespace {

template <int Dim> struct Block {
    Particles<Dim> p;
    LinkList<Dim> links;
    MechanicalRows<Dim> rows;

    explicit Block(int n, std::vector<Slot<Dim>> slots = {}, double dx = 1.0) {
        Box<Dim> box;
        box.hi = Vec<Dim>::Constant(n * dx);
        p = fill_lattice(make_lattice(box, dx), slots);
        links = build_links(p, 3.015 * dx, slots, box);
        mechanical_rows(p, links, MechanicalRowInputs{}, rows);
    }
    std::vector<Mat<Dim>> deformation(const std::vector<Vec<Dim>> &x) const {
        std::vector<Mat<Dim>> f(p.owned);
        deformation_gradient(p, links, rows, std::span<const Vec<Dim>>(x), std::span<Mat<Dim>>(f));
        return f;
    }
    std::vector<Vec<Dim>> mapped(const Mat<Dim> &a, const Vec<Dim> &c) const {
        std::vector<Vec<Dim>> x(p.owned);
        for (Index i = 0; i < p.owned; ++i)
            x[i] = a * p.position[i] + c;
        return x;
    }
};

Slot<2> inclined_slot(double scale = 1.0) {
    FlawSpec f;
    f.center = {5 * scale, 5 * scale, 0};
    f.length = 4 * scale;
    f.width = 0;
    f.angle = 0.6;
    return make_slot<2>(f, Box<2>{});
}

} // namespace

TEST(Kinematics, DeformationGradientIsIdentityInTheReferenceConfigurationEverywhere) {
    Block<2> b(10, {inclined_slot()}); // free edges, corners and a cut line
    const auto f = b.deformation(b.p.position);
    for (Index i = 0; i < b.p.owned; ++i)
        EXPECT_NEAR((f[i] - Mat<2>::Identity()).norm(), 0.0, 1e-12) << "particle " << i;
    Block<3> c(5);
    const auto f3 = c.deformation(c.p.position);
    for (Index i = 0; i < c.p.owned; ++i)
        EXPECT_NEAR((f3[i] - Mat<3>::Identity()).norm(), 0.0, 1e-12);
}

TEST(Kinematics, AffineMotionGivesItsGradientExactly) {
    Block<2> b(9, {inclined_slot()});
    Mat<2> a;
    a << 1.02, 0.01, -0.03, 0.97;
    const auto f = b.deformation(b.mapped(a, Vec<2>(0.4, -2.0)));
    for (Index i = 0; i < b.p.owned; ++i)
        EXPECT_NEAR((f[i] - a).norm(), 0.0, 1e-12);
}

// Objectivity: a rigid rotation by 90 degrees strains nothing and stresses nothing.
TEST(Kinematics, RigidRotationProducesNoStrainOrStress) {
    Block<2> b(8);
    const Mat<2> r = Eigen::Rotation2Dd(M_PI / 2).toRotationMatrix();
    const auto f = b.deformation(b.mapped(r, Vec<2>(3, 1)));
    const auto law = LinearElastic::from_young(10.2e9, 0.14, 2, Plane::Strain);
    for (Index i = 0; i < b.p.owned; ++i) {
        EXPECT_NEAR(green_lagrange<2>(f[i]).norm(), 0.0, 1e-12);
        EXPECT_NEAR(law.cauchy<2>(almansi<2>(f[i]), 0.0).norm(), 0.0, 1e-12 * 10.2e9);
    }
    Block<3> c(5);
    const Mat<3> r3 = Eigen::AngleAxisd(M_PI / 2, Vec<3>(1, 1, 0).normalized()).toRotationMatrix();
    const auto f3 = c.deformation(c.mapped(r3, Vec<3>::Zero()));
    for (Index i = 0; i < c.p.owned; ++i)
        EXPECT_NEAR(green_lagrange<3>(f3[i]).norm(), 0.0, 1e-12);
}

// Shared rows: at a spacing with no exact binary form, the rows made from lattice offsets
// agree with the rows made from X_j - X_i to round-off, and the interior's equal rows are
// stored once (the positions' rows differ in their last bits and are not).
TEST(Kinematics, InteriorRowsAreStoredOnceAndAgreeWithThePositionsRows) {
    const double dx = 0.37, radius = 3.015 * dx;
    Box<2> box;
    box.hi = Vec<2>::Constant(30 * dx);
    FlawSpec f;
    f.center = {15 * dx, 15 * dx, 0};
    f.length = 8 * dx;
    f.angle = 0.6;
    const std::vector<Slot<2>> slots{make_slot<2>(f, Box<2>{})};
    const auto p = fill_lattice(make_lattice(box, dx), slots);
    const auto links = build_links(p, radius, slots, box);
    MechanicalRowInputs plain;
    plain.hourglass = {0.1, 10.2e9, CubicSpline<2>(radius).value(0.0)};
    MechanicalRowInputs offsets = plain;
    offsets.spacing = dx;
    MechanicalRows<2> shared, own;
    EXPECT_EQ(mechanical_rows(p, links, offsets, shared), 0);
    EXPECT_EQ(mechanical_rows(p, links, plain, own), 0);
    double g_scale = 0.0, w_scale = 0.0, g_diff = 0.0, w_diff = 0.0;
    for (Index i = 0; i < p.owned; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            g_scale = std::max(g_scale, own(i, k).gradient.norm());
            w_scale = std::max(w_scale, own(i, k).hourglass);
            g_diff = std::max(g_diff, (shared(i, k).gradient - own(i, k).gradient).norm());
            w_diff = std::max(w_diff, std::abs(shared(i, k).hourglass - own(i, k).hourglass));
        }
    EXPECT_GT(w_scale, 0.0);
    EXPECT_LE(g_diff, 1e-13 * g_scale);
    EXPECT_LE(w_diff, 1e-13 * w_scale);
    EXPECT_LT(static_cast<LinkIndex>(shared.pool.size()), links.size() / 3);
    EXPECT_GT(own.pool.size(), 2 * shared.pool.size());
    // Deep inside (two horizons from the edges and the slot) i and its partners share one
    // row, so the partner's link back is exactly the opposite gradient.
    Index i = 0;
    for (Index q = 0; q < p.owned; ++q)
        if ((p.position[q] - Vec<2>(6.5 * dx, 23.5 * dx)).norm() < 0.1 * dx)
            i = q;
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        const Index j = links.partner[k];
        EXPECT_EQ(shared.row(j)[links.reverse[k]].gradient, -shared(i, k).gradient);
        EXPECT_EQ(shared.row(j)[links.reverse[k]].hourglass, shared(i, k).hourglass);
    }
}

// Constant-strain patch test: a uniform stretch gives the same stress at every particle,
// edge and corner particles included.
TEST(Kinematics, UniformStrainGivesUniformStressIncludingEdges) {
    Block<2> b(10);
    Mat<2> a;
    a << 1.001, 0.0005, 0.0, 0.998;
    const auto f = b.deformation(b.mapped(a, Vec<2>::Zero()));
    const auto law = LinearElastic::from_young(10.2e9, 0.14, 2, Plane::Strain);
    const Mat<2> expected = law.cauchy<2>(almansi<2>(a), 0.0);
    for (Index i = 0; i < b.p.owned; ++i)
        EXPECT_NEAR((law.cauchy<2>(almansi<2>(f[i]), 0.0) - expected).norm(), 0.0,
                    1e-9 * expected.norm());
}

// Uniaxial stress in plane strain: sigma_yy / eps_yy = E / (1 - nu^2) and
// eps_xx / eps_yy = -nu / (1 - nu) when sigma_xx = 0 (small strain); plane stress: E and -nu.
TEST(ElasticLaw, RecoversPlaneStrainAndPlaneStressModuli) {
    const double young = 10.2e9, nu = 0.14, eps = 1e-7;
    for (auto plane : {Plane::Strain, Plane::Stress}) {
        const auto law = LinearElastic::from_young(young, nu, 2, plane);
        // sigma_xx = 0: lambda (exx + eyy) + 2G exx = 0
        const double exx = -law.lambda * eps / (law.lambda + 2 * law.shear);
        Mat<2> e;
        e << exx, 0, 0, eps;
        const Mat<2> s = law.cauchy<2>(e, 0.0);
        const double modulus = plane == Plane::Strain ? young / (1 - nu * nu) : young;
        const double ratio = plane == Plane::Strain ? nu / (1 - nu) : nu;
        EXPECT_NEAR(s(0, 0), 0.0, 1e-9 * s(1, 1));
        EXPECT_NEAR(s(1, 1) / eps, modulus, 1e-9 * modulus);
        EXPECT_NEAR(-exx / eps, ratio, 1e-12);
    }
    // Biot term: pore pressure p lowers every normal stress by alpha p (tension positive).
    const auto law = LinearElastic::from_young(young, nu, 2, Plane::Strain);
    EXPECT_DOUBLE_EQ(law.cauchy<2>(Mat<2>::Zero(), 1e6)(0, 0), -1e6);
}

// Pair forces are equal and opposite for any stress field, so the total internal force
// vanishes; a uniform stress leaves interior particles unloaded.
TEST(InternalForce, ConservesMomentumAndBalancesUniformStressInside) {
    Block<2> b(14, {inclined_slot()});
    std::mt19937 rng(11);
    std::normal_distribution<double> n(0, 1e6);
    std::vector<Mat<2>> piola(b.p.owned);
    for (auto &m : piola)
        m << n(rng), n(rng), n(rng), n(rng);
    std::vector<Vec<2>> force(b.p.owned);
    internal_force(b.p, b.links, b.rows, std::span<const Mat<2>>(piola), std::span<Vec<2>>(force));
    Vec<2> total = Vec<2>::Zero();
    double scale = 0;
    for (Index i = 0; i < b.p.owned; ++i)
        total += b.p.volume[i] * force[i], scale += force[i].norm();
    EXPECT_NEAR(total.norm(), 0.0, 1e-12 * scale);

    Block<2> plain(14);
    Mat<2> uniform;
    uniform << 2e6, 5e5, 5e5, -1e6;
    std::vector<Mat<2>> same(plain.p.owned, uniform);
    std::vector<Vec<2>> f2(plain.p.owned);
    internal_force(plain.p, plain.links, plain.rows, std::span<const Mat<2>>(same),
                   std::span<Vec<2>>(f2));
    for (Index i = 0; i < plain.p.owned; ++i) {
        const auto &x = plain.p.position[i];
        const bool deep =
            x.minCoeff() > 6.1 && x.maxCoeff() < 14 - 6.1; // two horizons from every edge
        if (deep)
            EXPECT_NEAR(f2[i].norm(), 0.0, 1e-9 * uniform.norm());
    }
}

// The runs of the link pass (SolidRuns) sum the same terms in the same order as the gather,
// so with random fields (stresses, cofactors, deformation gradients, some of them detached,
// positions and velocities so that about half the pairs approach) every force agrees bit for
// bit, around a slot in 2D and in a 3D block.
template <int Dim> void expect_runs_equal_gather(const Block<Dim> &b, double dx, unsigned seed) {
    MechanicalRowInputs rin;
    rin.spacing = dx;
    rin.hourglass = {0.1, 10.2e9, CubicSpline<Dim>(3.015 * dx).value(0.0)};
    MechanicalRows<Dim> rows;
    mechanical_rows(b.p, b.links, rin, rows);
    const auto runs = solid_runs(b.p, b.links, rows);
    ASSERT_GT(runs.stencil.on_stencil(), b.p.owned / 20);
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0, 1);
    const Index owned = b.p.owned;
    std::vector<Mat<Dim>> piola(owned), cofactor(owned), deformation(owned);
    std::vector<Vec<Dim>> x(owned), v(owned);
    for (Index i = 0; i < owned; ++i) {
        for (int m = 0; m < Dim * Dim; ++m) {
            piola[i](m) = 1e6 * n(rng);
            cofactor[i](m) = (m % (Dim + 1) == 0 ? 1.0 : 0.0) + 0.01 * n(rng);
            deformation[i](m) = (m % (Dim + 1) == 0 ? 1.0 : 0.0) + 0.01 * n(rng);
        }
        if (rng() % 40 == 0)
            deformation[i].setZero(); // detached
        for (int c = 0; c < Dim; ++c) {
            x[i][c] = b.p.position[i][c] * 1.001 + 1e-3 * dx * n(rng);
            v[i][c] = n(rng);
        }
    }
    ViscosityParameters av;
    av.smoothing = 1.5 * dx;
    av.sound_speed = 1800.0;
    av.density = 2260.0;
    LinkForceInputs<Dim> in;
    in.rows = &rows;
    in.piola = piola;
    in.viscosity = &av;
    in.cofactor = cofactor;
    in.position = x;
    in.velocity = v;
    in.hourglass = true;
    in.deformation = deformation;
    std::vector<Vec<Dim>> gather(owned), swept(owned);
    link_forces(b.p, b.links, in, std::span<Vec<Dim>>(gather));
    in.runs = &runs;
    link_forces(b.p, b.links, in, std::span<Vec<Dim>>(swept));
    Index differ = 0;
    for (Index i = 0; i < owned; ++i)
        differ += gather[i] != swept[i];
    EXPECT_EQ(differ, 0) << "of " << owned << " particles, " << runs.stencil.on_stencil()
                         << " on the runs";
}

TEST(SolidRuns, GiveTheGatherBitForBit) {
    const double dx = 0.37;
    Block<2> plate(40, {inclined_slot(4 * dx)}, dx);
    expect_runs_equal_gather(plate, dx, 3);
    Block<3> cube(22, {}, dx);
    expect_runs_equal_gather(cube, dx, 4);
}
