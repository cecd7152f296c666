// Link fracture pieces against independent expectations: the criteria against Mohr-circle
// geometry, principal stresses against Eigen, the Weibull draws against the distribution's
// moments and CDF, and the bookkeeping after breaks against a model rebuilt from scratch.
#include "ehm/fracture/link_fracture.hpp"
#include "ehm/fracture/weibull.hpp"
#include "ehm/mechanics/solid_model.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "ehm/sim/crack_analysis.hpp"
#include "scenario_text.hpp"
#include "solid_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numeric>
#include <random>

using namespace ehm;

TEST(FailureCriteria, ShearMarginSignMatchesMohrCircleTangency) {
    // Eq 25 says the Mohr circle of (sigma_1, sigma_3) reaches the envelope
    // tau = c + sigma tan(phi) (compression positive). Geometry: the circle crosses the line
    // when the distance from its centre to the line is at most its radius.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-50e6, 50e6);
    const double c = 10e6;
    for (double phi_deg : {0.0, 20.0, 30.0, 45.0}) {
        const double phi = phi_deg * M_PI / 180.0;
        const auto crit = FailureCriteria::with_friction_angle(phi, false, true);
        for (int k = 0; k < 2000; ++k) {
            double a = u(rng), b = u(rng);
            const double s_max = std::max(a, b), s_min = std::min(a, b); // tension positive
            const double centre = -(s_max + s_min) / 2;                  // compression positive
            const double radius = (s_max - s_min) / 2;
            // line tan(phi) sigma - tau + c = 0; distance of (centre, 0)
            const double distance =
                std::abs(std::tan(phi) * centre + c) / std::hypot(std::tan(phi), 1.0);
            const bool below_apex = std::tan(phi) * centre + c < 0; // centre beyond the apex
            const bool fails = below_apex || distance <= radius;
            const double margin = crit.shear_margin(s_max, s_min, c);
            if (std::abs(distance - radius) > 1e-6 * c)
                EXPECT_EQ(margin >= 0, fails) << phi_deg << " " << s_max << " " << s_min;
        }
        // Uniaxial compression at the strength 2 c cos(phi) / (1 - sin(phi)) is on the envelope.
        const double ucs = 2 * c * std::cos(phi) / (1 - std::sin(phi));
        EXPECT_NEAR(crit.shear_margin(0.0, -ucs, c), 0.0, 1e-9 * c);
    }
}

TEST(FailureCriteria, TensionIsTestedFirstAndDisabledCriteriaNeverFire) {
    const auto both = FailureCriteria::with_friction_angle(M_PI / 6, true, true);
    EXPECT_EQ(both.test(4e6, 0.0, 4e6, 10e6), FailureMode::Tension);
    EXPECT_EQ(both.test(3.99e6, 0.0, 4e6, 10e6), FailureMode::None);
    EXPECT_EQ(both.test(0.0, -40e6, 4e6, 10e6), FailureMode::Shear);
    const auto shear_only = FailureCriteria::with_friction_angle(M_PI / 6, false, true);
    EXPECT_EQ(shear_only.test(5e6, 4.5e6, 4e6, 10e6), FailureMode::None);
    const auto tension_only = FailureCriteria::with_friction_angle(M_PI / 6, true, false);
    EXPECT_EQ(tension_only.test(0.0, -80e6, 4e6, 10e6), FailureMode::None);
}

TEST(FailureCriteria, PrincipalExtremesMatchEigen) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0.0, 1e6);
    for (int k = 0; k < 200; ++k) {
        Mat<2> a;
        a << n(rng), n(rng), 0, n(rng);
        a(1, 0) = a(0, 1);
        const auto [hi2, lo2] = principal_extremes<2>(a);
        const auto ev2 = Eigen::SelfAdjointEigenSolver<Mat<2>>(a).eigenvalues();
        EXPECT_NEAR(hi2, ev2[1], 1e-6);
        EXPECT_NEAR(lo2, ev2[0], 1e-6);
        Mat<3> b = Mat<3>::Zero();
        for (int r = 0; r < 3; ++r)
            for (int c = r; c < 3; ++c)
                b(r, c) = b(c, r) = n(rng);
        const auto [hi3, lo3] = principal_extremes<3>(b);
        const auto ev3 = Eigen::SelfAdjointEigenSolver<Mat<3>>(b).eigenvalues();
        EXPECT_NEAR(hi3, ev3[2], 1e-6);
        EXPECT_NEAR(lo3, ev3[0], 1e-6);
    }
}

