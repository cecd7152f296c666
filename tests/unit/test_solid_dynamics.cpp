// The TLSPH solid against continuum elasticity: plane-wave speeds from the discrete
// operator, energy conservation of free vibration, suppression of the hourglass mode, and
// uniaxial compression between platens (plane strain and plane stress).
#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/mechanics/solid_model.hpp"
#include "ehm/sim/solid_stage.hpp"
#include "solid_fixtures.hpp"

#include <gtest/gtest.h>

using namespace ehm;
using ehm::testing::unit_rock;

namespace {

struct Lattice2 {
    Particles<2> p;
    LinkList<2> links;
    Lattice2(int nx, int ny) {
        Box<2> box;
        box.hi = Vec<2>(nx, ny);
        p = fill_lattice(make_lattice(box, 1.0), {});
        links = build_links(p, 3.015, {}, box);
    }
};

// omega^2 = -f / (rho u) at interior particles for u = a sin(k x) e: c = omega / k.
double plane_wave_speed(const Vec<2> &polarisation) {
    Lattice2 l(96, 24);
    SolidModel<2> solid(l.p, l.links, unit_rock(0.25, Plane::Strain));
    const double k = 2 * M_PI / 48.0, a = 1e-7;
    for (Index i = 0; i < l.p.owned; ++i)
        solid.position()[i] =
            l.p.position[i] + a * std::sin(k * l.p.position[i].x()) * polarisation;
    solid.evaluate_forces();
    double num = 0, den = 0;
    for (Index i = 0; i < l.p.owned; ++i) {
        const auto &x = l.p.position[i];
        if (x.y() < 9 || x.y() > 15 || x.x() < 9 || x.x() > 87)
            continue;
        const double u = a * std::sin(k * x.x());
        num += -solid.force()[i].dot(polarisation) * u;
        den += u * u;
    }
    return std::sqrt(num / den) / k;
}

} // namespace

TEST(SolidDynamics, PlaneWaveSpeedsMatchElasticity) {
    const auto law = LinearElastic::from_young(1.0, 0.25, 2, Plane::Strain);
    const double cp = std::sqrt(law.p_wave_modulus()), cs = std::sqrt(law.shear);
    const double p = plane_wave_speed(Vec<2>(1, 0)), s = plane_wave_speed(Vec<2>(0, 1));
    std::printf("plane waves, wavelength 48 dx: c_p %.5f (exact %.5f), c_s %.5f (exact %.5f)\n", p,
                cp, s, cs);
    EXPECT_NEAR(p, cp, 0.02 * cp);
    EXPECT_NEAR(s, cs, 0.02 * cs);
}

TEST(SolidDynamics, FreeVibrationConservesEnergy) {
    Lattice2 l(16, 16);
    SolidModel<2> solid(l.p, l.links, unit_rock(0.25, Plane::Strain));
    const double dt = 0.25 * solid.stable_step();
    for (Index i = 0; i < l.p.owned; ++i) {
        const auto &x = l.p.position[i];
        solid.velocity()[i] =
            1e-4 * Vec<2>(std::sin(M_PI * x.x() / 16), std::cos(M_PI * x.y() / 16));
    }
    solid.evaluate_forces();
    const double e0 = solid.kinetic_energy() + solid.strain_energy();
    double worst = 0;
    for (int s = 0; s < 10000; ++s) {
        solid.step(dt);
        if (s % 100 == 0)
            worst =
                std::max(worst, std::abs(solid.kinetic_energy() + solid.strain_energy() - e0) / e0);
    }
    std::printf("free vibration, 10000 steps at a quarter of the stable step: max |dE|/E %.2e\n",
                worst);
    EXPECT_LT(worst, 5e-3);
}

