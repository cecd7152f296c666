// Writes the data behind the solid-mechanics figures of docs/validation.md (CSV files in the
// folder given): the plane-wave dispersion of the TLSPH operator against c_p and c_s, the
// energy of free vibration over 10,000 steps, and the Kirsch profile next to a hole.
// Usage: solid_figures OUT_DIR   (plots: bench/cases/solid_figures.py)
#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/mechanics/solid_model.hpp"
#include "solid_fixtures.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace ehm;
using ehm::testing::unit_rock;

namespace {

void dispersion(const std::string &dir) {
    FILE *out = std::fopen((dir + "/dispersion.csv").c_str(), "w");
    std::fprintf(out, "wavelength_dx,c_p,c_s,c_p_exact,c_s_exact\n");
    Box<2> box;
    box.hi = Vec<2>(192, 24);
    const auto p = fill_lattice(make_lattice(box, 1.0), {});
    const auto links = build_links(p, 3.015, {}, box);
    const auto law = LinearElastic::from_young(1.0, 0.25, 2, Plane::Strain);
    for (double wavelength : {6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0, 96.0}) {
        double c[2];
        for (int pol = 0; pol < 2; ++pol) {
            SolidModel<2> solid(p, links, unit_rock(0.25, Plane::Strain));
            const double k = 2 * M_PI / wavelength, a = 1e-7;
            const Vec<2> e = pol == 0 ? Vec<2>(1, 0) : Vec<2>(0, 1);
            for (Index i = 0; i < p.owned; ++i)
                solid.position()[i] = p.position[i] + a * std::sin(k * p.position[i].x()) * e;
            solid.evaluate_forces();
            double num = 0, den = 0;
            for (Index i = 0; i < p.owned; ++i) {
                const auto &x = p.position[i];
                if (x.y() < 9 || x.y() > 15 || x.x() < 9 || x.x() > 183)
                    continue;
                const double u = a * std::sin(k * x.x());
                num += -solid.force()[i].dot(e) * u, den += u * u;
            }
            c[pol] = std::sqrt(num / den) / k;
        }
        std::fprintf(out, "%g,%.6f,%.6f,%.6f,%.6f\n", wavelength, c[0], c[1],
                     std::sqrt(law.p_wave_modulus()), std::sqrt(law.shear));
    }
    std::fclose(out);
}

void energy(const std::string &dir) {
    FILE *out = std::fopen((dir + "/energy.csv").c_str(), "w");
    std::fprintf(out, "step,kinetic_quarter,strain_quarter,kinetic_half,strain_half\n");
    Box<2> box;
    box.hi = Vec<2>(16, 16);
    const auto p = fill_lattice(make_lattice(box, 1.0), {});
    const auto links = build_links(p, 3.015, {}, box);
    SolidModel<2> quarter(p, links, unit_rock(0.25, Plane::Strain)),
        half(p, links, unit_rock(0.25, Plane::Strain));
    const double dt = quarter.stable_step();
    for (auto *s : {&quarter, &half})
        for (Index i = 0; i < p.owned; ++i)
            s->velocity()[i] = 1e-4 * Vec<2>(std::sin(M_PI * p.position[i].x() / 16),
                                             std::cos(M_PI * p.position[i].y() / 16));
    quarter.evaluate_forces();
    half.evaluate_forces();
    for (int step = 0; step <= 10000; ++step) {
        if (step % 50 == 0)
            std::fprintf(out, "%d,%.9g,%.9g,%.9g,%.9g\n", step, quarter.kinetic_energy(),
                         quarter.strain_energy(), half.kinetic_energy(), half.strain_energy());
        quarter.step(0.25 * dt);
        half.step(0.5 * dt);
    }
    std::fclose(out);
}

void kirsch(const std::string &dir) {
    const ehm::testing::KirschPlate plate;
    FILE *out = std::fopen((dir + "/kirsch.csv").c_str(), "w");
    std::fprintf(out, "x_over_a,sigma_yy_over_S,kirsch\n");
    for (Index i = 0; i < plate.particles.owned; ++i) {
        const auto &q = plate.particles.position[i];
        if (std::abs(q.y() - 50.5) > 1e-9 || q.x() < 50)
            continue;
        const double x = q.x() - 50;
        std::fprintf(out, "%.4f,%.6f,%.6f\n", x / plate.radius,
                     plate.solid->cauchy()[i](1, 1) / plate.far,
                     ehm::testing::KirschPlate::analytic(x));
    }
    std::fclose(out);
}

} // namespace

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
        return 2;
    }
    std::filesystem::create_directories(argv[1]);
    dispersion(argv[1]);
    energy(argv[1]);
    kirsch(argv[1]);
    return 0;
}
