#pragma once
// Solid set-ups shared by the tests and the figure tool, so that a figure shows exactly what
// a test checks.
#include "ehm/setup/slot_setup.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/mechanics/solid_model.hpp"

#include <memory>
#include <vector>

namespace ehm::testing {

// E = rho0 = 1, no viscosity: the continuum speeds are sqrt((lambda + 2G)) and sqrt(G).
inline SolidParameters unit_rock(double nu, Plane plane, double hourglass = 0.0) {
    SolidParameters s;
    s.density = 1.0;
    s.young = 1.0;
    s.law = LinearElastic::from_young(1.0, nu, 2, plane);
    s.viscosity.alpha = s.viscosity.beta = 0.0;
    s.hourglass = hourglass;
    s.kernel_at_zero = CubicSpline<2>(3.015).value(0.0);
    return s;
}

// A 100 x 100 plate (unit spacing) with a hole of radius 4 at (50, 50), pulled slowly by
// platens along y and damped to rest. `far` is the applied stress S = reaction / width.
struct KirschPlate {
    static constexpr double radius = 4.0;
    Particles<2> particles;
    LinkList<2> links;
    std::unique_ptr<SolidModel<2>> solid;
    double far = 0.0;

    KirschPlate() {
        const int n = 100, layers = 4;
        Box<2> box;
        box.lo = Vec<2>(0, -layers);
        box.hi = Vec<2>(n, n + layers);
        FlawSpec hole;
        hole.circle = true;
        hole.radius = radius;
        hole.center = {50, 50, 0};
        const std::vector<Slot<2>> slots{make_slot<2>(hole, box)};
        particles = fill_lattice(make_lattice(box, 1.0), slots);
        links = build_links(particles, 3.015, slots, box);
        auto params = unit_rock(0.25, Plane::Strain, 0.1);
        params.damping = 0.03;
        solid = std::make_unique<SolidModel<2>>(particles, links, params);
        std::vector<Index> top;
        for (Index i = 0; i < particles.owned; ++i) {
            if (particles.position[i].y() > n)
                solid->prescribe(i, 0b10, Vec<2>(0, 1e-5)), top.push_back(i);
            if (particles.position[i].y() < 0)
                solid->prescribe(i, 0b10, Vec<2>(0, -1e-5));
        }
        const double dt = 0.5 * solid->stable_step();
        for (int s = 0; s < static_cast<int>(1500.0 / dt); ++s)
            solid->step(dt);
        double reaction = 0;
        for (Index i : top)
            reaction += particles.volume[i] * solid->force()[i].y();
        far = -reaction / n; // tension: the sample pulls the top platen down
    }
    // Kirsch: sigma_yy / S on the line through the centre normal to the load, at distance x.
    static double analytic(double x) {
        const double r = x / radius;
        return 1 + 0.5 / (r * r) + 1.5 / (r * r * r * r);
    }
};

} // namespace ehm::testing
