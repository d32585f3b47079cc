// Particle disorder: the Taylor-Green vortex (taylor_green_2d.toml, Re = 100) run to the
// scene's t_end with the sweep's shifting and remeshing, from the exact velocity and pressure.
// Without remeshing the vortex's stagnation points strain the lattice into lines
// (docs/method.md, section 11); the study measures what shifting does about that.
#pragma once

#include "../common/case_records.hpp"
#include "../periodic_flow/periodic_flows.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"
#include "stability_rule.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace seep::verification {

/// Judged: the L1 velocity error at t_end within 0.5% (100/nx)^2, the project's Taylor-Green
/// target at nx = 100 (the 0.5%) carried to the run's nx at the operators' second order
/// (8% at nx = 25, 2% at nx = 50). Recorded: the largest speed's error.
inline StudyRun taylor_green_disorder(const std::string& path, const std::vector<std::string>& set,
                                      const StudyParameters&) {
  const Scene scene = load_scene(path, set);
  if (scene.dim != 2 || scene.domain_hi[0] - scene.domain_lo[0] != 1.0)
    throw SceneError(path + ": the disorder study needs the 2D unit periodic box");
  const TaylorGreenVortex flow{1.0, 1.0 / scene.nu, scene.rho};
  Simulation<2> sim(scene);
  auto& p = sim.mutable_particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = flow.velocity(p.position[i], 0.0);
    p.pressure[i] = flow.pressure(p.position[i], 0.0);
  }
  const RunSummary run = sim.run();
  StudyRun out = study_run(scene, run);
  double vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    vmax = std::max(vmax, p.velocity[i].norm());
  const double nx = 1.0 / scene.dx;
  out.figures = {
      {"velocity_l1_rel", velocity_l1_error(p, flow, run.time), 0.005 * std::pow(100.0 / nx, 2)},
      {"max_speed_error", std::abs(vmax / flow.max_speed(run.time) - 1.0), std::nullopt},
  };
  return out;
}

} // namespace seep::verification
