// Micro-benchmarks of the seepage passes: particle-steps per second of one explicit step.
#include "ehm/config/document.hpp"
#include "ehm/setup/seepage_setup.hpp"
#include "ehm/sim/run_control.hpp"
#include "ehm/sim/seepage_stepper.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

using namespace ehm;

namespace {

Scenario square(int n, const char *scheme, int dimension) {
    const std::string box = dimension == 2 ? fmt::format("[[0, 0], [{}, {}]]", n, n)
                                           : fmt::format("[[0, 0, 0], [{}, {}, {}]]", n, n, n);
    const auto text =
        fmt::format("name = \"bench\"\ndimension = {}\n[domain]\nbox = {}\nspacing = 1\n"
                    "[hydraulics]\npermeability = 1e-6\nspecific_storage = 1e-5\n"
                    "[[hydraulics.boundaries]]\nwhere = {{ edge = \"left\" }}\npressure = 1e6\n"
                    "[seepage]\nscheme = \"{}\"\n[time]\nsteps = 1\n",
                    dimension, box, scheme);
    return read_scenario(parse_document(text, "bench"), "bench");
}

template <int Dim> void explicit_step(benchmark::State &state, const char *scheme) {
    const int n = static_cast<int>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    const auto sc = square(n, scheme, Dim);
    auto m = build_seepage_sample<Dim>(sc);
    SeepageStepper<Dim> run(sc, *m);
    for (auto _ : state)
        run.step(1e300);
    const double particles = static_cast<double>(m->particles.owned);
    state.counters["particles"] = particles;
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["bytes_per_particle"] =
        memory_bytes(sc, double(m->particles.size()), double(m->links.size())) / particles;
}

void paper_2d(benchmark::State &s) {
    explicit_step<2>(s, "paper");
}
void brookshaw_2d(benchmark::State &s) {
    explicit_step<2>(s, "brookshaw");
}
void paper_3d(benchmark::State &s) {
    explicit_step<3>(s, "paper");
}

} // namespace

BENCHMARK(paper_2d)
    ->Args({200, 1})
    ->Args({200, 2})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(brookshaw_2d)
    ->Args({200, 1})
    ->Args({200, 2})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(paper_3d)->Args({34, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN(); // one main for every micro-benchmark file