TEST(Weibull, DrawsHaveTheRequestedMeanShapeAndDistribution) {
    const double mean = 4e6, omega = 10.0;
    const auto w = Weibull::with_mean(mean, omega);
    EXPECT_NEAR(w.mean(), mean, 1e-9 * mean);
    const int n = 200000;
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
        x[i] = w.quantile(uniform_open(1, static_cast<std::uint64_t>(i), 1));
        y[i] = w.quantile(uniform_open(1, static_cast<std::uint64_t>(i), 2));
    }
    // Mean: the coefficient of variation of Weibull(10) is 0.120, so the sample mean's
    // standard error is 0.027 %; 0.2 % is seven of them.
    const double m = std::accumulate(x.begin(), x.end(), 0.0) / n;
    EXPECT_NEAR(m / mean, 1.0, 2e-3);
    // Shape from the log moments: Var(ln X) = pi^2 / (6 omega^2).
    double lm = 0.0, lv = 0.0;
    for (double v : x)
        lm += std::log(v);
    lm /= n;
    for (double v : x)
        lv += (std::log(v) - lm) * (std::log(v) - lm);
    lv /= n - 1;
    EXPECT_NEAR(M_PI / std::sqrt(6.0 * lv) / omega, 1.0, 0.02);
    // Kolmogorov-Smirnov against 1 - exp(-(x/x0)^omega) at the 1 % level: D < 1.63 / sqrt(n).
    std::sort(x.begin(), x.end());
    double d = 0.0;
    for (int i = 0; i < n; ++i) {
        const double cdf = 1.0 - std::exp(-std::pow(x[i] / w.scale, omega));
        d = std::max({d, std::abs(cdf - double(i) / n), std::abs(cdf - double(i + 1) / n)});
    }
    EXPECT_LT(d, 1.63 / std::sqrt(double(n)));
    // The two streams (tensile strength, cohesion) are uncorrelated.
    std::vector<double> xs(n), ys(n);
    for (int i = 0; i < n; ++i) {
        xs[i] = uniform_open(1, static_cast<std::uint64_t>(i), 1) - 0.5;
        ys[i] = uniform_open(1, static_cast<std::uint64_t>(i), 2) - 0.5;
    }
    const double corr = std::inner_product(xs.begin(), xs.end(), ys.begin(), 0.0) / (n / 12.0);
    EXPECT_LT(std::abs(corr), 0.01);
}

namespace {
const char *weibull_block = R"(
name = "weibull-block"
[domain]
box = [[0, 0], [0.06, 0.04]]
spacing = 0.001
[material]
density = 2500
young_modulus = 1e10
poisson_ratio = 0.2
tensile_strength = "4 MPa"
cohesion = "20 MPa"
weibull = { shape = 10, seed = SEED }
[damage]
[time]
steps = 1
)";

std::unique_ptr<SolidSetup<2>> weibull_setup(int seed) {
    std::string text = weibull_block;
    text.replace(text.find("SEED"), 4, std::to_string(seed));
    return build_solid<2>(ehm::testing::scenario_from(text));
}
// A homogeneous block, width x 20 mm at 1 mm spacing, with the tension criterion.
std::unique_ptr<SolidSetup<2>> tension_block(const std::string &name, double width) {
    return build_solid<2>(ehm::testing::scenario_from(
        "name = \"" + name + "\"\n[domain]\nbox = [[0, 0], [" + std::to_string(width) +
        ", 0.02]]\nspacing = 0.001\n[material]\ndensity = 2500\nyoung_modulus = 1e10\n"
        "poisson_ratio = 0.2\ntensile_strength = \"4 MPa\"\n[damage]\ncriteria = "
        "[\"tension\"]\n[time]\nsteps = 1\n"));
}
} // namespace

TEST(Weibull, SampleStrengthsFollowTheSeedAndKeepTheMean) {
    const auto a = weibull_setup(1), b = weibull_setup(1), c = weibull_setup(2);
    const auto ta = a->fracture->tensile_strength(), tb = b->fracture->tensile_strength(),
               tc = c->fracture->tensile_strength();
    ASSERT_EQ(ta.size(), 2400u);
    EXPECT_TRUE(std::equal(ta.begin(), ta.end(), tb.begin()));
    EXPECT_FALSE(std::equal(ta.begin(), ta.end(), tc.begin()));
    // 2400 particles: standard error of the mean 0.25 %; 1 % is four of them.
    const double mt = std::accumulate(ta.begin(), ta.end(), 0.0) / double(ta.size());
    const auto co = a->fracture->cohesion();
    const double mc = std::accumulate(co.begin(), co.end(), 0.0) / double(co.size());
    EXPECT_NEAR(mt / 4e6, 1.0, 0.01);
    EXPECT_NEAR(mc / 20e6, 1.0, 0.01);
}

