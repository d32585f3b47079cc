// Driving a simulation step by step to a given time, for cases that measure between steps.
#pragma once

#include "seep/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace seep::verification {

/// Advances `sim` from t to `target` in equal steps no longer than stable_dt(), as run() does
/// before an output time (a sliver of a step would scale the PPE's density source by 1/dt^2),
/// so t ends exactly at `target`. Counts the steps, the dt range and the largest water speed
/// in `run`, and calls after_step(t) after each sound step. Returns false, with run's status and
/// message set, when the state goes bad (check_state) or time.max_steps is reached.
template <int Dim, class AfterStep>
bool advance_to(Simulation<Dim>& sim, double target, double& t, RunSummary& run,
                AfterStep&& after_step) {
  const auto& p = sim.particles();
  while (t < target * (1 - 1e-12)) {
    const double remaining = target - t;
    const double dt = remaining / std::ceil(remaining / sim.stable_dt() * (1.0 - 1e-12));
    sim.advance(dt);
    t = (remaining - dt) <= 1e-12 * target ? target : t + dt;
    ++run.steps;
    run.dt_min = run.steps == 1 ? dt : std::min(run.dt_min, dt);
    run.dt_max = std::max(run.dt_max, dt);
    if (const auto bad = sim.check_state(run.steps, t); !bad.empty()) {
      run.status = RunStatus::diverged;
      run.message = bad;
      return false;
    }
    if (run.steps >= sim.scene().max_steps) {
      run.status = RunStatus::failed;
      run.message = "reached time.max_steps";
      return false;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == ParticleType::fluid)
        run.max_speed = std::max(run.max_speed, p.velocity[i].norm());
    after_step(t);
  }
  return true;
}

/// Runs `steps` (calls of advance_to), a failed pressure solve reported as divergence, then sets
/// run.time = t and run.wall_seconds since `start`.
template <class Steps>
void timed_run(RunSummary& run, const double& t, std::chrono::steady_clock::time_point start,
               Steps&& steps) {
  try {
    steps();
  } catch (const PpeError& e) {
    run.status = RunStatus::diverged;
    run.message = e.what();
  }
  run.time = t;
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace seep::verification
