// The machine's memory bandwidth limit, measured in the same run as the kernels: a STREAM-like
// triad a = b + s c over arrays far larger than the caches (bytes_per_s counts the 24 bytes
// moved per element: two reads and a write).
#include <benchmark/benchmark.h>
#include <omp.h>
#include <vector>

namespace {

void triad(benchmark::State &state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    omp_set_num_threads(static_cast<int>(state.range(1)));
    std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = 0.0;
        b[i] = 1.0;
        c[i] = 2.0;
    }
    const double s = 3.0;
    for (auto _ : state) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
            a[i] = b[i] + s * c[i];
        benchmark::ClobberMemory();
    }
    state.counters["bytes_per_s"] = benchmark::Counter(
        24.0 * static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(triad)
    ->Args({1 << 25, 1})
    ->Args({1 << 25, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