TEST(LinkFracture, UniformStressBreaksEveryLinkAtTheStrengthAndBothDirectionsTogether) {
    std::string text = weibull_block;
    text.replace(text.find("weibull = { shape = 10, seed = SEED }"), 37, "");
    auto s = build_solid<2>(ehm::testing::scenario_from(text));
    const Index n = s->particles.owned;
    std::vector<Mat<2>> stress(n, Mat<2>::Zero());
    for (auto &m : stress)
        m(0, 0) = 0.999 * 4e6;
    EXPECT_TRUE(s->fracture->break_links(stress).empty());
    for (auto &m : stress)
        m(0, 0) = 4e6; // exactly the strength: the criterion is >=
    const auto events = s->fracture->break_links(stress);
    LinkIndex real = 0;
    for (LinkIndex k = 0; k < s->links.size(); ++k) {
        real += s->links.partner[k] < n;
        EXPECT_EQ(s->links.factor[k], 0.0);
    }
    EXPECT_EQ(static_cast<LinkIndex>(events.size()) * 2, real);
    for (const auto &e : events) {
        EXPECT_LT(e.i, e.j);
        EXPECT_EQ(e.mode, FailureMode::Tension);
    }
    EXPECT_TRUE(std::is_sorted(events.begin(), events.end(), [](const auto &a, const auto &b) {
        return a.i != b.i ? a.i < b.i : a.j < b.j;
    }));
}

TEST(LinkFracture, IncrementalUpdateAfterBreaksEqualsARebuiltModel) {
    auto s = tension_block("rebuild", 0.03);
    auto &links = s->links;
    const Index n = s->particles.owned;
    // Break every link crossing the vertical line x = 15.3 mm, and a few more at random.
    std::vector<Index> touched;
    std::mt19937_64 rng(5);
    for (Index i = 0; i < n; ++i)
        for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
            const Index j = links.partner[k];
            const double xi = s->particles.position[i].x(), xj = s->particles.position[j].x();
            const bool crosses = (xi - 0.0153) * (xj - 0.0153) < 0;
            if (j > i && (crosses || rng() % 50 == 0)) {
                links.factor[k] = links.factor[links.reverse[k]] = 0.0;
                touched.push_back(i), touched.push_back(j);
            }
        }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    const auto before = s->solid->rows();
    s->solid->links_changed(touched);
    // The touched particles get rows of their own at the end of the pool; the others keep
    // theirs, shared as before.
    const auto &after = s->solid->rows();
    LinkIndex grown = 0;
    for (const Index i : touched)
        grown += links.offset[i + 1] - links.offset[i];
    EXPECT_EQ(after.pool.size(), before.pool.size() + static_cast<std::size_t>(grown));
    for (Index i = 0, t = 0; i < n; ++i) {
        const bool is_touched = t < static_cast<Index>(touched.size()) && touched[t] == i;
        t += is_touched;
        if (!is_touched)
            ASSERT_EQ(after.shift[i], before.shift[i]);
    }
    SolidModel<2> fresh(s->particles, links, s->solid->parameters());
    // The same deformed state in both: a shear and a wobble.
    for (Index i = 0; i < n; ++i) {
        const auto &X = s->particles.position[i];
        const Vec<2> x{X.x() + 1e-4 * X.y() + 1e-6 * std::sin(4e3 * X.x()), X.y()};
        s->solid->position()[i] = x;
        fresh.position()[i] = x;
    }
    s->solid->evaluate_forces();
    fresh.evaluate_forces();
    double scale = 0.0, diff = 0.0;
    for (Index i = 0; i < n; ++i) {
        scale = std::max(scale, fresh.force()[i].norm());
        diff = std::max(diff, (fresh.force()[i] - s->solid->force()[i]).norm());
    }
    EXPECT_GT(scale, 0.0);
    EXPECT_EQ(diff, 0.0); // each row is a function of its particle's links alone
    // A restore makes the rows again, shared as in a fresh model.
    s->solid->links_restored();
    EXPECT_EQ(s->solid->rows().pool.size(), fresh.rows().pool.size());
    s->solid->evaluate_forces();
    for (Index i = 0; i < n; ++i)
        ASSERT_EQ(fresh.force()[i], s->solid->force()[i]);
}

