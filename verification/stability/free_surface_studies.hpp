// Stability studies with a free surface: the still tank (hydrostatic_2d.toml) and the dry dam
// break (dam_break_2d.toml). Each runs the scene as given (the sweep's overrides applied) and
// measures the figures that the alpha and time-step sweeps are about: drift of the mean
// density (compression the PPE let through), pressure noise at the scene's first probe, and
// what the surface or the walls show.
#pragma once

#include "../common/case_records.hpp"
#include "../common/free_surface.hpp"
#include "probe_noise.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"
#include "stability_rule.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace seep::verification {

/// Mean density of the water particles that are not at the free surface (density >= beta
/// rho0, the solver's own surface test), relative to rho0.
inline double interior_mean_density(const ParticleStore<2>& p, const Scene& s) {
  double sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid && p.density[i] >= s.beta * s.rho) {
      sum += p.density[i];
      ++n;
    }
  return n ? sum / (n * s.rho) : 0.0;
}

inline Scene scene_with_probe(const std::string& path, const std::vector<std::string>& set) {
  Scene s = load_scene(path, set);
  if (s.dim != 2 || s.fluid.empty() || s.probes.empty())
    throw SceneError(path + ": a free-surface stability study needs a 2D scene with a probe");
  return s;
}

/// Still water of depth H in a tank (the hydrostatic case's scene). Tolerances are the
/// hydrostatic case's (docs/method.md, section 9), where the method is exact to round-off
/// against the actual surface: largest speed 1e-3 sqrt(gH), top-row drift 0.1 dx, pressure
/// noise 1e-3 rho g H (the tolerance of the pressure against the actual surface); mean density
/// drift 0.1 dx/H, the compression that would lower the surface by the drift tolerance.
/// Noise window: 0.05 s, a twentieth of the tank's slowest seiche (2 x 1 m / sqrt(gH) = 0.9 s).
inline StudyRun still_tank(const std::string& path, const std::vector<std::string>& set,
                           const StudyParameters&) {
  const Scene scene = scene_with_probe(path, set);
  const double H = scene.fluid[0].hi.at(1) - scene.domain_lo.at(1);
  const double g = std::abs(scene.gravity.at(1));
  Simulation<2> sim(scene);
  const double z0 = top_row_height(sim.particles(), scene.dx);
  const double rho0 = interior_mean_density(sim.particles(), scene);
  const RunSummary run = sim.run();
  StudyRun out = study_run(scene, run);
  const double noise = high_frequency_rms(sim.probe_series(), 0, 0.05);
  const double density = interior_mean_density(sim.particles(), scene);
  out.figures = {
      {"max_speed_rel", run.max_speed / std::sqrt(g * H), 1e-3},
      {"surface_drift_rel", std::abs(top_row_height(sim.particles(), scene.dx) - z0) / scene.dx,
       0.1},
      {"density_drift_rel", std::abs(density - rho0), 0.1 * scene.dx / H},
      {"pressure_noise_rel", noise / (scene.rho * g * H), 1e-3},
  };
  return out;
}

/// Dry dam break: a column L wide and H = 2L high at the left wall. No measured reference is
/// in the project for it, so the judged figures are those with a known bound:
/// mean density drift 1% (the compressibility weakly compressible SPH accepts with c = 10 U,
/// Monaghan 1994: an incompressible scheme that drifts more has lost its point); pressure noise
/// at the probe dx/(2H) of rho g H, the first-order error of the free-surface condition at this
/// dx (docs/method.md, section 3); no water particle more than dx/2 beyond a wall face (inside
/// the first wall layer). Recorded: the largest speed over sqrt(2 g H) (the velocity scale).
/// Noise window: 0.1 sqrt(L/g) (12 ms for L = 0.146 m), a tenth of the collapse's time scale.
inline StudyRun dam_break(const std::string& path, const std::vector<std::string>& set,
                          const StudyParameters&) {
  const Scene scene = scene_with_probe(path, set);
  const double L = scene.fluid[0].hi.at(0) - scene.fluid[0].lo.at(0);
  const double H = scene.fluid[0].hi.at(1) - scene.fluid[0].lo.at(1);
  const double g = std::abs(scene.gravity.at(1));
  Simulation<2> sim(scene);
  const double rho0 = interior_mean_density(sim.particles(), scene);
  const RunSummary run = sim.run();
  StudyRun out = study_run(scene, run);
  const auto& p = sim.particles();
  long inside_walls = 0;
  const double margin = 0.5 * scene.dx;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid)
      inside_walls += p.position[i][0] < scene.domain_lo[0] - margin ||
                      p.position[i][0] > scene.domain_hi[0] + margin ||
                      p.position[i][1] < scene.domain_lo[1] - margin;
  const double noise = high_frequency_rms(sim.probe_series(), 0, 0.1 * std::sqrt(L / g));
  out.figures = {
      {"density_drift_rel", std::abs(interior_mean_density(p, scene) - rho0), 0.01},
      {"pressure_noise_rel", noise / (scene.rho * g * H), scene.dx / (2 * H)},
      {"particles_in_walls", static_cast<double>(inside_walls), 0.0},
      {"max_speed_rel", run.max_speed / std::sqrt(2 * g * H), std::nullopt},
  };
  return out;
}

} // namespace seep::verification
