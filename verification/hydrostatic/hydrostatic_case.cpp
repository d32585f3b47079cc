// Hydrostatic tank: still water of depth H at rest must keep P = rho g (H - z), stay still
// and keep its surface height, at every resolution; the pressure error converges with dx.
//
// Reference and expected errors (docs/method.md, "Free surface"): with the paper's P = 0 on the
// top particle row, half a spacing below the nominal surface H, the error against rho g (H - z)
// is the fixed offset dx/(2H) (first order); against the hydraulic surface (the top row) the
// profile is linear and the corrected gradient reproduces it to round-off. With
// solver.surface_pressure = "half_spacing" the top row carries rho g dx/2 instead: the
// hydraulic surface is then the nominal one and the offset is gone.
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/free_surface.hpp"
#include "../common/number_text.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

namespace {

using seep::MetricRecord;

struct Figures {
  double pressure_l2_rel = 0;         // against rho g (H - z), relative to rho g H
  double pressure_l2_rel_surface = 0; // against rho g (z_h - z), z_h the hydraulic surface
  double max_speed_rel = 0;           // max over the run of |v| / sqrt(g H)
  double surface_drift_rel = 0;       // |z_s(t_end) - z_s(0)| / dx
};

// Height of the hydraulic surface (P = 0) above the top particle row: 0 with P = 0 on that row,
// dx/2 with the half-spacing surface pressure. The nominal surface H is dx/2 above the row.
double hydraulic_surface_lift(const seep::Scene& s) {
  return s.surface_pressure == seep::SurfacePressureCondition::half_spacing ? 0.5 * s.dx : 0.0;
}

template <int Dim>
Figures measure(seep::Simulation<Dim>& sim, const seep::RunSummary& run, double H) {
  const auto& s = sim.scene();
  const auto& p = sim.particles();
  const double rho_g = s.rho * std::abs(s.gravity[Dim - 1]);
  const double zs = seep::verification::top_row_height(p, s.dx) + hydraulic_surface_lift(s);
  double e2 = 0, e2s = 0;
  long n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != seep::ParticleType::fluid) continue;
    const double z = p.position[i][Dim - 1];
    e2 += std::pow(p.pressure[i] - rho_g * (H - z), 2);
    e2s += std::pow(p.pressure[i] - rho_g * (zs - z), 2);
    ++n;
  }
  Figures f;
  f.pressure_l2_rel = std::sqrt(e2 / n) / (rho_g * H);
  f.pressure_l2_rel_surface = std::sqrt(e2s / n) / (rho_g * H);
  f.max_speed_rel = run.max_speed / std::sqrt(std::abs(s.gravity[Dim - 1]) * H);
  return f;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Hydrostatic tank verification case"};
  std::string scene_path, results = "results", runs_dir, label = "hydrostatic";
  std::vector<int> resolutions{25, 50, 100};
  std::vector<std::string> overrides;
  double order_expected = 1.0, order_margin = 0.2;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--resolutions", resolutions, "H/dx values (>= 3 for an observed order)");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--runs", runs_dir, "Folder for HDF5 run files (none if empty)");
  app.add_option("--case", label, "Case name in the records");
  app.add_option("--set", overrides, "Scene overrides key.path=value");
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  std::vector<double> dxs, errors;
  try {
    const seep::Scene base = seep::load_scene(scene_path, overrides);
    const int dim = base.dim;
    const double H = base.fluid.at(0).hi.at(dim - 1) - base.domain_lo.at(dim - 1);
    for (int res : resolutions) {
      auto with_dx = overrides;
      with_dx.push_back("discretisation.dx=" + seep::verification::number_text(H / res, 17));
      const seep::Scene scene = seep::load_scene(scene_path, with_dx);
      seep::RunOptions opt;
      if (!runs_dir.empty()) {
        std::filesystem::create_directories(runs_dir);
        opt.run_file =
            std::filesystem::path(runs_dir) / (scene.name + "_H" + std::to_string(res) + ".h5");
      }
      Figures f;
      seep::RunSummary run;
      auto go = [&]<int Dim>() {
        seep::Simulation<Dim> sim(scene);
        const double z0 = seep::verification::top_row_height(sim.particles(), scene.dx);
        run = sim.run(opt);
        if (run.status == seep::RunStatus::ok) {
          f = measure(sim, run, H);
          f.surface_drift_rel =
              std::abs(seep::verification::top_row_height(sim.particles(), scene.dx) - z0) /
              scene.dx;
        }
      };
      if (dim == 2)
        go.operator()<2>();
      else
        go.operator()<3>();

      MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "ppe=" + seep::name_of(scene.ppe_backend) +
                  ",alpha=" + std::to_string(scene.alpha).substr(0, 5) +
                  ",surface_p=" + seep::name_of(scene.surface_pressure) +
                  ",H/dx=" + std::to_string(res);
      r.dim = dim;
      r.dx = scene.dx;
      seep::verification::fill_run_fields(r, run);
      // Tolerances: the known offset dx/(2H) (none with the half-spacing surface pressure)
      // plus 0.25% for the discretisation (so the bound of 1% at H/100 is met with
      // room: 0.75%); the profile against the hydraulic surface is linear, reproduced exactly
      // by the corrected gradient: 0.1% allows for the free-surface rows.
      const double offset = (0.5 * scene.dx - hydraulic_surface_lift(scene)) / H;
      records.add_metric(r, "pressure_L2_rel", f.pressure_l2_rel, offset + 0.0025);
      records.add_metric(r, "pressure_L2_rel_surface", f.pressure_l2_rel_surface, 1e-3);
      records.add_metric(r, "max_speed_rel", f.max_speed_rel, 1e-3);
      records.add_metric(r, "surface_drift_rel", f.surface_drift_rel, 0.1);
      records.add_metric(r, "particle_steps_per_s",
                         run.wall_seconds > 0
                             ? run.steps * static_cast<double>(run.particles) / run.wall_seconds
                             : 0.0,
                         std::nullopt);
      if (run.status == seep::RunStatus::ok) {
        dxs.push_back(scene.dx);
        errors.push_back(f.pressure_l2_rel);
      }
    }
    if (resolutions.size() >= 3) {
      MetricRecord r;
      r.suite = "verification";
      r.case_name = label;
      r.variant = "ppe=" + seep::name_of(base.ppe_backend) +
                  ",surface_p=" + seep::name_of(base.surface_pressure) + ",order";
      r.dim = dim;
      // Errors at the solver's tolerance at every resolution are exact (the half-spacing surface
      // pressure: a linear field the corrected gradient reproduces): there is no order to
      // observe, and the record judges the exactness instead.
      const double exact = 100 * base.ppe_tolerance;
      const bool all_exact =
          errors.size() == resolutions.size() &&
          std::all_of(errors.begin(), errors.end(), [&](double e) { return e < exact; });
      if (all_exact) {
        r.metric = "pressure_L2_rel_max";
        r.value = *std::max_element(errors.begin(), errors.end());
        r.tolerance = exact;
        r.comparison = "<=";
        r.message = "exact to 100 x the PPE tolerance at every resolution: no order to observe";
        records.add(r);
      } else {
        records.add(seep::verification::observed_order_record(r, "observed_order_pressure_L2", dxs,
                                                              errors, resolutions.size(),
                                                              order_expected - order_margin));
      }
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "hydrostatic_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
