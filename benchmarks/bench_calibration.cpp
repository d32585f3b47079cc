// Calibration: a fixed workload of the kinds that bound a step (streaming memory traffic, as in
// sparse matrix-vector products and particle loops, and dependent floating-point arithmetic),
// with no solver code in it. `ci/bench --check` divides every benchmark's time by this one's,
// measured in the same run, so that a slower or busier machine does not read as a regression.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

void calibration(benchmark::State& state) {
  // 3 x 4M doubles = 96 MiB: well beyond the caches, like the 160k-particle step's arrays.
  constexpr std::int64_t n = 4'000'000;
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
      a[i] = b[i] + 0.5 * c[i]; // triad
    double s = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : s)
    for (std::int64_t i = 0; i < n; ++i)
      s += std::sqrt(a[i] * b[i] + 1.0) * c[i]; // arithmetic on streamed data
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * 6 * n * static_cast<std::int64_t>(sizeof(double)));
}
BENCHMARK(calibration)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
