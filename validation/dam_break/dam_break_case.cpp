// Dam break validation: a water column released at t = 0 at the left wall of a tank, run step by
// step to the scene's time.t_end at each --dx, with what a free-surface solver must show:
//
// Every step: no water particle with its centre in or beyond a wall (past a walled face of the
// domain; particles_in_walls_max, tolerance 0), and the water volume from the particles'
// density, sum_i m_i / rho_i with rho_0 for the free-surface particles and those with one in
// their support (whose summation density is a cut-off support, not an expansion), within 1% of
// the start on the dry bed (water_volume_change_max; recorded for the impact).
//
// Dry bed (--front-reference, columns T,Z: T = t sqrt(2 g / L), Z = front / L, L the column's
// width): the front, the largest x of the water plus dx/2, against each measured series (RMS
// over the measured times before the front reaches the far wall, recorded: the experiments'
// gate release and floor friction slow their front), its self-convergence over the resolutions
// (RMS of Z(dx) - Z(dx/2) at the measured times, observed order), the height by which water
// touching the left wall stands above the water 2-4 dx from it while the column collapses
// (T <= 5; a film clinging to the wall; tolerance 2 dx), and the pressure noise at the scene's
// first probe: the RMS of its high-frequency part (the signal less its moving mean over 0.1
// sqrt(L/g), as in the stability study) against dx/(2H) of rho g H, H the column's height.
//
// Wall impact (--pressure-reference, columns T,P: T = t sqrt(g/H), P over rho g H): the scene's
// first probe is the wall sensor; recorded are the first impact (the first time P exceeds 0.1
// rho g H; tolerance 0.1 in T), the peak within 1 of T after it, the plateau (mean over T = 3.3
// to 5.0, where the measured run-up drains slowly; tolerance 10%), the RMS of the difference over
// the measured series, and the noise (window 0.1 sqrt(H/g); tolerance dx/(2H)) over the plateau's
// T = 3.3-5.0 (judged: there the filter passes the scheme's noise, not the impacts' rise) and over
// the whole series (recorded: pressure_noise_series_rel). Each
// --pressure-simulated series (a published simulation at the same sensor) gets the first
// impact's difference, the plateau's relative difference and the RMS over its times, recorded.
//
// The impact's targets and the noise are judged at --judge-dx only (default: the finest --dx),
// the "at the finest resolution"; at the other spacings they are recorded. The walls,
// the volume and the film are judged at every spacing. --noise-recorded records the noise
// without judging it anywhere (the quick tier: the target is open, docs/surface-stability.md).
//
// --runs DIR writes a run file per spacing, DIR/<case>_dx<dx>.h5 (HDF5 + XDMF), with --snapshots
// instants evenly spread over [0, t_end], each taken at the first step that reaches it (the steps
// are not changed to land on them).
#include "../../verification/common/case_options.hpp"
#include "../../verification/common/case_records.hpp"
#include "../../verification/common/convergence.hpp"
#include "../../verification/common/number_text.hpp"
#include "../../verification/common/snapshot_file.hpp"
#include "../../verification/common/stepping.hpp"
#include "../../verification/stability/probe_noise.hpp"
#include "seep/probes.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;

// A measured series: its name (the file's stem) and its (x, y) pairs.
struct Series {
  std::string name;
  std::vector<double> x, y;
};

// Two comma-separated columns under a header line.
Series read_series(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw seep::SceneError(path + ": cannot read the measured series");
  Series s;
  s.name = std::filesystem::path(path).stem().string();
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double a, b;
    char comma;
    if (!(row >> a >> comma >> b) || comma != ',')
      throw seep::SceneError(path + ": cannot read the line '" + line + "'");
    s.x.push_back(a);
    s.y.push_back(b);
  }
  if (s.x.size() < 2) throw seep::SceneError(path + ": fewer than two measured points");
  return s;
}

// Linear interpolation of (x, y), x increasing; clamped at the ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double f = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

// What one run produced, per step.
struct RunResult {
  seep::RunSummary run;
  std::vector<double> t, front, probe;
  long in_walls_max = 0;
  double volume_change_max = 0.0;
  double film_max = 0.0; // largest film height over dx while the column collapses
};

