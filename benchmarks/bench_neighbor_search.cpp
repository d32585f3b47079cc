// Neighbor search on a still-water lattice: particle-neighborhoods per second.
#include "seep/neighbor_search.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

template <int Dim> std::vector<seep::Vec<Dim>> lattice(long n_target, double dx) {
  const auto side =
      static_cast<long>(std::ceil(std::pow(static_cast<double>(n_target), 1.0 / Dim)));
  std::vector<seep::Vec<Dim>> x;
  std::array<long, Dim> k{};
  while (true) {
    seep::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d)
      p[d] = (k[d] + 0.5) * dx;
    x.push_back(p);
    int d = 0;
    while (d < Dim && ++k[d] >= side)
      k[d++] = 0;
    if (d == Dim) break;
  }
  return x;
}

template <int Dim> void neighbor_search(benchmark::State& state) {
  const double dx = 0.01;
  const auto x = lattice<Dim>(state.range(0), dx);
  seep::CellListSearch<Dim> search(2.4 * dx, seep::PeriodicBox<Dim>{});
  for (auto _ : state) {
    auto list = search.build(x);
    benchmark::DoNotOptimize(list.index.data());
  }
  state.counters["particles"] = static_cast<double>(x.size());
  state.counters["particles_per_s"] = benchmark::Counter(
      static_cast<double>(x.size()) * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK(neighbor_search<2>)
    ->Arg(10'000)
    ->Arg(40'000)
    ->Arg(160'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(neighbor_search<3>)->Arg(40'000)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