// The checkerboard displacement is a zero-energy mode of the corrected-gradient operator: it
// leaves F = I inside. The hourglass term gives it a restoring force.
TEST(SolidDynamics, HourglassControlResistsTheZeroEnergyMode) {
    for (double c : {0.0, 0.1}) {
        Lattice2 l(16, 16);
        SolidModel<2> solid(l.p, l.links, unit_rock(0.25, Plane::Strain, c));
        std::vector<double> sign(l.p.owned);
        for (Index i = 0; i < l.p.owned; ++i) {
            sign[i] = (l.p.cell[i][0] + l.p.cell[i][1]) % 2 ? 1.0 : -1.0;
            solid.position()[i] = l.p.position[i] + Vec<2>(1e-6 * sign[i], 0.0);
        }
        solid.evaluate_forces();
        double restoring = 0, largest = 0;
        for (Index i = 0; i < l.p.owned; ++i) {
            const auto &x = l.p.position[i];
            if (x.minCoeff() < 6 || x.maxCoeff() > 10)
                continue;
            restoring += -solid.force()[i].x() * sign[i];
            largest = std::max(largest, solid.force()[i].norm());
        }
        std::printf("checkerboard mode, hourglass %.1f: interior restoring force %.3e\n", c,
                    restoring);
        if (c == 0.0)
            EXPECT_LT(largest, 1e-12); // zero energy: nothing resists it
        else
            EXPECT_GT(restoring, 1e-8);
    }
}

// Uniaxial compression between platens moving at +-v; the modulus and Poisson ratio are read
// with gauges in the middle third (Saint-Venant: away from the platen ends the stress is
// uniaxial), stress = platen reaction / width.
TEST(SolidDynamics, UniaxialCompressionRecoversModulusAndPoissonRatio) {
    for (auto plane : {Plane::Strain, Plane::Stress}) {
        const int nx = 16, ny = 40, layers = 4;
        Box<2> box;
        box.lo = Vec<2>(0, -layers);
        box.hi = Vec<2>(nx, ny + layers);
        Particles<2> p = fill_lattice(make_lattice(box, 1.0), {});
        LinkList<2> links = build_links(p, 3.015, {}, box);
        auto params =
            unit_rock(0.14, plane, 0.1); // the platens' velocity jump excites hourglass modes
        params.damping = 0.05;
        SolidModel<2> solid(p, links, params);
        const double v = 2e-5;
        std::vector<Index> top, gauge_lo, gauge_hi, left, right;
        for (Index i = 0; i < p.owned; ++i) {
            const auto &x = p.position[i];
            if (x.y() > ny)
                solid.prescribe(i, 0b10, Vec<2>(0, -v)), top.push_back(i);
            if (x.y() < 0)
                solid.prescribe(i, 0b10, Vec<2>(0, v));
            if (std::abs(x.y() - 13.5) < 0.1 && x.x() > 4 && x.x() < 12)
                gauge_lo.push_back(i);
            if (std::abs(x.y() - 26.5) < 0.1 && x.x() > 4 && x.x() < 12)
                gauge_hi.push_back(i);
            if (std::abs(x.y() - 20.5) < 0.1 && x.x() < 1)
                left.push_back(i);
            if (std::abs(x.y() - 20.5) < 0.1 && x.x() > nx - 1)
                right.push_back(i);
        }
        const double dt = 0.8 * solid.stable_step();
        auto mean_y = [&](const std::vector<Index> &set) {
            double s = 0;
            for (Index i : set)
                s += solid.position()[i].y() - p.position[i].y();
            return s / static_cast<double>(set.size());
        };
        std::vector<double> strain, stress, lateral;
        const int steps = static_cast<int>(1e-3 * ny / (2 * v) / dt); // to 0.1 % nominal strain
        for (int s = 1; s <= steps; ++s) {
            solid.step(dt);
            if (s % 20 != 0 || s < steps / 2)
                continue;
            double reaction = 0;
            for (Index i : top)
                reaction += p.volume[i] * solid.force()[i].y();
            const double eyy = (mean_y(gauge_hi) - mean_y(gauge_lo)) / 13.0;
            const double exx = (solid.position()[right[0]].x() - p.position[right[0]].x() -
                                (solid.position()[left[0]].x() - p.position[left[0]].x())) /
                               (nx - 1);
            strain.push_back(-eyy);
            stress.push_back(reaction / nx);
            lateral.push_back(exx);
        }
        // Least-squares slopes over the second half of the loading.
        auto slope = [](const std::vector<double> &x, const std::vector<double> &y) {
            double mx = 0, my = 0;
            for (std::size_t k = 0; k < x.size(); ++k)
                mx += x[k], my += y[k];
            mx /= x.size(), my /= y.size();
            double sxy = 0, sxx = 0;
            for (std::size_t k = 0; k < x.size(); ++k)
                sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
            return sxy / sxx;
        };
        const double modulus = slope(strain, stress), ratio = slope(strain, lateral);
        const double nu = 0.14;
        const double want_modulus = plane == Plane::Strain ? 1.0 / (1 - nu * nu) : 1.0;
        const double want_ratio = plane == Plane::Strain ? nu / (1 - nu) : nu;
        std::printf("uniaxial %s: modulus %.5f (exact %.5f), lateral/axial %.5f (exact %.5f)\n",
                    plane == Plane::Strain ? "plane strain" : "plane stress", modulus, want_modulus,
                    ratio, want_ratio);
        EXPECT_NEAR(modulus, want_modulus, 0.01 * want_modulus);
        EXPECT_NEAR(ratio, want_ratio, 0.01 * want_ratio);
    }
}

