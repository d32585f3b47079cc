// Porous dam break (Liu, Lin, Chang & Sakakiyama 1999, crushed rock): a water column released
// at t = 0 runs into and through a porous block; the free surface eta(x) at t = 0.35, 0.75, 1.15,
// 1.55 and 1.95 s is compared with the measured profiles (validation/README.md).
//
// The run is driven step by step and its last steps before each measured time are split
// equally, so every profile is taken exactly at that time (no interpolation in time). It ends
// at the last measured time up to the scene's time.t_end.
//
// Free surface: the column volume per unit length, eta(x) = sum_i V_i W(x - x_i), W a 1D cubic
// spline of smoothing length 2 dx (support 4 dx), with the particles mirrored at the side walls
// (x = 0 and x = L) so that a flat layer reads flat up to the wall. V_i is the total volume
// (water and grains) that particle i occupies: dx^2 in open water; in the block dx^2/eps with
// pore-velocity advection (a particle carries the open-water mass, so its pore water is dx^2,
// spread over dx^2/eps of rock and pores) and dx^2 with Darcy-velocity advection (a particle is
// a fixed total volume there; docs/method.md, section 10). *Why a column volume, not the top
// particle:* single particles thrown above the surface (the run-up at the block's face and the
// right wall) move a top-particle surface by their height, but a column volume by only their
// own volume; and it needs no bins whose particle count jumps by one as particles cross them.
// It assumes no air below the surface, which holds except in the plunging front at the block.
//
// Records per variant (drag law and form, dx) and measured time: rms_eta_t<t> (RMS of eta -
// measured over the measured x; tolerance 0.015 m at dx = 5 mm for the scene's own law and form,
// the target for the stated choice; recorded for other laws and dx),
// gauge_eta_t<t>:P<k> and reference_eta_t<t>:P<k> (the profiles, x in the message, for the
// report's gauge section), and the change of the water volume since t = 0 (relative). Per drag
// law and time, over the runs that reached that time: the self-convergence of the profiles, the
// RMS difference between successive resolutions (recorded), and with three or more resolutions
// the observed orders of it and of rms_eta (recorded: the RMS against measurements tends to a
// model and measurement floor, not to zero).
//
// --runs DIR writes a run file per variant, DIR/<case>_<law>_<form>_dx<dx>.h5 (HDF5 + XDMF), with
// the particles at t = 0 and at each measured time.
#include "../../verification/common/case_records.hpp"
#include "../../verification/common/convergence.hpp"
#include "../../verification/common/number_text.hpp"
#include "../../verification/common/snapshot_file.hpp"
#include "../../verification/common/stepping.hpp"
#include "seep/porous_media.hpp"
#include "seep/scene.hpp"
#include "seep/scene_schema.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;

// Measured profile at one time: positions and elevations.
struct Profile {
  double t = 0;
  std::vector<double> x, eta;
};

// The measured profiles (columns t_s, x_m, eta_m), without the t = 0 rows (the initial shape).
std::vector<Profile> read_profiles(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw seep::SceneError(path + ": cannot read the measured profiles");
  std::string line;
  std::getline(in, line);
  if (line.rfind("t_s,x_m,eta_m", 0) != 0)
    throw seep::SceneError(path + ": expected the header t_s,x_m,eta_m");
  std::vector<Profile> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream s(line);
    double t, x, eta;
    char c1, c2;
    if (!(s >> t >> c1 >> x >> c2 >> eta) || c1 != ',' || c2 != ',')
      throw seep::SceneError(path + ": cannot read the line '" + line + "'");
    if (t <= 0) continue;
    if (out.empty() || std::abs(out.back().t - t) > 1e-9) out.push_back({t, {}, {}});
    out.back().x.push_back(x);
    out.back().eta.push_back(eta);
  }
  if (out.empty()) throw seep::SceneError(path + ": no profile after t = 0");
  return out;
}

// The profiles up to the scene's time.t_end: a shorter run compares the early profiles only (the
// shipped scene ends at the last measured time).
std::vector<Profile> profiles_until(std::vector<Profile> all, double t_end,
                                    const std::string& scene_path) {
  const double first = all.front().t;
  std::erase_if(all, [&](const Profile& p) { return p.t > t_end * (1 + 1e-12); });
  if (all.empty())
    throw seep::SceneError(scene_path + ": time.t_end = " + number_text(t_end) +
                           " s ends before the first measured profile (t = " + number_text(first) +
                           " s)");
  return all;
}

