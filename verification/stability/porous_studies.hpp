// Stability studies in porous media: the drag's stiffness (a uniform porous box, Riccati
// start-up) and the porosity jump at a mound's surface (still water over a porous block).
#pragma once

#include "../common/case_records.hpp"
#include "../common/riccati.hpp"
#include "probe_noise.hpp"
#include "seep/porous_media.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"
#include "stability_rule.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace seep::verification {

/// Drag stiffness: uniform flow from rest in a periodic porous box (riccati_box_2d.toml) at the
/// scene's fixed dt, with Darcy drag only (beta_c = 0) and D50 chosen so that a dt is the
/// study parameter `a_dt`: a = alpha_c nu (1 - eps)^2 / (eps^3 D50^2). The drag's own rate is
/// (eps/Cr) a, so the explicit drag's amplification 1 - dt (eps/Cr) a leaves the unit circle
/// at a dt = 2 Cr/eps (6.3 at eps = 0.45). Runs 10 relaxation times Cr/(eps a), at least 100
/// steps. Judged: the terminal (steady) Darcy velocity within 1% of f/(eps a) (the Riccati
/// case's tolerance; steady seepage is what the implicit drag is for). Recorded: the largest
/// deviation from the closed-form start-up over the run, which a step longer than the
/// relaxation time cannot resolve whatever the scheme.
inline StudyRun drag_stiffness(const std::string& path, const std::vector<std::string>& set,
                               const StudyParameters& params) {
  Scene scene = load_scene(path, set);
  if (scene.dim != 2 || scene.porous.size() != 1 || !scene.dt)
    throw SceneError(path + ": the drag study needs a 2D scene, one porous region, a fixed dt");
  const auto a_dt = params.find("a_dt");
  if (a_dt == params.end()) throw SceneError("the drag study needs the parameter a_dt");
  const double dt = *scene.dt;
  auto& region = scene.porous[0];
  const double eps = region.porosity, a = a_dt->second / dt;
  region.beta_c = 0.0;
  // a ~ 1/D50^2 in every drag form: D50 from the coefficient at D50 = 1 m.
  region.d50 = std::sqrt(
      porous_coefficients(eps, 1.0, drag_law_of(region), scene.nu, scene.added_mass_coefficient).a /
      a);
  const auto c = porous_coefficients(eps, region.d50, drag_law_of(region), scene.nu,
                                     scene.added_mass_coefficient);
  const RiccatiStartup exact(scene.gravity.at(0), c);
  const double v_terminal = exact.terminal_velocity();
  const long steps_wanted =
      std::max(100L, std::lround(std::ceil(10.0 / (exact.relaxation_rate() * dt))));

  Simulation<2> sim(scene);
  const auto start = std::chrono::steady_clock::now();
  RunSummary run;
  run.particles = sim.particles().size();
  double worst = 0, v_mean = 0;
  try {
    while (run.steps < steps_wanted) {
      sim.advance(dt);
      ++run.steps;
      run.time += dt;
      if (const auto bad = sim.check_state(run.steps, run.time); !bad.empty()) {
        run.status = RunStatus::diverged;
        run.message = bad;
        break;
      }
      v_mean = mean_water_velocity(sim.particles());
      worst = std::max(worst, std::abs(v_mean - exact.velocity(run.time)) / v_terminal);
    }
  } catch (const PpeError& e) {
    run.status = RunStatus::diverged;
    run.message = e.what();
  }
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  StudyRun out = study_run(scene, run);
  out.figures = {
      {"terminal_velocity_rel_error", std::abs(v_mean - v_terminal) / v_terminal, 0.01},
      {"startup_max_rel_error", worst, std::nullopt},
      {"drag_rate_dt", dt * c.eps / c.cr * c.a, std::nullopt},
  };
  return out;
}

/// Porosity jump: still water over and through a porous block (porous_hydrostatic_2d.toml),
/// whose exact answer is the open-water one (no flow, P = rho g (H - z)). A probe is added at
/// the middle of the block's top face, the jump. Tolerances are the porous hydrostatic case's:
/// largest (Darcy) speed 1e-3 sqrt(gH), and pressure noise at the face 1e-3 rho g H (the
/// still tank's bound against the actual surface; the split of the hydrostatic part makes the
/// still block exact to round-off, docs/method.md section 5). Noise window as the still tank's.
inline StudyRun porosity_jump(const std::string& path, const std::vector<std::string>& set,
                              const StudyParameters&) {
  Scene scene = load_scene(path, set);
  if (scene.dim != 2 || scene.porous.size() != 1 || scene.fluid.empty())
    throw SceneError(path + ": the porosity-jump study needs a 2D scene with one porous block");
  const auto& block = scene.porous[0].region;
  scene.probes.push_back({"block_top", {0.5 * (block.lo.at(0) + block.hi.at(0)), block.hi.at(1)}});
  const double H = scene.fluid[0].hi.at(1) - scene.domain_lo.at(1);
  const double g = std::abs(scene.gravity.at(1));
  Simulation<2> sim(scene);
  const RunSummary run = sim.run();
  StudyRun out = study_run(scene, run);
  const double noise =
      high_frequency_rms(sim.probe_series(), sim.probe_series().names.size() - 1, 0.05);
  out.figures = {
      {"max_speed_rel", run.max_speed / std::sqrt(g * H), 1e-3},
      {"pressure_noise_rel", noise / (scene.rho * g * H), 1e-3},
  };
  return out;
}

} // namespace seep::verification
