// Periodic flows on the unit box with exact Navier-Stokes solutions (periodic_flows.hpp):
// --flow taylor_green, the Taylor-Green vortex (Re = 1/nu, U = 1), or --flow forced_shear_cells,
// a manufactured unsteady flow held exact by a body force (nonlinear and viscous terms both
// exercised). The case sets the exact velocity and pressure at t = 0, runs to t_end and
// measures, at each resolution nx: the L1 velocity error sum_i |u_i - u(x_i)| / sum_i |u(x_i)|,
// the error of the largest speed, max_i |u_i| / max |u| - 1, and the L2 error of the pressure
// (both sides less their means) relative to the exact pressure's L2 norm.
//
// Expectations (with where they come from): L1 error <= --l1-tolerance at nx >= --l1-from-nx
// when given (the Taylor-Green target of the code-verification issue: 0.5% at nx >= 100; the
// issue sets none for the forced flow, whose L1 error is recorded); observed order
// of the L1 error >= 1.5 over the finest three (the kernel operators are second order on the
// lattice that remeshing keeps: expected 2, margin 0.5), judged only where the finest nx is at
// least --order-judged-from-nx (the Taylor-Green error at nx = 25 is small by a cancellation,
// so the order over 25, 50, 100 is recorded and the one over 50, 100, 200 judged;
// docs/method.md, section 11).
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "periodic_flows.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <optional>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;

struct Options {
  std::string scene_path, label;
  std::vector<int> resolutions;
  std::vector<std::string> overrides;
  std::optional<double> l1_tolerance; // none: the L1 error is recorded, not judged
  double l1_from_nx, order_expected, order_margin;
  int order_judged_from_nx; // the order is judged only if the finest nx reaches this
};

template <class Flow>
void run_flow(const Flow& flow, const Options& o, seep::verification::CaseRecords& records) {
  std::vector<double> dxs, l1s;
  std::string variant;
  for (int nx : o.resolutions) {
    auto set = o.overrides;
    set.push_back("discretisation.dx=" + number_text(1.0 / nx));
    const seep::Scene scene = seep::load_scene(o.scene_path, set);
    variant =
        "time=" + seep::name_of(scene.time_scheme) +
        ",remeshing=" + seep::name_of(scene.remeshing) +
        (scene.shifting == seep::ShiftingRule::none ? ""
                                                    : ",shifting=" + seep::name_of(scene.shifting));
    seep::Simulation<2> sim(scene);
    auto& p = sim.mutable_particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.velocity[i] = flow.velocity(p.position[i], 0.0);
      p.pressure[i] = flow.pressure(p.position[i], 0.0);
    }
    if constexpr (requires(seep::Vec<2> x) { flow.body_force(x, 0.0); }) // forced flows only
      sim.set_body_force(
          [&flow](const seep::Vec<2>& x, double t) { return flow.body_force(x, t); });
    const seep::RunSummary run = sim.run();

    double vmax = 0, p_mean = 0, q_mean = 0;
    const auto n = static_cast<double>(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      vmax = std::max(vmax, p.velocity[i].norm());
      p_mean += p.pressure[i] / n;
      q_mean += flow.pressure(p.position[i], run.time) / n;
    }
    double p_err = 0, p_norm = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double q = flow.pressure(p.position[i], run.time) - q_mean;
      p_err += std::pow(p.pressure[i] - p_mean - q, 2);
      p_norm += q * q;
    }
    const double l1 = seep::verification::velocity_l1_error(p, flow, run.time);
    const double speed_error = vmax / flow.max_speed(run.time) - 1.0;
    const double pressure_l2 = std::sqrt(p_err / p_norm);

    MetricRecord r;
    r.suite = "verification";
    r.case_name = o.label;
    r.variant = variant + ",nx=" + std::to_string(nx);
    r.dim = 2;
    r.dx = scene.dx;
    seep::verification::fill_run_fields(r, run);
    records.add_metric(r, "velocity_l1_rel", l1,
                       nx >= o.l1_from_nx ? o.l1_tolerance : std::nullopt);
    records.add_metric(r, "max_speed_error", std::abs(speed_error), std::nullopt);
    records.add_metric(r, "pressure_l2_rel", pressure_l2, std::nullopt);
    records.add_metric(r, "particle_steps_per_s",
                       run.wall_seconds > 0 ? run.fluid_particles * run.steps / run.wall_seconds
                                            : 0.0,
                       std::nullopt);
    if (run.status == seep::RunStatus::ok) {
      dxs.push_back(scene.dx);
      l1s.push_back(l1);
    }
    std::printf("nx = %d: L1 %.4g, max-speed error %+.4g, pressure L2 %.4g, %ld steps, %.1f s\n",
                nx, l1, speed_error, pressure_l2, run.steps, run.wall_seconds);
  }
  if (o.resolutions.size() >= 3) {
    // Fitted over the finest three runs.
    const std::size_t k = dxs.size() >= 3 ? dxs.size() - 3 : 0;
    MetricRecord r;
    r.suite = "verification";
    r.case_name = o.label;
    r.variant = variant + ",order";
    records.add(seep::verification::observed_order_record(
        r, "observed_order_velocity_l1", std::vector<double>(dxs.begin() + k, dxs.end()),
        std::vector<double>(l1s.begin() + k, l1s.end()),
        dxs.size() == o.resolutions.size() ? 3 : o.resolutions.size(),
        o.resolutions.back() >= o.order_judged_from_nx
            ? std::optional<double>(o.order_expected - o.order_margin)
            : std::nullopt));
  }
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Periodic-flow verification case (Taylor-Green vortex, forced shear cells)"};
  Options o{"", "taylor_green_2d", {25, 50, 100}, {}, std::nullopt, 100, 2.0, 0.5, 0};
  std::string results = "results", flow_name = "taylor_green";
  app.add_option("scene", o.scene_path, "Scene file (the unit periodic box)")->required();
  app.add_option("--flow", flow_name, "Exact solution")
      ->check(CLI::IsMember({"taylor_green", "forced_shear_cells"}));
  app.add_option("--resolutions", o.resolutions, "Particles per side nx (>= 3 for an order)");
  app.add_option("--l1-tolerance", o.l1_tolerance, "Largest L1 velocity error at fine nx");
  app.add_option("--l1-from-nx", o.l1_from_nx, "Smallest nx the L1 tolerance applies to");
  app.add_option("--order-judged-from-nx", o.order_judged_from_nx,
                 "Judge the observed order only if the finest nx is at least this (else record)");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", o.label, "Case name in the records");
  app.add_option("--set", o.overrides, "Scene overrides key.path=value");
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  try {
    const seep::Scene base = seep::load_scene(o.scene_path, o.overrides);
    if (base.dim != 2 || base.domain_hi[0] - base.domain_lo[0] != 1.0 ||
        base.domain_hi[1] - base.domain_lo[1] != 1.0)
      throw seep::SceneError(o.scene_path + ": the periodic-flow case needs the 2D unit box");
    if (flow_name == "taylor_green")
      run_flow(seep::verification::TaylorGreenVortex{1.0, 1.0 / base.nu, base.rho}, o, records);
    else
      run_flow(seep::verification::ForcedShearCells{1.0, base.nu, base.rho}, o, records);
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "periodic_flow_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
