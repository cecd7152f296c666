// Micro-benchmarks of the seepage passes: particle-steps per second of one explicit step; and,
// beside it on the same lattice and links, `plain_two_pass`: a straightforward two-pass gather
// kernel of the paper's scheme (Eq 4) written for comparison only (CSR links with a 32-bit
// partner and a stored gradient per link; the Darcy pass, the divergence pass, the update).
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
    state.counters["on_stencil"] =
        static_cast<double>(m->seepage->stencil().on_stencil()) / particles;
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

// The yardstick: the paper scheme's two passes written the plain way, over a copy of the
// model's links and their gradients (ghost heads are left as they are: no refresh).
void plain_two_pass(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    const auto sc = square(n, "paper", 2);
    const auto m = build_seepage_sample<2>(sc);
    const Index owned = m->particles.owned;
    const Index size = m->particles.size();
    const std::vector<LinkIndex> offset = m->links.offset;
    const std::vector<std::int32_t> partner = m->links.partner;
    std::vector<Vec<2>> grad(partner.size());
    for (Index i = 0; i < owned; ++i)
        for (LinkIndex k = offset[i]; k < offset[i + 1]; ++k)
            grad[k] = m->links.grad(i, k);
    const std::vector<double> V = m->particles.volume;
    std::vector<double> head(size), kappa(size, 1e-6), storage(owned, 1e-5), rate(owned);
    std::vector<Vec<2>> darcy(size, Vec<2>::Zero());
    for (Index i = 0; i < size; ++i)
        head[i] = 1e-3 * static_cast<double>(i % 97);
    for (auto _ : state) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < owned; ++i) {
            Vec<2> v = Vec<2>::Zero();
            for (LinkIndex k = offset[i]; k < offset[i + 1]; ++k) {
                const Index j = partner[k];
                v += 0.5 * (kappa[i] + kappa[j]) * V[j] * (head[i] - head[j]) * grad[k];
            }
            darcy[i] = v;
        }
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < owned; ++i) {
            double sum = 0.0;
            for (LinkIndex k = offset[i]; k < offset[i + 1]; ++k) {
                const Index j = partner[k];
                sum += V[j] * (darcy[i] - darcy[j]).dot(grad[k]);
            }
            rate[i] = sum / storage[i];
        }
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < owned; ++i)
            head[i] += 1e-9 * rate[i];
        benchmark::ClobberMemory();
    }
    state.counters["particles"] = static_cast<double>(owned);
    state.counters["particle_steps_per_s"] = benchmark::Counter(
        static_cast<double>(owned), benchmark::Counter::kIsIterationInvariantRate);
}

// 40,000 and 1,000,000 particles on 1 and 2 threads.
void sizes(benchmark::internal::Benchmark *b) {
    for (const int n : {200, 1000})
        for (const int threads : {1, 2})
            b->Args({n, threads});
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

} // namespace

BENCHMARK(paper_2d)->Apply(sizes);
BENCHMARK(brookshaw_2d)->Apply(sizes);
BENCHMARK(plain_two_pass)->Apply(sizes);
BENCHMARK(paper_3d)->Args({34, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN(); // one main for every micro-benchmark file