// run_file: where the snapshots go (none: not written); snapshots: how many instants.
RunResult run_case(const seep::Scene& scene, double L,
                   const std::optional<std::filesystem::path>& run_file, int snapshots) {
  RunResult out;
  const auto start = std::chrono::steady_clock::now();
  seep::Simulation<2> sim(scene);
  std::optional<seep::verification::SnapshotFile<2>> file;
  if (run_file) file.emplace(*run_file, sim);
  int taken = 0;
  auto take_snapshot = [&](double now) {
    const double due = snapshots > 1 ? scene.t_end * taken / (snapshots - 1) : scene.t_end;
    if (file && taken < snapshots && now >= due * (1 - 1e-12)) {
      file->write(out.run.steps, now);
      ++taken;
    }
  };
  const auto& p = sim.particles();
  const double dx = scene.dx, g = std::abs(scene.gravity.at(1));
  const seep::Vec<2> probe(scene.probes.at(0).position[0], scene.probes.at(0).position[1]);
  const auto walls = seep::wall_faces<2>(scene);
  auto volume = [&] {
    const auto& surface = sim.stepper().free_surface();
    const auto& list = sim.stepper().neighbors();
    double v = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.type[i] != seep::ParticleType::fluid) continue;
      bool cut = i >= surface.size() || surface[i];
      for (std::int64_t k = list.begin(i); k < list.end(i) && !cut; ++k)
        cut = surface[list.index[k]] != 0;
      v += p.mass[i] / (cut ? scene.rho : p.density[i]);
    }
    return v;
  };
  auto observe = [&](double t) {
    double front = -1e300, at_wall = -1e300, beside = -1e300;
    long in_walls = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.type[i] != seep::ParticleType::fluid) continue;
      const auto& x = p.position[i];
      front = std::max(front, x[0] + 0.5 * dx);
      const double from_left = x[0] - scene.domain_lo[0];
      if (from_left < dx) at_wall = std::max(at_wall, x[1]);
      if (from_left >= 2 * dx && from_left < 4 * dx) beside = std::max(beside, x[1]);
      in_walls += walls.beyond(x);
    }
    out.in_walls_max = std::max(out.in_walls_max, in_walls);
    if (t * std::sqrt(2 * g / L) <= 5.0 && at_wall > -1e300 && beside > -1e300)
      out.film_max = std::max(out.film_max, (at_wall - beside) / dx);
    out.t.push_back(t);
    out.front.push_back(front);
    const auto s = seep::sample_probe(p, probe, sim.stepper().kernel(), sim.stepper().box(),
                                      scene.rho * g, 0.0);
    out.probe.push_back(s.wet ? s.pressure : 0.0); // dry: no water at the sensor, P = 0
  };
  auto& run = out.run;
  run.particles = p.size();
  run.fluid_particles = p.count(seep::ParticleType::fluid);
  const double volume0 = volume();
  double t = 0;
  observe(t);
  take_snapshot(t);
  seep::verification::timed_run(run, t, start, [&] {
    seep::verification::advance_to(sim, scene.t_end, t, run, [&](double now) {
      // The densities and flags are those of the step's geometry (its start): the volume of
      // the state the step began from.
      out.volume_change_max = std::max(out.volume_change_max, std::abs(volume() / volume0 - 1));
      observe(now);
      take_snapshot(now);
    });
  });
  run.timings = sim.stepper().timings();
  if (file) file->finish(run);
  return out;
}

