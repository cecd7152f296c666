// Contact of broken links (mechanics/link_contact.hpp) against independent expectations: a
// closed cut transmits a homogeneous uniaxial strain with the P-wave modulus it was calibrated
// for (the force across the cut against the pair virial of the calibration), opens without
// force, slides at the Coulomb cap with the slip's work as dissipation, and the pair forces
// are equal and opposite; the failure plane of a shear break lies at 45 - phi/2 from the load.
#include "ehm/fracture/failure_criteria.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/links/link_list.hpp"
#include "ehm/mechanics/elastic_law.hpp"
#include "ehm/mechanics/link_contact.hpp"
#include "ehm/setup/slot_setup.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "scenario_text.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <string>

using namespace ehm;

namespace {

// A 60 x 40 lattice (unit spacing) cut through its width by a closed (zero-width) flaw at
// y = 20; every particle eligible, every cut link a contact.
struct ClosedCut {
    Particles<2> particles;
    LinkList<2> links;
    std::unique_ptr<LinkContact<2>> contact;
    double modulus = 0.0;

    explicit ClosedCut(double friction = 0.5) {
        Box<2> box;
        box.lo = Vec<2>(0, 0);
        box.hi = Vec<2>(60, 40);
        FlawSpec cut;
        cut.center = {30, 20, 0};
        cut.length = 80;
        cut.width = 0;
        const std::vector<Slot<2>> slots{make_slot<2>(cut, box)};
        particles = fill_lattice(make_lattice(box, 1.0), slots);
        links = build_links(particles, 3.015, slots, box);
        modulus = LinearElastic::from_young(1.0, 0.2, 2, Plane::Strain).p_wave_modulus();
        std::vector<std::uint8_t> eligible(particles.owned, 1);
        ContactParameters params;
        params.shear_ratio = 0.5;
        params.friction = friction;
        params.kappa = contact_kappa<2>(particles, links, eligible, modulus, 1);
        contact = std::make_unique<LinkContact<2>>(particles, links, eligible, params);
        for (LinkIndex k = 0; k < links.size(); ++k)
            if (links.factor[k] == 0.0)
                contact->enable(k, Vec<2>(0, 1));
    }
    // The contact forces after one step that moves the particles from the reference by
    // displacement(X), at constant velocity over a unit time.
    template <class U> std::vector<Vec<2>> forces_after(U &&displacement) {
        std::vector<Vec<2>> x(particles.owned), v(particles.owned),
            f(particles.owned, Vec<2>::Zero());
        for (Index i = 0; i < particles.owned; ++i) {
            v[i] = displacement(particles.position[i]);
            x[i] = particles.position[i] + v[i];
        }
        contact->add_forces(x, v, 1.0, f);
        return f;
    }
    // Sum of V_i f_i over the particles above the cut with 15 <= x <= 45 (a horizon and more
    // from the sides), per unit width: the traction the lower half puts on the upper half.
    [[nodiscard]] Vec<2> traction_on_upper(const std::vector<Vec<2>> &f) const {
        Vec<2> sum = Vec<2>::Zero();
        for (Index i = 0; i < particles.owned; ++i) {
            const auto &p = particles.position[i];
            if (p.y() > 20 && p.x() >= 15 && p.x() <= 45)
                sum += particles.volume[i] * f[i];
        }
        return sum / 30.0;
    }
};

} // namespace

TEST(LinkContact, ClosedCutCarriesUniaxialStrainWithThePWaveModulus) {
    ClosedCut c;
    ASSERT_GT(c.links.size(), 0);
    const double eps = -1e-4; // compression along y
    const auto f = c.forces_after([&](const Vec<2> &x) { return Vec<2>(0, eps * (x.y() - 20)); });
    // The cut sum of the pairs that cross y = 20 against sigma_yy = M eps of the calibration's
    // virial: the lower half pushes the upper half up with -M eps per unit width.
    const Vec<2> t = c.traction_on_upper(f);
    EXPECT_NEAR(t.y() / (-c.modulus * eps), 1.0, 1e-9); // linear in the displacement
    EXPECT_NEAR(t.x(), 0.0, 1e-12);
    // No force on particles more than a horizon from the cut (no contact there).
    for (Index i = 0; i < c.particles.owned; ++i)
        if (std::abs(c.particles.position[i].y() - 20) > 3.1)
            EXPECT_EQ(f[i].norm(), 0.0) << i;
    EXPECT_GT(c.contact->closed(), 0);
    EXPECT_EQ(c.contact->sliding(), 0);
}

