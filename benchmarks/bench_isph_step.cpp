// One stabilized ISPH step of the hydrostatic tank (scenes/hydrostatic_2d.toml, hydrostatic_3d
// for 3D) at a given particle count, for each PPE backend: particle-steps per second, and where
// the step's time goes (neighbor search, pair kernels, PPE assembly, PPE solve, the rest) from
// the stepper's own timings. The same for the dam break (scenes/dam_break_2d.toml) from
// T = t sqrt(2g/L) = 0.5 on, where the moving free surface changes the matrix every step, for
// the multigrid backends and Jacobi. A third benchmark times the PPE solve alone, cold (from
// zero), on the tank's matrix: still water flatters warm starts, dynamic flows sit nearer this.
#include "seep/neighbor_search.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#ifndef SEEP_SOURCE_DIR
#error "SEEP_SOURCE_DIR must name the repository (for the scenes)"
#endif

namespace {

const std::vector<std::string> backends = [] {
  std::vector<std::string> names;
  for (std::string_view name : seep::choice_names<seep::PpeBackend>())
    names.emplace_back(name);
  return names;
}();
const std::vector<std::string> dam_break_backends{"amg_cg", "amg_cg_fresh", "cg_jacobi"};

// The tank's water fills lo..hi of its scene: choose dx for about n water particles, a whole
// number of spacings between its x walls. (A spacing that leaves a fraction of one there
// spoils the lattice at the wall: at 640k particles, dx = 0.000884 m, the corner particle
// crossed the x+ wall in 3 steps under every backend.)
template <int Dim> seep::Scene tank(long n, const std::string& backend) {
  const std::string path =
      std::string(SEEP_SOURCE_DIR) + "/scenes/hydrostatic_" + std::to_string(Dim) + "d.toml";
  const seep::Scene base = seep::load_scene(path);
  double volume = 1.0;
  for (int d = 0; d < Dim; ++d)
    volume *= base.fluid[0].hi[d] - base.fluid[0].lo[d];
  const double width = base.fluid[0].hi[0] - base.fluid[0].lo[0];
  const double dx =
      width / std::round(width / std::pow(volume / static_cast<double>(n), 1.0 / Dim));
  std::ostringstream text;
  text << std::setprecision(17) << dx;
  return seep::load_scene(
      path, {"discretisation.dx=" + text.str(), "ppe.backend=" + backend, "output.interval=0"});
}

// The dam break's column holds about n water particles.
seep::Scene dam_break(long n, const std::string& backend) {
  const std::string path = std::string(SEEP_SOURCE_DIR) + "/scenes/dam_break_2d.toml";
  const seep::Scene base = seep::load_scene(path);
  const double area =
      (base.fluid[0].hi[0] - base.fluid[0].lo[0]) * (base.fluid[0].hi[1] - base.fluid[0].lo[1]);
  const double dx = std::sqrt(area / static_cast<double>(n));
  return seep::load_scene(path, {"discretisation.dx=" + std::to_string(dx),
                                 "ppe.backend=" + backend, "output.interval=0"});
}

// Steps timed with their breakdown; `step` advances the simulation by one step.
template <int Dim, class Step>
void time_steps(benchmark::State& state, seep::Simulation<Dim>& sim, const std::string& backend,
                Step step) {
  const seep::StepTimings before = sim.stepper().timings();
  long iterations = 0, setups = 0;
  for (auto _ : state) {
    const seep::StepReport r = step();
    iterations += r.ppe_iterations;
    setups += r.ppe_setup;
  }
  const seep::StepTimings& after = sim.stepper().timings();
  const double steps = static_cast<double>(state.iterations());
  const auto fluid = static_cast<double>(sim.particles().count(seep::ParticleType::fluid));
  state.SetLabel(backend);
  state.counters["fluid_particles"] = fluid;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(fluid * steps, benchmark::Counter::kIsRate);
  state.counters["ppe_iterations"] = static_cast<double>(iterations) / steps;
  state.counters["ppe_setups_per_step"] = static_cast<double>(setups) / steps;
  state.counters["neighbors_ms"] = 1e3 * (after.neighbors - before.neighbors) / steps;
  state.counters["kernel_pairs_ms"] = 1e3 * (after.kernel_pairs - before.kernel_pairs) / steps;
  state.counters["assembly_ms"] = 1e3 * (after.ppe_assembly - before.ppe_assembly) / steps;
  state.counters["solve_ms"] = 1e3 * (after.ppe_solve - before.ppe_solve) / steps;
  state.counters["update_ms"] = 1e3 * (after.update - before.update) / steps;
}

template <int Dim> void isph_step(benchmark::State& state) {
  const auto& backend = backends[static_cast<std::size_t>(state.range(1))];
  seep::Simulation<Dim> sim(tank<Dim>(state.range(0), backend));
  const double dt = sim.stable_dt();
  for (int k = 0; k < 2; ++k)
    sim.advance(dt); // warm start and caches as in a running simulation
  time_steps(state, sim, backend, [&] { return sim.advance(dt); });
}

void dam_break_step(benchmark::State& state) {
  const std::string backend = dam_break_backends[static_cast<std::size_t>(state.range(1))];
  const seep::Scene scene = dam_break(state.range(0), backend);
  seep::Simulation<2> sim(scene);
  const double L = scene.fluid[0].hi[0] - scene.fluid[0].lo[0];
  const double t_start = 0.5 * std::sqrt(L / (2.0 * std::abs(scene.gravity[1])));
  for (double t = 0.0; t < t_start;) {
    const double dt = sim.stable_dt();
    sim.advance(dt);
    t += dt;
  }
  time_steps(state, sim, backend, [&] { return sim.advance(sim.stable_dt()); });
}

// The step's neighbor search on its own, on the tank's particles after 2 steps, with the
// step's radius and box (periodic along y in 3D); arg 1 = 1 drops the periodicity, to price it.
// The standalone lattice of bench_neighbor_search has no walls and no periodic direction.
template <int Dim> void tank_neighbor_search(benchmark::State& state) {
  seep::Simulation<Dim> sim(tank<Dim>(state.range(0), "cg_jacobi"));
  const double dt = sim.stable_dt();
  for (int k = 0; k < 2; ++k)
    sim.advance(dt);
  seep::PeriodicBox<Dim> box = sim.stepper().box();
  if (state.range(1) == 1) box.periodic = {};
  seep::CellListSearch<Dim> search(sim.stepper().kernel().support(), box);
  const auto& x = sim.particles().position;
  double entries = 0.0;
  for (auto _ : state) {
    const auto list = search.build(x);
    entries = static_cast<double>(list.index.size());
    benchmark::DoNotOptimize(list.index.data());
  }
  state.counters["particles"] = static_cast<double>(x.size());
  state.counters["neighbors_per_particle"] = entries / static_cast<double>(x.size());
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(x.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

template <int Dim> void ppe_solve_cold(benchmark::State& state) {
  const auto& backend = backends[static_cast<std::size_t>(state.range(1))];
  const seep::Scene scene = tank<Dim>(state.range(0), backend);
  seep::Simulation<Dim> sim(scene);
  sim.advance(sim.stable_dt());
  seep::SparseMatrix A = sim.stepper().ppe_matrix(); // a copy: a backend may reorder rows
  // A smooth right-hand side of the matrix's own scale.
  const Eigen::VectorXd b = A * Eigen::VectorXd::LinSpaced(A.rows(), 0.0, 1.0);
  auto solver =
      seep::make_ppe_solver(scene.ppe_backend, scene.ppe_tolerance, scene.ppe_max_iterations);
  long iterations = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    iterations += solver->solve(A, b, x).iterations;
    benchmark::DoNotOptimize(x.data());
  }
  state.SetLabel(backend);
  state.counters["unknowns"] = static_cast<double>(A.rows());
  state.counters["iterations"] =
      static_cast<double>(iterations) / static_cast<double>(state.iterations());
}

void sizes_2d(benchmark::internal::Benchmark* b) {
  for (long n : {10'000L, 40'000L, 160'000L})
    for (long k = 0; k < static_cast<long>(backends.size()); ++k)
      b->Args({n, k});
  // The growth to 640k, with the 2D default only (the direct and Jacobi solves take minutes).
  const auto amg = std::find(backends.begin(), backends.end(), "amg_cg") - backends.begin();
  b->Args({640'000L, static_cast<long>(amg)});
}
void sizes_dam_break(benchmark::internal::Benchmark* b) {
  for (long n : {10'000L, 40'000L})
    for (long k = 0; k < static_cast<long>(dam_break_backends.size()); ++k)
      b->Args({n, k});
}
void sizes_3d(benchmark::internal::Benchmark* b) {
  for (long k = 0; k < static_cast<long>(backends.size()); ++k)
    b->Args({40'000L, k});
}

BENCHMARK(isph_step<2>)->Apply(sizes_2d)->Unit(benchmark::kMillisecond)->UseRealTime();
// At least 2 s of steps: amg_cg sets its hierarchy up once in 10-20 steps of the dam break (25
// ms at 40k), and the default half second held 19 steps with one setup or two, as the round-off
// fell (1.5 ms a step between them).
BENCHMARK(dam_break_step)
    ->Apply(sizes_dam_break)
    ->MinTime(2.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The growth with a moving surface, amg_cg only and one repetition whatever the command line
// asks: its start (the collapse to T = 0.5 at 160k particles) takes almost 4 minutes.
BENCHMARK(dam_break_step)
    ->Args({160'000L, 0})
    ->Repetitions(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// At least 2 s of steps: a 3D AMG setup costs about 125 ms (9 V-cycles), and the default
// half second holds 3-4 steps, one of them with a setup, where the tank sets up once in 10-14.
BENCHMARK(isph_step<3>)
    ->Apply(sizes_3d)
    ->MinTime(2.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(ppe_solve_cold<2>)->Apply(sizes_2d)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(tank_neighbor_search<3>)
    ->Args({40'000L, 0})
    ->Args({40'000L, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

} // namespace

BENCHMARK_MAIN();
