// Micro-benchmarks of one TLSPH solid step (velocity Verlet: F, stress, internal force,
// artificial viscosity, hourglass control): particle-steps and link updates per second; and
// of the fracture scan that follows each step in a run with a [damage] table.
#include "ehm/fracture/link_fracture.hpp"
#include "ehm/geom/lattice.hpp"
#include "ehm/links/kernel.hpp"
#include "ehm/mechanics/solid_model.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <omp.h>

using namespace ehm;

namespace {

template <int Dim> void solid_step(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    Box<Dim> box;
    box.hi = Vec<Dim>::Constant(n);
    const auto p = fill_lattice(make_lattice(box, 1.0), {});
    const auto links = build_links(p, 3.015, {}, box);
    SolidParameters params;
    params.density = 2260;
    params.young = 10.2e9;
    params.law = LinearElastic::from_young(10.2e9, 0.14, Dim, Plane::Strain);
    params.viscosity = {1.0, 1.0, 0.01, 1.5075, std::sqrt(4 * params.law.shear / (3 * 2260.0)),
                        2260};
    params.hourglass = 0.1;
    params.kernel_at_zero = CubicSpline<Dim>(3.015).value(0);
    SolidModel<Dim> solid(p, links, params);
    for (Index i = 0; i < p.owned; ++i)
        solid.velocity()[i] = Vec<Dim>::Constant(1e-3 * std::sin(0.1 * i));
    solid.evaluate_forces();
    const double dt = 0.5 * solid.stable_step(30);
    for (auto _ : state)
        solid.step(dt);
    const double particles = static_cast<double>(p.owned);
    state.counters["particles"] = particles;
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["link_updates_per_s"] = benchmark::Counter(
        static_cast<double>(links.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// The link scan of LinkFracture::break_links on a uniform stress at `range(2)` per cent of the
// tensile strength, where nothing breaks and the particle margins skip every link: the cost
// each step pays before failure.
template <int Dim> void fracture_scan(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    Box<Dim> box;
    box.hi = Vec<Dim>::Constant(n);
    const auto p = fill_lattice(make_lattice(box, 1.0), {});
    auto links = build_links(p, 3.015, {}, box);
    LinkFracture<Dim> fracture(p, links, std::vector<double>(p.owned, 4e6),
                               std::vector<double>(p.owned, 23.6e6),
                               std::vector<std::uint8_t>(p.owned, 1),
                               FailureCriteria::with_friction_angle(0.5236, true, true));
    Mat<Dim> sigma = Mat<Dim>::Zero();
    sigma(0, 0) = 4e6 * static_cast<double>(state.range(2)) / 100.0;
    sigma(1, 1) = -2e6;
    const std::vector<Mat<Dim>> stress(p.owned, sigma);
    for (auto _ : state) {
        const auto events = fracture.break_links(stress);
        benchmark::DoNotOptimize(events.data());
    }
    state.counters["particle_steps_per_s"] = benchmark::Counter(
        static_cast<double>(p.owned), benchmark::Counter::kIsIterationInvariantRate);
}

void solid_2d(benchmark::State &s) {
    solid_step<2>(s);
}
void solid_3d(benchmark::State &s) {
    solid_step<3>(s);
}
// The 2D scan keeps the name the tables of bench/README.md give.
void fracture_scan_2d_named(benchmark::State &s) {
    fracture_scan<2>(s);
}
void fracture_scan_3d(benchmark::State &s) {
    fracture_scan<3>(s);
}

} // namespace

BENCHMARK(solid_2d)
    ->Args({141, 1})
    ->Args({141, 2})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(fracture_scan_2d_named)
    ->Name("fracture_scan")
    ->Args({141, 1, 40})
    ->Args({141, 2, 40})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(fracture_scan_3d)->Args({46, 2, 40})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(solid_3d)->Args({46, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