TEST(LinkContact, OpenCutCarriesNothingAndResetsItsSprings) {
    ClosedCut c;
    (void)c.forces_after([](const Vec<2> &x) { return Vec<2>(1e-4 * (x.y() - 20), -1e-4 * (x.y() - 20)); });
    // Pulled apart (tension across the cut), with some shear: no force, no stored spring.
    const auto f = c.forces_after([](const Vec<2> &x) { return Vec<2>(0, 1e-4 * (x.y() - 20)); });
    for (Index i = 0; i < c.particles.owned; ++i)
        EXPECT_EQ(f[i].norm(), 0.0) << i;
    ASSERT_FALSE(c.contact->slots().empty());
    for (const auto &s : c.contact->slots())
        EXPECT_EQ(Eigen::Map<const Vec<2>>(s.shear.data()).norm(), 0.0);
    EXPECT_EQ(c.contact->closed(), 0);
}

TEST(LinkContact, ForcesAreEqualAndOppositeUnderCompressionAndShear) {
    ClosedCut c(0.3);
    // Compression and shear across the cut, some pairs sliding.
    const auto f = c.forces_after([](const Vec<2> &x) {
        const double above = x.y() > 20 ? 1.0 : 0.0;
        return Vec<2>(2e-4 * above, -1e-4 * (x.y() - 20));
    });
    Vec<2> total = Vec<2>::Zero();
    double scale = 0.0;
    for (Index i = 0; i < c.particles.owned; ++i)
        total += c.particles.volume[i] * f[i], scale += c.particles.volume[i] * f[i].norm();
    // Both directions of a pair hold negated springs: the sum is zero up to its round-off.
    EXPECT_LT(total.norm(), 1e-14 * scale);
    EXPECT_GT(c.contact->sliding(), 0);
    EXPECT_LT(c.traction_on_upper(f).x(), 0.0); // friction resists the upper half's motion
}

// One pair, particle j one spacing above i, across a plane normal to y: the tangential force
// is beta k_n s below the cap and tan(phi_r) F_n at it, the slip's work is dissipated, and
// opening resets the spring.
TEST(LinkContact, OnePairFollowsCundallStrackWithTheCoulombCap) {
    Box<2> box;
    box.lo = Vec<2>(0, 0);
    box.hi = Vec<2>(1, 2);
    const auto particles = fill_lattice(make_lattice(box, 1.0), {});
    const auto links = build_links(particles, 3.015, {}, box);
    ASSERT_EQ(links.size(), 2);
    ContactParameters params;
    params.kappa = 2.0, params.shear_ratio = 0.5, params.friction = 0.4;
    LinkContact<2> contact(particles, links, {1, 1}, params);
    contact.enable(0, Vec<2>(0, -1)); // either sign
    const Index lower = particles.position[0].y() < particles.position[1].y() ? 0 : 1;
    const Index upper = 1 - lower;
    const double k_n = 2.0; // kappa V V / L with unit volumes and length
    auto push = [&](double shear, double overlap) { // j's step relative to i
        std::vector<Vec<2>> x(particles.position.begin(), particles.position.end());
        std::vector<Vec<2>> v(2, Vec<2>::Zero()), f(2, Vec<2>::Zero());
        v[upper] = Vec<2>(shear, -overlap);
        x[upper] += v[upper];
        contact.add_forces(x, v, 1.0, f);
        return f;
    };
    // Below the cap: F_n = k_n d along the plane's normal, F_t = beta k_n s.
    auto f = push(1e-4, 1e-3);
    EXPECT_NEAR(f[upper].y(), k_n * 1e-3, 1e-9 * k_n * 1e-3);
    EXPECT_NEAR(f[upper].x(), -0.5 * k_n * 1e-4, 1e-9 * 0.5 * k_n * 1e-4);
    EXPECT_EQ(contact.sliding(), 0);
    EXPECT_EQ(contact.dissipated(), 0.0);
    EXPECT_EQ((f[upper] + f[lower]).norm(), 0.0);
    // Beyond it: |F_t| = tan(phi_r) F_n exactly.
    f = push(1e-2, 1e-3);
    EXPECT_NEAR(f[upper].y(), k_n * 1e-3, 1e-9 * k_n * 1e-3);
    EXPECT_NEAR(-f[upper].x(), 0.4 * f[upper].y(), 1e-9 * f[upper].y());
    EXPECT_EQ(contact.sliding(), 1);
    EXPECT_GT(contact.dissipated(), 0.0);
    // Open: nothing, and the spring is gone.
    f = push(0.0, -1e-2);
    EXPECT_EQ(f[upper].norm(), 0.0);
    EXPECT_EQ(contact.shear_of(0).norm(), 0.0);
}

