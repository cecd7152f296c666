// Micro-benchmark of one coupled step as a run takes it (sim/hydro_coupling.hpp): the seepage
// up to the step's end (an implicit Brookshaw solve every tenth step, as in the section-4
// examples, each followed by the pore water's push on the skeleton from the new heads), then
// the solid's velocity-Verlet step. A square (cube) of Table 3 rock with water held at 1 MPa
// on its left edge and drained on its right, elastic (the fracture scan is `fracture_scan`).
// Counts particle-steps and, for the coupled step, the bytes per particle of the run's memory
// estimate (the figure `ehmsph check` prints), so that bytes x particle-steps/s, the rate if
// each step read every array once, can be set beside the triad's bandwidth.
#include "ehm/config/document.hpp"
#include "ehm/config/scenario.hpp"
#include "ehm/coupling/hydro_coupling.hpp"
#include "ehm/setup/solid_setup.hpp"
#include "ehm/sim/run_control.hpp"

#include <benchmark/benchmark.h>
#include <chrono>
#include <fmt/format.h>
#include <omp.h>
#include <optional>

using namespace ehm;

namespace {

std::string coupled_block(int n, int dim) {
    const std::string hi = dim == 2 ? fmt::format("[\"{0} mm\", \"{0} mm\"]", 0.75 * n)
                                    : fmt::format("[\"{0} mm\", \"{0} mm\", \"{0} mm\"]", 0.75 * n);
    const std::string lo = dim == 2 ? "[\"0 mm\", \"0 mm\"]" : "[\"0 mm\", \"0 mm\", \"0 mm\"]";
    return fmt::format(R"(name = "bench-coupled"
dimension = {0}
[domain]
box = [{1}, {2}]
spacing = "0.75 mm"
[hydraulics]
permeability = "1e-8 m/s"
porosity = 0.05
[[hydraulics.boundaries]]
where = {{ edge = "left" }}
pressure = "1 MPa"
[[hydraulics.boundaries]]
where = {{ edge = "right" }}
pressure = "0 MPa"
[seepage]
scheme = "brookshaw"
integration = "implicit"
tolerance = 1e-8
[coupling]
flaw_water = "pore_pressure"
seepage_dt = "1e-6 s"
[material]
density = "2260 kg/m3"
young_modulus = "10.2 GPa"
poisson_ratio = 0.14
[mechanics]
{3}artificial_viscosity = {{ alpha = 1.0, beta = 1.0 }}
hourglass = 0.1
dt = "1e-7 s"
[time]
steps = 1
)",
                       dim, lo, hi, dim == 2 ? "plane = \"strain\"\n" : "");
}

// With `coupled` false, the dry twin: the same skeleton stepped without the water (the speed
// issue's coupled-over-dry ratio, on one lattice).
template <int Dim, bool coupled> void coupled_step(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    const Scenario sc =
        read_scenario(parse_document(coupled_block(n, Dim), "bench.toml"), "bench.toml");
    const auto setup = build_solid<Dim>(sc);
    auto &solid = *setup->solid;
    const double dt = 1e-7;
    std::optional<HydroCoupling<Dim>> coupling; // the dry twin has no water at all
    if constexpr (coupled)
        coupling.emplace(sc, *setup, dt);
    solid.evaluate_forces();
    double t = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : state) {
        t += dt;
        if constexpr (coupled)
            coupling->advance_to(t); // the seepage steps due, then the push from the new heads
        solid.step(dt);
    }
    const double loop =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double particles = static_cast<double>(setup->particles.owned);
    state.counters["particles"] = particles;
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate);
    if constexpr (coupled) { // the estimate is the coupled run's: the dry twin holds less
        const double bytes = memory_estimate(sc) / particles;
        state.counters["bytes_per_particle"] = bytes;
        state.counters["model_bytes_per_s"] =
            benchmark::Counter(particles * bytes, benchmark::Counter::kIsIterationInvariantRate);
        // The seepage and the push's part of the loop (the speed issue: at most a quarter).
        state.counters["coupling_share"] = loop > 0.0 ? coupling->seconds() / loop : 0.0;
    }
}

void coupled_2d(benchmark::State &s) {
    coupled_step<2, true>(s);
}
void coupled_3d(benchmark::State &s) {
    coupled_step<3, true>(s);
}
void dry_twin_2d(benchmark::State &s) {
    coupled_step<2, false>(s);
}
void dry_twin_3d(benchmark::State &s) {
    coupled_step<3, false>(s);
}

} // namespace

BENCHMARK(coupled_2d)->Args({141, 1})->Args({141, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(coupled_3d)->Args({34, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(dry_twin_2d)
    ->Args({141, 1})
    ->Args({141, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(dry_twin_3d)->Args({34, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