TEST(LinkFracture, ParticleThatLosesEveryLinkCarriesNoStressAndStaysFinite) {
    auto s = tension_block("lonely", 0.02);
    auto &links = s->links;
    const Index lonely = 210; // an interior particle
    std::vector<Index> touched{lonely};
    for (LinkIndex k = links.offset[lonely]; k < links.offset[lonely + 1]; ++k) {
        links.factor[k] = links.factor[links.reverse[k]] = 0.0;
        touched.push_back(links.partner[k]);
    }
    std::sort(touched.begin(), touched.end());
    s->solid->links_changed(touched);
    for (Index i = 0; i < s->particles.owned; ++i)
        s->solid->position()[i] = 1.001 * s->particles.position[i];
    s->solid->evaluate_forces();
    EXPECT_EQ(s->solid->cauchy()[lonely].norm(), 0.0);
    EXPECT_EQ(s->solid->force()[lonely].norm(), 0.0);
    for (Index i = 0; i < s->particles.owned; ++i)
        ASSERT_TRUE(s->solid->force()[i].allFinite());
}

TEST(LinkFracture, NearestRingModeKeepsEightMechanicalLinksAndAnExactAffinePatch) {
    auto s = build_solid<2>(ehm::testing::scenario_from(
        "name = \"nearest\"\n[domain]\nbox = [[0, 0], [0.02, 0.02]]\nspacing = 0.001\n"
        "[material]\ndensity = 2500\nyoung_modulus = 1e10\npoisson_ratio = 0.2\n"
        "tensile_strength = \"4 MPa\"\n[damage]\nlinks = \"nearest\"\ncriteria = "
        "[\"tension\"]\n[time]\nsteps = 1\n"));
    const auto &links = s->links;
    const Index n = s->particles.owned;
    const Index interior = 10 * 20 + 10;
    int intact = 0;
    for (LinkIndex k = links.offset[interior]; k < links.offset[interior + 1]; ++k)
        intact += links.factor[k] != 0.0;
    EXPECT_EQ(intact, 8);
    EXPECT_GT(links.offset[interior + 1] - links.offset[interior], 8); // the seepage keeps all
    for (Index i = 0; i < n; ++i)
        EXPECT_EQ(s->damage[i], 0.0);
    Mat<2> a;
    a << 1.001, 0.0004, -0.0002, 0.999;
    for (Index i = 0; i < n; ++i)
        s->solid->position()[i] = a * s->particles.position[i];
    s->solid->evaluate_forces();
    for (Index i = 0; i < n; ++i)
        EXPECT_LT((s->solid->deformation()[i] - a).norm(), 1e-12) << i;
}

// Eq 27 with the correction made again from the links left (guide): a particle whose matrix
// stays regular measures a homogeneous deformation exactly from whatever links it kept, so it
// carries the full stress of that deformation. Breaks soften the rock only through the
// surfaces they cut out of the force sums, not particle by particle (docs/model.md, Fracture).
TEST(LinkFracture, AParticleThatLostLinksKeepsTheStressOfAHomogeneousDeformation) {
    auto s = tension_block("kept", 0.02);
    auto &links = s->links;
    // Interior particles, the second five rows away from the first (beyond its links).
    const Index i = 210, untouched = 310;
    std::vector<Index> touched{i};
    std::mt19937_64 rng(3);
    LinkIndex kept = 0, all = links.offset[i + 1] - links.offset[i];
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        if (rng() % 5 < 2) { // about 40 % of its links break
            links.factor[k] = links.factor[links.reverse[k]] = 0.0;
            touched.push_back(links.partner[k]);
        } else {
            ++kept;
        }
    }
    ASSERT_GT(kept, all / 3);
    ASSERT_LT(kept, all - all / 4);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    ASSERT_FALSE(std::binary_search(touched.begin(), touched.end(), untouched));
    EXPECT_EQ(s->solid->links_changed(touched), 0); // nothing detached
    Mat<2> a;
    a << 0.999, 0.0004, -0.0002, 0.9985; // compression with a shear
    for (Index q = 0; q < s->particles.owned; ++q)
        s->solid->position()[q] = a * s->particles.position[q];
    s->solid->evaluate_forces();
    const auto &sigma = s->solid->cauchy();
    EXPECT_LT((s->solid->deformation()[i] - a).norm(), 1e-12);
    // The stress of the deformation, independently: the elastic law at F = a.
    const auto law = s->solid->parameters().law;
    const Mat<2> e = almansi<2>(a);
    const Mat<2> expected = law.cauchy<2>(e, 0.0);
    EXPECT_LT((sigma[i] - expected).norm(), 1e-9 * expected.norm());
    EXPECT_LT((sigma[untouched] - expected).norm(), 1e-9 * expected.norm());
}