// Kirsch: a circular hole of radius a in a plate under uniaxial tension S along y has, on the
// line through its centre normal to the load, sigma_yy(x) = S (1 + a^2 / (2 x^2) + 3 a^4 / (2 x^4))
// (3 S at the edge). Checked at 3, 6 and 10 spacings from the edge; the plate is 12.5 hole
// diameters wide, where the finite-width correction is below 2 %.
TEST(SolidDynamics, KirschStressConcentrationAtACircularHole) {
    const ehm::testing::KirschPlate plate;
    ASSERT_GT(plate.far, 0);
    const auto &p = plate.particles;
    for (double gap : {3.0, 6.0, 10.0}) {
        const double x = plate.radius + gap;
        const double kirsch = ehm::testing::KirschPlate::analytic(x);
        // The two particle rows either side of the centre line, on both sides of the hole.
        double sum = 0;
        int count = 0;
        for (Index i = 0; i < p.owned; ++i) {
            const auto &q = p.position[i];
            const double dx = std::abs(std::abs(q.x() - 50) - x), dy = std::abs(q.y() - 50);
            if (dx < 0.51 && dy < 0.51)
                sum += plate.solid->cauchy()[i](1, 1), ++count;
        }
        const double measured = sum / count / plate.far;
        std::printf("Kirsch, %.0f spacings from the edge: sigma_yy / S = %.3f (Kirsch %.3f), %d "
                    "particles\n",
                    gap, measured, kirsch, count);
        EXPECT_NEAR(measured, kirsch, 0.10 * kirsch);
    }
}

