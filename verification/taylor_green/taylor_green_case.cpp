// Taylor-Green vortex, 2D periodic, Re = U L / nu: the exact solution of the Navier-Stokes
// equations u = -U cos(2 pi x) sin(2 pi y) F(t), v = U sin(2 pi x) cos(2 pi y) F(t),
// p = -(rho U^2 / 4) (cos 4 pi x + cos 4 pi y) F(t)^2, F(t) = exp(-8 pi^2 t / Re), on [0, 1]^2.
// Measured at t_end: the L1 velocity error sum_i |u_i - u(x_i)| / sum_i |u(x_i)| and the error
// of the decay of the largest speed, max_i |u_i| / (U F) - 1, at each resolution nx.
//
// Expectations (the targets, with where they come from): L1 error <= 0.5% at nx >= 100;
// observed order of the L1 error >= 1.5 over the finest three (the kernel operators are second
// order on the near-regular lattice that shifting keeps: expected 2, margin 0.5).
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;
constexpr double pi = std::numbers::pi;

struct Vortex {
  double U, Re, rho;
  double decay(double t) const { return std::exp(-8.0 * pi * pi * t / Re); }
  seep::Vec<2> velocity(const seep::Vec<2>& x, double t) const {
    const double f = U * decay(t);
    return {-f * std::cos(2 * pi * x[0]) * std::sin(2 * pi * x[1]),
            f * std::sin(2 * pi * x[0]) * std::cos(2 * pi * x[1])};
  }
  double pressure(const seep::Vec<2>& x, double t) const {
    const double f = decay(t);
    return -0.25 * rho * U * U * (std::cos(4 * pi * x[0]) + std::cos(4 * pi * x[1])) * f * f;
  }
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Taylor-Green vortex verification case"};
  std::string scene_path, results = "results", label = "taylor_green_2d";
  std::vector<int> resolutions{25, 50, 100};
  std::vector<std::string> overrides;
  double l1_tolerance = 0.005, l1_from_nx = 100, order_expected = 2.0, order_margin = 0.5;
  app.add_option("scene", scene_path, "Scene file (the unit periodic box)")->required();
  app.add_option("--resolutions", resolutions, "Particles per side nx (>= 3 for an order)");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  app.add_option("--set", overrides, "Scene overrides key.path=value");
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, overrides);
    if (base.dim != 2 || base.domain_hi[0] - base.domain_lo[0] != 1.0 ||
        base.domain_hi[1] - base.domain_lo[1] != 1.0)
      throw seep::SceneError(scene_path + ": the Taylor-Green case needs the 2D unit box");
    const Vortex vortex{1.0, 1.0 / base.nu, base.rho}; // U = 1, L = 1: Re = 1 / nu
    std::vector<double> dxs, l1s;
    for (int nx : resolutions) {
      auto set = overrides;
      set.push_back("discretisation.dx=" + number_text(1.0 / nx));
      const seep::Scene scene = seep::load_scene(scene_path, set);
      seep::Simulation<2> sim(scene);
      auto& p = sim.mutable_particles();
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.velocity[i] = vortex.velocity(p.position[i], 0.0);
        p.pressure[i] = vortex.pressure(p.position[i], 0.0);
      }
      const seep::RunSummary run = sim.run();

      double err = 0, norm = 0, vmax = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto exact = vortex.velocity(p.position[i], run.time);
        err += (p.velocity[i] - exact).norm();
        norm += exact.norm();
        vmax = std::max(vmax, p.velocity[i].norm());
      }
      const double l1 = err / norm;
      const double decay_error = vmax / (vortex.U * vortex.decay(run.time)) - 1.0;

      MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "shifting=" + scene.shifting + ",nx=" + std::to_string(nx);
      r.dim = 2;
      r.dx = scene.dx;
      seep::verification::fill_run_fields(r, run);
      records.add_metric(r, "velocity_l1_rel", l1,
                         nx >= l1_from_nx ? std::optional(l1_tolerance) : std::nullopt);
      records.add_metric(r, "max_speed_decay_error", std::abs(decay_error), std::nullopt);
      records.add_metric(r, "particle_steps_per_s",
                         run.wall_seconds > 0 ? run.fluid_particles * run.steps / run.wall_seconds
                                              : 0.0,
                         std::nullopt);
      if (run.status == seep::RunStatus::ok) {
        dxs.push_back(scene.dx);
        l1s.push_back(l1);
      }
      std::printf("nx = %d: L1 %.4g, max-speed decay error %+.4g, %ld steps, %.1f s\n", nx, l1,
                  decay_error, run.steps, run.wall_seconds);
    }
    if (resolutions.size() >= 3) {
      // Fitted over the finest three runs.
      const std::size_t k = dxs.size() >= 3 ? dxs.size() - 3 : 0;
      MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "shifting=" + base.shifting + ",order";
      records.add(seep::verification::observed_order_record(
          r, "observed_order_velocity_l1", std::vector<double>(dxs.begin() + k, dxs.end()),
          std::vector<double>(l1s.begin() + k, l1s.end()),
          dxs.size() == resolutions.size() ? 3 : resolutions.size(),
          order_expected - order_margin));
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "taylor_green_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