TEST(LinkFracture, DetachedParticleFeelsNoHourglassForceUnderAffineMotion) {
    // Particle 210 keeps only its links to the three partners to its right on its row: its
    // correction matrix has rank one, so it is detached (zero gradients, F = 0).
    auto s = tension_block("detached", 0.02);
    auto &links = s->links;
    const Index i = 210;
    std::vector<Index> touched{i};
    for (LinkIndex k = links.offset[i]; k < links.offset[i + 1]; ++k) {
        const Vec<2> r = reference_vector(s->particles, links, i, k);
        if (std::abs(r.y()) < 1e-12 && r.x() > 0)
            continue;
        links.factor[k] = links.factor[links.reverse[k]] = 0.0;
        touched.push_back(links.partner[k]);
    }
    std::sort(touched.begin(), touched.end());
    s->solid->links_changed(touched);
    auto with = s->solid->parameters(), without = with;
    ASSERT_GT(with.hourglass, 0.0);
    without.hourglass = 0.0;
    SolidModel<2> a(s->particles, links, with), b(s->particles, links, without);
    Mat<2> m;
    m << 1.001, 0.0003, -0.0002, 0.9995;
    for (Index q = 0; q < s->particles.owned; ++q)
        a.position()[q] = b.position()[q] = m * s->particles.position[q];
    a.evaluate_forces();
    b.evaluate_forces();
    EXPECT_EQ(a.deformation()[i].determinant(), 0.0);
    double scale = 0.0, diff = 0.0;
    for (Index q = 0; q < s->particles.owned; ++q) {
        scale = std::max(scale, b.force()[q].norm());
        diff = std::max(diff, (a.force()[q] - b.force()[q]).norm());
    }
    EXPECT_GT(scale, 0.0);
    EXPECT_LE(diff, 1e-9 * scale); // the hourglass term vanishes for affine motion, here too
}

// The crack analysis of one tip: five tensile breaks in the tip zone are the (tensile)
// initiation, at the step of the fifth; shear-crack initiation waits for five shear breaks
// there, whatever came first; a restored state reports the same.
TEST(CrackAnalysis, ReportsTheInitiationAndTheLaterShearInitiationOfATip) {
    FlawTip<2> tip;
    tip.at = Vec<2>(0, 0), tip.outward = Vec<2>(1, 0), tip.normal = Vec<2>(0, 1);
    CrackAnalysis<2> cracks({tip}, 1.0, 4.0, 5);
    auto breaks = [&](long step, FailureMode mode, int count) {
        std::vector<BreakEvent> events(count);
        std::vector<Vec<2>> midpoints(count, Vec<2>(1.0, 0.5));
        for (auto &e : events)
            e.mode = mode;
        cracks.record({step, 1e-7 * double(step), 1e6, 1e-4}, events, midpoints);
    };
    breaks(10, FailureMode::Tension, 3);
    breaks(11, FailureMode::Shear, 2); // the fifth break in the zone: initiation, by tension 3:2
    breaks(20, FailureMode::Tension, 4);
    breaks(30, FailureMode::Shear, 2); // the fourth shear break
    auto j = cracks.tips_json()[0];
    EXPECT_EQ(j["initiation"]["step"], 11);
    EXPECT_EQ(j["initiation"]["mode"], "tension");
    EXPECT_TRUE(j["shear_initiation"].is_null());
    breaks(31, FailureMode::Shear, 1);
    j = cracks.tips_json()[0];
    EXPECT_EQ(j["shear_initiation"]["step"], 31);
    CrackAnalysis<2> restored({tip}, 1.0, 4.0, 5);
    restored.restore(cracks.state());
    EXPECT_EQ(restored.tips_json(), cracks.tips_json());
}