TEST(FailurePlane, TensionOpensNormalToSmaxAndShearAlongTheMohrCoulombPlane) {
    // Uniaxial compression along y: s_min = -1 along y, s_max = 0 along x.
    Mat<2> s;
    s << 0.0, 0.0, 0.0, -1.0;
    const double phi = M_PI / 6;
    const Vec<2> t = failure_plane_normal<2>(s, FailureMode::Tension, std::sin(phi), Vec<2>(1, 0));
    EXPECT_NEAR(std::abs(t.x()), 1.0, 1e-12);
    // The shear plane at 45 - phi/2 = 30 deg from the load axis: its normal 60 deg from y.
    const Vec<2> m = failure_plane_normal<2>(s, FailureMode::Shear, std::sin(phi), Vec<2>(1, 1));
    EXPECT_NEAR(std::abs(m.y()), std::cos(M_PI / 3), 1e-12);
    EXPECT_NEAR(std::abs(m.x()), std::sin(M_PI / 3), 1e-12);
    EXPECT_GT(std::abs(m.dot(Vec<2>(1, 1))), std::abs(Vec<2>(m.x(), -m.y()).dot(Vec<2>(1, 1))));
}

// Contact platens (loading.platens.interface = "contact"): every mechanical rock-platen link
// leaves the TLSPH sums and becomes a platen contact normal to the loading face; the rock's
// end rows count no damage for it; with "bonded" nothing changes. The contacts carry the
// platen's own friction: a platen pressed and slid across the rock pushes sideways with
// tan(phi_platen) of its normal force, whatever the cracks' friction angle.
TEST(PlatenContact, ReplacesTheRockPlatenLinksAndSlidesWithItsOwnFriction) {
    const auto setup = [](const std::string &platens) {
        return build_solid<2>(ehm::testing::scenario_from(
            "name = \"p\"\n[domain]\nbox = [[0, 0], [0.016, 0.032]]\nspacing = 0.001\n"
            "[material]\ndensity = 2500\nyoung_modulus = 1e10\npoisson_ratio = 0.2\n"
            "friction_angle = \"45 deg\"\n[loading]\nplatens = { top = -0.05, bottom = 0.05" +
            platens + " }\n[time]\nsteps = 1\n"));
    };
    const auto bonded = setup("");
    EXPECT_EQ(bonded->contact, nullptr);
    EXPECT_TRUE(std::all_of(bonded->links.factor.begin(), bonded->links.factor.end(),
                            [](double f) { return f == 1.0; }));
    const auto s = setup(", interface = \"contact\", friction_angle = \"10 deg\"");
    ASSERT_NE(s->contact, nullptr);
    const Index n = s->particles.owned;
    const auto rock = [&](Index i) { return s->kind[i] == SolidKind::Rock; };
    LinkIndex platen_links = 0;
    for (Index i = 0; i < n; ++i)
        for (LinkIndex k = s->links.offset[i]; k < s->links.offset[i + 1]; ++k) {
            const Index j = s->links.partner[k];
            if (j >= n)
                continue;
            const bool across = rock(i) != rock(j);
            platen_links += across;
            EXPECT_EQ(s->links.factor[k], across ? 0.0 : 1.0);
            EXPECT_EQ(s->contact->enabled(k), across);
        }
    EXPECT_EQ(platen_links, static_cast<LinkIndex>(s->platen_cuts.size()));
    EXPECT_GT(platen_links, 0);
    for (Index i = 0; i < n; ++i)
        if (rock(i))
            EXPECT_EQ(s->damage[i], 0.0) << i;
    // The top platen pressed 1 um into the rock and slid 0.5 mm sideways in one step.
    std::vector<Vec<2>> x(s->particles.position.begin(), s->particles.position.begin() + n),
        v(n, Vec<2>::Zero()), f(n, Vec<2>::Zero());
    for (Index i = 0; i < n; ++i)
        if (s->kind[i] == SolidKind::TopPlaten) {
            v[i] = Vec<2>(5e-4, -1e-6);
            x[i] += v[i];
        }
    s->contact->add_forces(x, v, 1.0, f);
    Vec<2> on_platen = Vec<2>::Zero();
    for (Index i = 0; i < n; ++i)
        if (s->kind[i] == SolidKind::TopPlaten)
            on_platen += s->particles.volume[i] * f[i];
    EXPECT_GT(on_platen.y(), 0.0); // pushed back up
    EXPECT_LT(on_platen.x(), 0.0); // friction against the slide
    EXPECT_NEAR(-on_platen.x() / on_platen.y(), std::tan(10.0 * M_PI / 180.0), 1e-9);
    EXPECT_EQ(s->contact->sliding(), s->contact->closed());
}