// A free-free bar (200 x 4 spacings, plane strain) started in its fundamental longitudinal
// mode v = v0 cos(pi x / L): the kinetic energy oscillates at twice the mode frequency
// f = c_bar / (2 L), with c_bar = sqrt(E / ((1 - nu^2) rho0)) for a thin plane-strain bar.
TEST(SolidDynamics, BarVibratesAtTheBarWaveSpeed) {
    const int length = 200, thick = 4;
    Lattice2 l(length, thick);
    const double nu = 0.25;
    SolidModel<2> solid(l.p, l.links, unit_rock(nu, Plane::Strain, 0.1));
    for (Index i = 0; i < l.p.owned; ++i)
        solid.velocity()[i] = Vec<2>(1e-6 * std::cos(M_PI * l.p.position[i].x() / length), 0.0);
    solid.evaluate_forces();
    const double dt = 0.5 * solid.stable_step();
    const double c_bar = std::sqrt(1.0 / (1 - nu * nu));
    const double period = 2.0 * length / c_bar; // of the mode; the kinetic energy has half of it
    std::vector<double> minima;
    double e_prev2 = -1, e_prev = -1;
    for (int s = 0; s * dt < 2.2 * period; ++s) {
        const double e = solid.kinetic_energy();
        if (e_prev2 >= 0 && e_prev < e_prev2 && e_prev < e)
            minima.push_back((s - 1) * dt);
        e_prev2 = e_prev, e_prev = e;
        solid.step(dt);
    }
    ASSERT_GE(minima.size(), 4u);
    // Minima of the kinetic energy come every half period of the mode.
    const double measured =
        2.0 * (minima.back() - minima.front()) / static_cast<double>(minima.size() - 1);
    const double speed = 2.0 * length / measured;
    std::printf("free-free bar: wave speed %.5f (c_bar %.5f), from %zu kinetic-energy minima\n",
                speed, c_bar, minima.size());
    EXPECT_NEAR(speed, c_bar, 0.02 * c_bar);
}

// The summary figures of a nominal curve (docs/model.md, Nominal curve) on synthetic curves
// whose answers are known by construction.
namespace {
struct Curve {
    std::vector<double> strain, stress;
    void add(double e, double s) { strain.push_back(e), stress.push_back(s); }
};
// Linear loading at E from stress `offset` at zero strain to `peak`, then a linear softening
// to `residual` over as many points, then a plateau of `plateau` points.
Curve synthetic(double e_mod, double offset, double peak, double residual, int plateau) {
    Curve c;
    const int n = 200;
    const double e_peak = (peak - offset) / e_mod;
    for (int k = 0; k <= n; ++k)
        c.add(e_peak * k / n, offset + (peak - offset) * k / n);
    for (int k = 1; k <= n; ++k)
        c.add(e_peak * (1 + 0.5 * k / n), peak + (residual - peak) * k / n);
    for (int k = 1; k <= plateau; ++k)
        c.add(e_peak * 1.5 + 1e-5 * k, residual);
    return c;
}
} // namespace

TEST(CurveSummary, ModulusIgnoresAWetSamplesOffsetAndTheResidualIsThePlateau) {
    // A wet sample: 3 MPa of water push before the platens move (10 % of the peak).
    const auto c = synthetic(10e9, 3e6, 30e6, 18e6, 400);
    const auto s = summarise_curve(c.strain, c.stress);
    EXPECT_NEAR(s.modulus / 10e9, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(s.peak_stress, 30e6);
    ASSERT_TRUE(s.residual_stress.has_value());
    EXPECT_NEAR(*s.residual_stress, 18e6, 1e-6); // the last tenth lies on the plateau
}

TEST(CurveSummary, ModulusIgnoresAnImpactSpikeBelowTheBand) {
    // A sudden platen start: a 5 MPa spike in the first points (17 % of the peak), under the
    // 20 % floor of the band.
    auto c = synthetic(8e9, 0.0, 30e6, 10e6, 0);
    for (int k = 1; k < 6; ++k)
        c.stress[k] = 5e6;
    const auto s = summarise_curve(c.strain, c.stress);
    EXPECT_NEAR(s.modulus / 8e9, 1.0, 1e-9);
}

TEST(CurveSummary, NoResidualWhileTheCurveStillRises) {
    Curve c;
    for (int k = 0; k <= 100; ++k)
        c.add(1e-5 * k, 1e5 * k);
    const auto s = summarise_curve(c.strain, c.stress);
    EXPECT_FALSE(s.residual_stress.has_value());
    EXPECT_NEAR(s.modulus / 1e10, 1.0, 1e-9);
}

TEST(CurveSummary, EmptyCurveHasNoFigures) {
    const auto s = summarise_curve({}, {});
    EXPECT_EQ(s.modulus, 0.0);
    EXPECT_FALSE(s.residual_stress.has_value());
}
