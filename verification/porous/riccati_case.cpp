// Riccati start-up: uniform flow from rest in a porous box periodic in every direction, driven
// by a constant acceleration f (the scene's gravity). The unified equation reduces to
//   Cr dv/dt = f - eps a v - eps b v|v|,
// with the closed form v(t) = v+ (1 - e^(-kt)) / (1 - (v+/v-) e^(-kt)), v+- the roots of
// f - A v - B v^2 (A = eps a, B = eps b), k = B (v+ - v-)/Cr; for b = 0, v = (f/A)(1 - e^(-At/Cr)).
// It checks Cr, a and b and the drag's time integration. Measured: the largest deviation of
// the mean Darcy velocity from v(t) over the whole run, relative to the terminal velocity, at
// each dt; the observed order in dt (drag at the new velocity: backward Euler, order 1).
// Tolerance: 1% over the whole curve (the issue's); order >= 1 - 0.3.
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "../common/riccati.hpp"
#include "seep/porous_media.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace {

using seep::verification::number_text;

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Riccati start-up in a periodic porous box"};
  std::string scene_path, results = "results", label = "riccati_box";
  std::vector<double> dts;
  std::vector<std::string> overrides;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--dt", dts, "Time steps (>= 3 for an observed order)");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  app.add_option("--set", overrides, "Scene overrides key.path=value");
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, overrides);
    if (base.porous.size() != 1)
      throw seep::SceneError(scene_path + ": the Riccati case needs one porous region");
    if (dts.empty()) dts.push_back(base.dt.value_or(1e-3));
    const auto& pr = base.porous[0];
    const auto c = seep::porous_coefficients(pr.porosity, pr.d50, seep::drag_law_of(pr), base.nu,
                                             base.added_mass_coefficient);
    const seep::verification::RiccatiStartup startup(base.gravity[0], c);
    auto exact = [&](double t) { return startup.velocity(t); };
    const double v_terminal = startup.terminal_velocity();

    std::vector<double> errors;
    for (double dt : dts) {
      auto set = overrides;
      set.push_back("time.dt=" + number_text(dt));
      const seep::Scene scene = seep::load_scene(scene_path, set);
      seep::Simulation<2> sim(scene);
      const auto start = std::chrono::steady_clock::now();
      double t = 0, worst = 0;
      long steps = 0;
      std::string status = "ok", message;
      try {
        while (t < scene.t_end * (1 - 1e-12)) {
          sim.advance(dt);
          t += dt;
          ++steps;
          const double err =
              std::abs(seep::verification::mean_water_velocity(sim.particles()) - exact(t)) /
              v_terminal;
          if (!std::isfinite(err)) {
            status = "diverged";
            message = "non-finite velocity at t = " + number_text(t);
            break;
          }
          worst = std::max(worst, err);
        }
      } catch (const seep::PpeError& e) {
        status = "diverged";
        message = e.what();
      }
      seep::MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "drag=" + seep::name_of(scene.drag_treatment) + ",dt=" + number_text(dt);
      r.dim = 2;
      r.dx = scene.dx;
      r.n_particles = static_cast<long>(sim.particles().size());
      r.steps = steps;
      r.dt = dt;
      r.t_end = t;
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r.threads = seep::omp_threads();
      r.status = status;
      r.message = message;
      r.metric = "velocity_max_rel_error";
      if (status == "ok") r.value = worst;
      r.tolerance = 0.01;
      records.add(r);
      if (status == "ok") errors.push_back(worst);
      std::printf("dt = %g: max |v - v_exact| / v_terminal = %.4g over %ld steps (terminal %.6g "
                  "m/s, k dt = %.3g)\n",
                  dt, worst, steps, v_terminal, startup.relaxation_rate() * dt);
    }
    if (dts.size() >= 3) {
      seep::MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "drag=" + seep::name_of(base.drag_treatment) + ",order";
      records.add(seep::verification::observed_order_record(r, "observed_order_dt", dts, errors,
                                                            dts.size(), 0.7));
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "riccati_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