// 1D cubic spline of smoothing length h (support 2h), unit integral.
double kernel_1d(double r, double h) {
  const double q = std::abs(r) / h;
  const double w = q < 1   ? 1 - 1.5 * q * q + 0.75 * q * q * q
                   : q < 2 ? 0.25 * std::pow(2 - q, 3)
                           : 0;
  return w * 2.0 / (3.0 * h);
}

// The column volume of water particles at the particles' current positions (see the header).
class Surface {
public:
  Surface(const seep::Simulation<2>& sim) : sim_(sim) {
    const auto& s = sim.scene();
    lo_ = s.domain_lo[0], hi_ = s.domain_hi[0];
    h_ = 2.0 * s.dx;
    pore_ = s.mound_advection == seep::MoundAdvection::pore;
  }

  // Total volume (per unit depth) particle i occupies.
  double volume(std::size_t i) const {
    const auto& s = sim_.scene();
    const double eps = porosity(i);
    return pore_ ? s.dx * s.dx / eps : s.dx * s.dx;
  }
  // Water (per unit depth) particle i stands for: dx^2 (pore), eps dx^2 in the block (Darcy).
  double water(std::size_t i) const {
    const auto& s = sim_.scene();
    return pore_ ? s.dx * s.dx : s.dx * s.dx * porosity(i);
  }
  double total_water() const {
    const auto& p = sim_.particles();
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == seep::ParticleType::fluid) sum += water(i);
    return sum;
  }

  double eta(double x) const {
    const auto& p = sim_.particles();
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.type[i] != seep::ParticleType::fluid) continue;
      const double xi = p.position[i][0];
      // The particle and its images in the side walls.
      const double w = kernel_1d(x - xi, h_) + kernel_1d(x - (2 * lo_ - xi), h_) +
                       kernel_1d(x - (2 * hi_ - xi), h_);
      if (w > 0) sum += w * volume(i);
    }
    return sum;
  }

private:
  // The porosity of the region particle i is in (sharp: the lattice it was laid on), 1 outside.
  double porosity(std::size_t i) const {
    const auto& s = sim_.scene();
    const auto& x = sim_.particles().position[i];
    for (const auto& r : s.porous)
      if (seep::region_contains<2>(r.region, x)) return r.porosity;
    return 1.0;
  }

  const seep::Simulation<2>& sim_;
  double lo_ = 0, hi_ = 0, h_ = 0;
  bool pore_ = false;
};

// What one run produced: eta at the measured points per time reached, the water volume change.
struct RunResult {
  seep::RunSummary run;
  std::vector<std::optional<std::vector<double>>> eta; // per measured time; empty if not reached
  std::vector<double> water_change;                    // per time reached
};

