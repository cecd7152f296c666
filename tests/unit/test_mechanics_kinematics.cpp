// Kinematics, stress and internal force of the TLSPH skeleton on hand-built lattices
// (free surfaces everywhere, no ghosts), against exact continuum values.
#include "ehm/setup/slot_setup.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/mechanics/elastic_law.hpp"
#include "ehm/mechanics/internal_force.hpp"
#include "ehm/mechanics/kinematics.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <random>

using namespace ehm;

namespace {

template <int Dim> struct Block {
    Particles<Dim> p;
    LinkList<Dim> links;
    std::vector<Vec<Dim>> grad, reverse;

    explicit Block(int n, std::vector<Slot<Dim>> slots = {}) {
        Box<Dim> box;
        box.hi = Vec<Dim>::Constant(n);
        p = fill_lattice(make_lattice(box, 1.0), slots);
        links = build_links(p, 3.015, slots, box);
        grad.resize(links.size());
        mechanical_gradients(p, links, std::span<Vec<Dim>>(grad));
        reverse.resize(links.size());
        gather_reverse_gradients(links, std::span<const Vec<Dim>>(grad),
                                 std::span<Vec<Dim>>(reverse));
    }
    std::vector<Mat<Dim>> deformation(const std::vector<Vec<Dim>> &x) const {
        std::vector<Mat<Dim>> f(p.owned);
        deformation_gradient(p, links, std::span<const Vec<Dim>>(grad),
                             std::span<const Vec<Dim>>(x), std::span<Mat<Dim>>(f));
        return f;
    }
    std::vector<Vec<Dim>> mapped(const Mat<Dim> &a, const Vec<Dim> &c) const {
        std::vector<Vec<Dim>> x(p.owned);
        for (Index i = 0; i < p.owned; ++i)
            x[i] = a * p.position[i] + c;
        return x;
    }
};

Slot<2> inclined_slot() {
    FlawSpec f;
    f.center = {5, 5, 0};
    f.length = 4;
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
    internal_force(b.p, b.links, std::span<const Vec<2>>(b.grad),
                   std::span<const Vec<2>>(b.reverse), std::span<const Mat<2>>(piola),
                   std::span<Vec<2>>(force));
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
    internal_force(plain.p, plain.links, std::span<const Vec<2>>(plain.grad),
                   std::span<const Vec<2>>(plain.reverse), std::span<const Mat<2>>(same),
                   std::span<Vec<2>>(f2));
    for (Index i = 0; i < plain.p.owned; ++i) {
        const auto &x = plain.p.position[i];
        const bool deep =
            x.minCoeff() > 6.1 && x.maxCoeff() < 14 - 6.1; // two horizons from every edge
        if (deep)
            EXPECT_NEAR(f2[i].norm(), 0.0, 1e-9 * uniform.norm());
    }
}