// RMS of the front Z(T) against a measured series, at its points before Z = z_max.
double front_rms(const RunResult& r, const Series& m, double time_scale, double L, double z_max) {
  std::vector<double> T(r.t.size()), Z(r.t.size());
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    T[k] = r.t[k] * time_scale;
    Z[k] = r.front[k] / L;
  }
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < m.x.size(); ++k) {
    if (m.y[k] >= z_max || m.x[k] > T.back()) continue;
    const double e = interpolate(T, Z, m.x[k]) - m.y[k];
    s += e * e;
    ++n;
  }
  return n ? std::sqrt(s / n) : 0.0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Dam break validation case: front, wall impact, walls, volume, noise"};
  std::string scene_path, pressure_path;
  seep::verification::CaseOptions opt;
  opt.label = "dam_break_2d";
  std::vector<std::string> front_paths;
  std::vector<double> dxs;
  bool noise_recorded = false;
  std::optional<double> judge_dx;
  std::string runs_dir;
  int snapshots = 4;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--dx", dxs, "Particle spacings (>= 3 for observed orders)");
  app.add_option("--front-reference", front_paths, "Measured fronts (T,Z), dry bed");
  app.add_option("--pressure-reference", pressure_path, "Measured wall pressure (T,P)");
  std::vector<std::string> simulated_paths;
  app.add_option("--pressure-simulated", simulated_paths,
                 "Published simulations' pressure at the same sensor (T,P), recorded");
  app.add_flag("--noise-recorded", noise_recorded, "Record the noise without judging it");
  app.add_option("--judge-dx", judge_dx, "Spacing whose impact and noise figures are judged");
  app.add_option("--runs", runs_dir, "Folder for the HDF5 run files (none if empty)");
  app.add_option("--snapshots", snapshots, "Instants in each run file, over [0, t_end]")
      ->check(CLI::PositiveNumber);
  seep::verification::add_case_options(app, opt);
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(opt.results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, opt.overrides);
    if (base.dim != 2 || base.fluid.size() != 1 || base.probes.empty())
      throw seep::SceneError(scene_path + ": the dam break case needs a 2D scene with one "
                                          "water column and a probe");
    std::vector<Series> fronts;
    for (const auto& f : front_paths)
      fronts.push_back(read_series(f));
    std::optional<Series> sensor;
    if (!pressure_path.empty()) sensor = read_series(pressure_path);
    std::vector<Series> simulated;
    for (const auto& f : simulated_paths)
      simulated.push_back(read_series(f));
    if (dxs.empty()) dxs.push_back(base.dx);
    const double judged_dx = judge_dx.value_or(*std::min_element(dxs.begin(), dxs.end()));
    const double L = base.fluid[0].hi.at(0) - base.fluid[0].lo.at(0);
    const double H = base.fluid[0].hi.at(1) - base.fluid[0].lo.at(1);
    const double g = std::abs(base.gravity.at(1));
    const double tank = base.domain_hi[0] - base.domain_lo[0];
    const double rho_g_H = base.rho * g * H;

    std::vector<RunResult> runs;
    for (double dx : dxs) {
      auto set = opt.overrides;
      set.push_back("discretisation.dx=" + number_text(dx, 17));
      const seep::Scene scene = seep::load_scene(scene_path, set);
      std::optional<std::filesystem::path> run_file;
      if (!runs_dir.empty())
        run_file = std::filesystem::path(runs_dir) / (opt.label + "_dx" + number_text(dx) + ".h5");
      RunResult res = run_case(scene, L, run_file, snapshots);
      const bool judged = std::abs(dx - judged_dx) <= 1e-9 * judged_dx;
      auto target = [&](double tol) { return judged ? std::optional<double>(tol) : std::nullopt; };
      MetricRecord r;
      r.suite = "validation";
      r.case_name = opt.label;
      r.variant = "dx=" + number_text(dx);
      r.dim = 2;
      r.dx = dx;
      seep::verification::fill_run_fields(r, res.run);
      records.add_metric(r, "particles_in_walls_max", static_cast<double>(res.in_walls_max), 0.0);
      const bool dry = !fronts.empty();
      // Judged on the dry bed (the 1%); recorded for the impact, whose spray and
      // entrained air the density-based volume cannot tell from expansion.
      records.add_metric(r, "water_volume_change_max", res.volume_change_max,
                         dry ? std::optional<double>(0.01) : std::nullopt);
      const double T_scale = dry ? std::sqrt(2 * g / L) : std::sqrt(g / H);
      const double window = 0.1 * (dry ? std::sqrt(L / g) : std::sqrt(H / g));
      // The impact: judged over the plateau (T = 3.3-5.0), where the flow at the sensor varies
      // slowly, so that what the filter passes is the scheme's; over the whole series it also
      // passes the impacts' physical rise (the measured series itself scores 0.026 there,
      // Marrone et al.'s 0.019, the tolerance at H/80 being 0.0063), recorded beside it.
      const double noise = (dry ? seep::verification::high_frequency_rms(res.t, res.probe, window)
                                : seep::verification::high_frequency_rms(
                                      res.t, res.probe, window, 1, 3.3 / T_scale, 5.0 / T_scale)) /
                           rho_g_H;
      records.add_metric(r, "pressure_noise_rel", noise,
                         noise_recorded ? std::nullopt : target(dx / (2 * H)));
      if (noise_recorded)
        records.last().message += (records.last().message.empty() ? "" : "; ") +
                                  std::string("tolerance dx/(2H) = ") + number_text(dx / (2 * H)) +
                                  ", recorded: open target";
      if (!dry)
        records.add_metric(r, "pressure_noise_series_rel",
                           seep::verification::high_frequency_rms(res.t, res.probe, window) /
                               rho_g_H,
                           std::nullopt);
      if (dry) {
        records.add_metric(r, "wall_film_height_dx", res.film_max, 2.0);
        for (const auto& m : fronts)
          records.add_metric(r, "front_rms_" + m.name, front_rms(res, m, T_scale, L, tank / L),
                             std::nullopt);
      }
      if (sensor) {
        std::vector<double> T(res.t.size()), P(res.t.size());
        for (std::size_t k = 0; k < T.size(); ++k) {
          T[k] = res.t[k] * T_scale;
          P[k] = res.probe[k] / rho_g_H;
        }
        auto first_above = [](const std::vector<double>& x, const std::vector<double>& y) {
          for (std::size_t k = 0; k < y.size(); ++k)
            if (y[k] > 0.1) return std::optional<double>(x[k]);
          return std::optional<double>();
        };
        auto peak_after = [](const std::vector<double>& x, const std::vector<double>& y,
                             double from) {
          double m = 0.0;
          for (std::size_t k = 0; k < y.size(); ++k)
            if (x[k] >= from && x[k] <= from + 1.0) m = std::max(m, y[k]);
          return m;
        };
        auto mean_over = [](const std::vector<double>& x, const std::vector<double>& y, double a,
                            double b) {
          double s = 0;
          int n = 0;
          for (std::size_t k = 0; k < y.size(); ++k)
            if (x[k] >= a && x[k] <= b) s += y[k], ++n;
          return n ? s / n : 0.0;
        };
        const auto measured_impact = first_above(sensor->x, sensor->y);
        const auto impact = first_above(T, P);
        const double plateau_measured = mean_over(sensor->x, sensor->y, 3.3, 5.0);
        MetricRecord imp = r;
        if (!impact && imp.status == "ok") {
          imp.status = "failed";
          imp.message = "the sensor's pressure never exceeds 0.1 rho g H";
        }
        records.add_metric(imp, "impact_time_error",
                           impact && measured_impact ? std::abs(*impact - *measured_impact) : 0.0,
                           target(0.1));
        auto append = [&](const std::string& text) {
          auto& m = records.last().message;
          m += (m.empty() ? "" : "; ") + text;
        };
        append("T_impact " + number_text(impact.value_or(-1)) + " vs " +
               number_text(measured_impact.value_or(-1)));
        const double peak = impact ? peak_after(T, P, *impact) : 0.0;
        const double peak_measured =
            measured_impact ? peak_after(sensor->x, sensor->y, *measured_impact) : 0.0;
        records.add_metric(imp, "peak_pressure_rel_error", peak / peak_measured - 1.0,
                           std::nullopt);
        append("peak " + number_text(peak) + " vs " + number_text(peak_measured));
        const double plateau = mean_over(T, P, 3.3, 5.0);
        records.add_metric(r, "plateau_pressure_rel_error",
                           std::abs(plateau / plateau_measured - 1.0), target(0.1));
        append("plateau " + number_text(plateau) + " vs " + number_text(plateau_measured));
        auto rms_against = [&](const Series& ref) {
          double s = 0;
          for (std::size_t k = 0; k < ref.x.size(); ++k) {
            const double e = interpolate(T, P, ref.x[k]) - ref.y[k];
            s += e * e;
          }
          return std::sqrt(s / ref.x.size());
        };
        records.add_metric(r, "pressure_rms_rel", rms_against(*sensor), std::nullopt);
        // Other models at the same sensor: where the measured plateau lies among them.
        for (const auto& m : simulated) {
          const auto their_impact = first_above(m.x, m.y);
          records.add_metric(r, "impact_time_vs_" + m.name,
                             impact && their_impact ? *impact - *their_impact : 0.0, std::nullopt);
          append("T_impact " + number_text(impact.value_or(-1)) + " vs " +
                 number_text(their_impact.value_or(-1)));
          const double theirs = mean_over(m.x, m.y, 3.3, 5.0);
          records.add_metric(r, "plateau_vs_" + m.name, plateau / theirs - 1.0, std::nullopt);
          append("plateau " + number_text(plateau) + " vs " + number_text(theirs));
          records.add_metric(r, "pressure_rms_vs_" + m.name, rms_against(m), std::nullopt);
        }
      }
      records.add_metric(r, "particle_steps_per_s",
                         res.run.wall_seconds > 0
                             ? res.run.steps * static_cast<double>(res.run.particles) /
                                   res.run.wall_seconds
                             : 0.0,
                         std::nullopt);
      std::printf("dx %g: %s, %ld steps to t = %.4g s, %.1f s wall, in walls %ld, volume %.2e, "
                  "noise %.3g%s%s\n",
                  dx, r.status.c_str(), res.run.steps, res.run.time, res.run.wall_seconds,
                  res.in_walls_max, res.volume_change_max, noise, r.message.empty() ? "" : "; ",
                  r.message.c_str());
      std::fflush(stdout);
      runs.push_back(std::move(res));
    }
    // Self-convergence of the dry front: RMS of Z(dx_j) - Z(dx_j+1) at the first series' times.
    if (!fronts.empty() && runs.size() >= 2) {
      const auto& m = fronts.front();
      const double T_scale = std::sqrt(2 * g / L);
      MetricRecord r;
      r.suite = "validation";
      r.case_name = opt.label;
      r.variant = "order";
      std::vector<double> pair_dx, diffs;
      for (std::size_t j = 0; j + 1 < runs.size(); ++j) {
        if (runs[j].run.status != seep::RunStatus::ok ||
            runs[j + 1].run.status != seep::RunStatus::ok)
          continue;
        auto Z = [&](const RunResult& res, double T) {
          std::vector<double> ts(res.t.size()), z(res.t.size());
          for (std::size_t k = 0; k < ts.size(); ++k) {
            ts[k] = res.t[k] * T_scale;
            z[k] = res.front[k] / L;
          }
          return interpolate(ts, z, T);
        };
        double s = 0;
        int n = 0;
        for (std::size_t k = 0; k < m.x.size(); ++k) {
          if (m.y[k] >= tank / L) continue;
          const double e = Z(runs[j], m.x[k]) - Z(runs[j + 1], m.x[k]);
          s += e * e;
          ++n;
        }
        pair_dx.push_back(dxs[j]);
        diffs.push_back(n ? std::sqrt(s / n) : 0.0);
        MetricRecord d = r;
        d.variant = "dx=" + number_text(dxs[j]);
        d.dx = dxs[j];
        d.metric = "front_self_difference";
        d.value = diffs.back();
        d.message =
            "RMS of Z(dx) - Z(dx=" + number_text(dxs[j + 1]) + ") at the " + m.name + " times";
        records.add(d);
      }
      if (runs.size() >= 3)
        records.add(seep::verification::observed_order_record(
            r, "observed_order_front_self_difference", pair_dx, diffs, runs.size() - 1,
            std::nullopt));
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "dam_break_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