// run_file: where the particles at t = 0 and at the measured times go (none: not written).
RunResult run_case(const seep::Scene& scene, const std::vector<Profile>& measured,
                   const std::optional<std::filesystem::path>& run_file) {
  RunResult out;
  out.eta.resize(measured.size());
  const auto start = std::chrono::steady_clock::now();
  seep::Simulation<2> sim(scene);
  std::optional<seep::verification::SnapshotFile<2>> file;
  if (run_file) file.emplace(*run_file, sim);
  const Surface surface(sim);
  const double water0 = surface.total_water();
  auto& run = out.run;
  run.particles = sim.particles().size();
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    run.fluid_particles += sim.particles().type[i] == seep::ParticleType::fluid;
  double t = 0;
  if (file) file->write(0, t);
  seep::verification::timed_run(run, t, start, [&] {
    for (std::size_t k = 0; k < measured.size() && run.status == seep::RunStatus::ok; ++k) {
      const double target = measured[k].t;
      // The last steps before each measured time are split equally, so every profile is taken
      // exactly at that time.
      if (!seep::verification::advance_to(sim, target, t, run, [](double) {})) break;
      std::vector<double> eta;
      for (double x : measured[k].x)
        eta.push_back(surface.eta(x));
      out.eta[k] = std::move(eta);
      out.water_change.push_back(surface.total_water() / water0 - 1.0);
      if (file) file->write(run.steps, t);
    }
  });
  if (file) file->finish(run);
  return out;
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

std::string time_tag(double t) {
  return "t" + number_text(t, 3);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Porous dam break validation case (Liu et al. 1999)"};
  std::string scene_path, reference_path, results = "results", label = "porous_dam_break_2d";
  std::vector<double> dxs;
  std::vector<std::string> drag_laws, overrides;
  double target_dx = 0.005, target_rms = 0.015; // the issue's: RMS <= 1.5 cm at dx = 5 mm
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--reference", reference_path, "Measured profiles (t_s,x_m,eta_m)")->required();
  app.add_option("--dx", dxs, "Particle spacings (>= 3 for observed orders)");
  app.add_option("--drag-law", drag_laws,
                 "Drag laws of the block, each law or law:form (form paper or head_loss; "
                 "default: the scene's law and form)");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  app.add_option("--set", overrides, "Scene overrides key.path=value");
  std::string runs_dir;
  app.add_option("--runs", runs_dir, "Folder for the HDF5 run files (none if empty)");
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, overrides);
    const auto measured = profiles_until(read_profiles(reference_path), base.t_end, scene_path);
    if (base.dim != 2 || base.porous.size() != 1)
      throw seep::SceneError(scene_path + ": the dam break case needs a 2D scene with one block");
    if (dxs.empty()) dxs.push_back(base.dx);
    const seep::PorousRegion& own = base.porous[0];
    if (drag_laws.empty())
      drag_laws.push_back(seep::name_of(own.drag_law) + ":" + seep::name_of(own.drag_form));
    // The reference profiles, once (the report takes the newest per point).
    {
      MetricRecord r;
      r.suite = "validation";
      r.case_name = label;
      r.variant = "measured";
      for (const auto& prof : measured)
        for (std::size_t k = 0; k < prof.x.size(); ++k) {
          r.metric = "reference_eta_" + time_tag(prof.t) + ":P" + std::to_string(k);
          r.value = prof.eta[k];
          r.t_end = prof.t;
          r.message = "x=" + number_text(prof.x[k]) + " unit=m";
          records.add(r);
        }
    }
    for (const auto& entry : drag_laws) {
      // law or law:form; a bare law takes the scene's form. "custom" is the scene's own
      // constants, when it gives them.
      const auto colon = entry.find(':');
      const std::string law = entry.substr(0, colon);
      const std::string form =
          colon == std::string::npos ? seep::name_of(own.drag_form) : entry.substr(colon + 1);
      const auto form_value = seep::choice_from_name<seep::DragForm>(form);
      if (!form_value)
        throw seep::SceneError("--drag-law " + entry + ": form \"" + form +
                               "\" is not \"paper\" or \"head_loss\"");
      const auto law_value = seep::choice_from_name<seep::DragConstants>(law);
      const bool scenes_own =
          law_value == seep::DragConstants::custom && own.drag_law == seep::DragConstants::custom;
      const auto* named = law_value ? seep::find_drag_law(*law_value) : nullptr;
      if (!named && !scenes_own)
        throw seep::SceneError("--drag-law " + entry +
                               ": not a named drag law (\"custom\": the scene's alpha_c, beta_c, "
                               "when its block has drag_law = \"custom\")");
      // The target is the scene's stated choice of law; other laws are run beside it.
      const bool chosen = law_value == own.drag_law && *form_value == own.drag_form;
      const std::string tag =
          "drag=" + law + ",form=" + form + ",advection=" + seep::name_of(base.mound_advection);
      // Per resolution: the profiles, for the orders and the self-convergence.
      std::vector<RunResult> results_of;
      for (double dx : dxs) {
        auto set = overrides;
        set.push_back("discretisation.dx=" + number_text(dx, 17));
        seep::Scene scene = seep::load_scene(scene_path, set);
        // [[porous]] entries take no overrides: the drag law is set on the loaded scene.
        auto& block = scene.porous[0];
        block.drag_form = *form_value;
        if (named) {
          block.drag_law = named->constants;
          block.alpha_c = named->alpha_c;
          block.beta_c = named->beta_c;
        }
        std::optional<std::filesystem::path> run_file;
        if (!runs_dir.empty())
          run_file = std::filesystem::path(runs_dir) /
                     (label + "_" + law + "_" + form + "_dx" + number_text(dx) + ".h5");
        RunResult res = run_case(scene, measured, run_file);

        MetricRecord r;
        r.suite = "validation";
        r.case_name = label;
        r.variant = tag + ",dx=" + number_text(dx);
        r.dim = 2;
        r.dx = dx;
        seep::verification::fill_run_fields(r, res.run);
        const bool judged = chosen && std::abs(dx - target_dx) < 1e-9;
        std::vector<double> rms_t;
        for (std::size_t k = 0; k < measured.size(); ++k) {
          const auto& prof = measured[k];
          // A time the run reached has its figures (status ok); the times after a divergence
          // carry the run's status and no value.
          MetricRecord at = r;
          at.status = res.eta[k] ? "ok" : r.status;
          const double e = res.eta[k] ? rms(*res.eta[k], prof.eta) : 0.0;
          records.add_metric(at, "rms_eta_" + time_tag(prof.t), e,
                             judged ? std::optional<double>(target_rms) : std::nullopt);
          records.add_metric(at, "water_volume_change_rel_" + time_tag(prof.t),
                             res.eta[k] ? res.water_change[k] : 0.0, std::nullopt);
          for (std::size_t p = 0; p < prof.x.size(); ++p) {
            MetricRecord g = at;
            g.message = "x=" + number_text(prof.x[p]) + " unit=m" +
                        (at.status == "ok" ? "" : " " + r.message);
            records.add_metric(g, "gauge_eta_" + time_tag(prof.t) + ":P" + std::to_string(p),
                               res.eta[k] ? (*res.eta[k])[p] : 0.0, std::nullopt);
          }
          if (res.eta[k]) rms_t.push_back(e);
        }
        records.add_metric(r, "particle_steps_per_s",
                           res.run.wall_seconds > 0
                               ? res.run.steps * static_cast<double>(res.run.particles) /
                                     res.run.wall_seconds
                               : 0.0,
                           std::nullopt);
        std::printf(
            "drag %s dx %g: %s, %ld steps to t = %.4g s, %.1f s wall; rms eta [cm]:", entry.c_str(),
            dx, r.status.c_str(), res.run.steps, res.run.time, res.run.wall_seconds);
        for (double e : rms_t)
          std::printf(" %.2f", 100 * e);
        std::printf("%s%s\n", r.message.empty() ? "" : "; ", r.message.c_str());
        std::fflush(stdout);
        results_of.push_back(std::move(res));
      }
      if (dxs.size() < 2) continue;
      // Per time, over the runs that reached it (a later divergence does not void an earlier
      // profile): the difference between successive resolutions (self-convergence) and, with
      // three or more resolutions, the observed orders (recorded) of it and of the RMS against
      // the measurements.
      MetricRecord r;
      r.suite = "validation";
      r.case_name = label;
      r.variant = tag + ",order";
      for (std::size_t k = 0; k < measured.size(); ++k) {
        std::vector<double> reached_dx, errors;
        for (std::size_t j = 0; j < results_of.size(); ++j)
          if (const auto& eta = results_of[j].eta[k]) {
            reached_dx.push_back(dxs[j]);
            errors.push_back(rms(*eta, measured[k].eta));
          }
        if (dxs.size() >= 3)
          records.add(seep::verification::observed_order_record(
              r, "observed_order_rms_eta_" + time_tag(measured[k].t), reached_dx, errors,
              dxs.size(), std::nullopt));
        // Self-convergence: RMS of eta(dx_j) - eta(dx_{j+1}) over the measured points, at the
        // coarser spacing of each pair.
        std::vector<double> pair_dx, diffs;
        for (std::size_t j = 0; j + 1 < results_of.size(); ++j) {
          const auto& a = results_of[j].eta[k];
          const auto& b = results_of[j + 1].eta[k];
          if (!a || !b) continue;
          pair_dx.push_back(dxs[j]);
          diffs.push_back(rms(*a, *b));
          MetricRecord d = r;
          d.variant = tag + ",dx=" + number_text(dxs[j]);
          d.dx = dxs[j];
          d.metric = "self_difference_eta_" + time_tag(measured[k].t);
          d.value = diffs.back();
          d.message = "RMS of eta(dx) - eta(dx=" + number_text(dxs[j + 1]) + ")";
          records.add(d);
        }
        if (dxs.size() >= 3)
          records.add(seep::verification::observed_order_record(
              r, "observed_order_self_difference_eta_" + time_tag(measured[k].t), pair_dx, diffs,
              results_of.size() - 1, std::nullopt));
      }
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "porous_dam_break_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
