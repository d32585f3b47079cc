// The Kasama-type breakwater (shared/docs/kasama-type-scene.md): the 25 steady gauge heads in the
// rubble mound against the independent seepage solver (validation/reference), the water levels
// held by the level zones, the time to a steady state, and the piping zone (markers with
// |i| > i_c) beside the reference solver's, and the zone under each piping criterion
// (markers.criterion: the one run's series read under magnitude, upward and heave_prism) beside
// the reference's under the same criterion (recorded, not judged: docs/method.md section 13).
//
// Per scene (one dh) and particle spacing: the run goes to t_end; the steady values are the
// means over the last --window seconds. dh is the sea zone's level minus the head datum (the
// harbour level). The reference is solved on the grids of the reference problem file with the
// sea head set to dh: its finest grid and GCI at each gauge, and its element gradients (one
// grid of spacing --reference-marker-spacing) at each marker for the reference piping zone.
//
// Tolerances (issue: Kasama-type cases): at dx <= 1 cm, the RMS of the gauge-head errors
// <= 2% of dh and none worse than 5% of dh; both levels held within +-2 mm of their targets
// (the window mean at the level gauges 0.3 m from the mound). Coarser runs are recorded, not
// judged, and their RMS errors give the observed order when there are three spacings.
//
// The three models of the scene, side by side (variant key model=): the 2D section
// ("isph_2d"), a thin 3D slab of it periodic across the flume ("slab_3d", a 3D scene of the
// same dh), and the reference grid solver ("reference_grid", each grid's gauge error against
// the Richardson extrapolation of its finest triplet), each with its wall time. When a 2D and a
// 3D scene of one dh run at one dx, the slab's gauge heads must be the section's within 1% of
// dh (the slab models nothing the section does not, so they differ only by the kernel's
// dimension).
#include "../../verification/common/case_records.hpp"
#include "../../verification/common/number_text.hpp"
#include "piping_by_criterion.hpp"
#include "seep/reference/cvfe_solver.hpp"
#include "seep/reference/problem_file.hpp"
#include "seep/reference/triangulation.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

namespace {

namespace ref = seep::reference;
using seep::MetricRecord;
using seep::verification::number_text;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Reference {
  std::map<std::string, double> head, gci_abs;
  double critical_area_fraction = kNaN;
  ref::ConvergenceStudy study;
  ref::SeepageProblem problem;
  ref::TriangleMesh mesh;
  ref::SeepageSolution solution;
  double critical_gradient = kNaN;

  /// grad h of the triangle holding (x, z), or NaN outside the mound.
  Eigen::Vector2d gradient_vector_at(double x, double z) const {
    const ref::Point p(x, z);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      const ref::Point &a = mesh.nodes[tri[0]], &b = mesh.nodes[tri[1]], &c = mesh.nodes[tri[2]];
      const double tol = -1e-12;
      if (ref::orientation(a, b, p) >= tol && ref::orientation(b, c, p) >= tol &&
          ref::orientation(c, a, p) >= tol)
        return solution.element_gradient[t];
    }
    return Eigen::Vector2d::Constant(kNaN);
  }
  /// |grad h| there.
  double gradient_at(double x, double z) const { return gradient_vector_at(x, z).norm(); }
  /// The P1 head at (x, z), or NaN outside the mound.
  double head_at(double x, double z) const {
    const ref::Point p(x, z);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      const ref::Point &a = mesh.nodes[tri[0]], &b = mesh.nodes[tri[1]], &c = mesh.nodes[tri[2]];
      const double tol = -1e-12;
      const double wa = ref::orientation(b, c, p), wb = ref::orientation(c, a, p),
                   wc = ref::orientation(a, b, p);
      if (wa >= tol && wb >= tol && wc >= tol)
        return (wa * solution.head[tri[0]] + wb * solution.head[tri[1]] +
                wc * solution.head[tri[2]]) /
               (wa + wb + wc);
    }
    return kNaN;
  }
};

Reference solve_reference(const std::string& path, double dh, double marker_spacing) {
  ref::ProblemOverrides o;
  o.heads = {{"sea", dh}};
  const ref::ProblemFile file = ref::load_problem_file(path, o);
  const ref::ConvergenceStudy study = ref::run_convergence_study(file.problem, file.study);
  Reference r;
  for (const auto& q : study.quantities) {
    if (q.kind != "head" || q.values.empty()) continue;
    r.head[q.name] = q.values.back();
    if (!q.triplets.empty() && q.triplets.back().gci_fine_abs)
      r.gci_abs[q.name] = *q.triplets.back().gci_fine_abs;
  }
  if (!study.grids.empty() && study.grids.back().gradient.critical_area_fraction)
    r.critical_area_fraction = *study.grids.back().gradient.critical_area_fraction;
  r.critical_gradient = study.critical_gradient.value_or(kNaN);
  r.study = study;
  r.problem = file.problem;
  const double h0 = file.study.spacings.front();
  const auto n = static_cast<int>(std::lround(h0 / marker_spacing));
  r.mesh = ref::subdivide(ref::build_base_mesh(file.problem, h0), std::max(1, n));
  r.solution = ref::solve_seepage(file.problem, r.mesh, file.study.solver);
  return r;
}

// What a run leaves for the case, independent of the dimension it ran in.
struct Outcome {
  seep::RunSummary run;
  seep::MarkerSeries markers;
  seep::LevelSeries levels;
  seep::ProbeSeries probes;
};

template <int Dim> Outcome simulate(const seep::Scene& scene, const seep::RunOptions& options) {
  seep::Simulation<Dim> sim(scene);
  Outcome out;
  out.run = sim.run(options);
  out.markers = sim.marker_series();
  out.levels = sim.level_series();
  out.probes = sim.probe_series();
  return out;
}

// The reference grids as a model: per grid, the RMS and largest gauge-head error against the
// Richardson extrapolation of the finest triplet (the finest grid where there is none), over
// dh, with the grid's solve time and node count: the grid solver's point on the
// accuracy-versus-cost chart beside the SPH models'.
void add_reference_model(seep::verification::CaseRecords& records, const std::string& label,
                         const ref::ConvergenceStudy& study, double dh) {
  for (std::size_t k = 0; k < study.grids.size(); ++k) {
    const ref::GridResult& grid = study.grids[k];
    double sq = 0, worst = 0;
    int n = 0;
    for (const auto& q : study.quantities) {
      if (q.kind != "head" || q.values.size() != study.grids.size()) continue;
      const double exact = !q.triplets.empty() && q.triplets.back().extrapolated
                               ? *q.triplets.back().extrapolated
                               : q.values.back();
      const double e = (q.values[k] - exact) / dh;
      sq += e * e, worst = std::max(worst, std::abs(e));
      ++n;
    }
    MetricRecord r;
    r.suite = "validation";
    r.case_name = label;
    r.variant = "model=reference_grid,dh=" + number_text(dh) + ",dx=" + number_text(grid.spacing);
    r.dim = 2;
    r.dx = grid.spacing;
    r.n_particles = grid.nodes;
    r.wall_s = grid.wall_s;
    r.threads = 1;
    records.add_metric(r, "head_rms_error_over_dh", std::sqrt(sq / std::max(1, n)), std::nullopt);
    records.last().message = "against the Richardson extrapolation of the finest grids";
    records.add_metric(r, "head_max_error_over_dh", worst, std::nullopt);
  }
}

const seep::LevelZone* zone_named(const seep::Scene& s, const std::string& name) {
  for (const auto& z : s.level_zones)
    if (z.name == name) return &z;
  return nullptr;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Kasama-type breakwater validation case"};
  std::vector<std::string> scenes, overrides;
  std::vector<double> dxs;
  std::string results = "results", label = "kasama", reference_path, output_dir;
  double window = 2.0, marker_ref_spacing = 0.0025, judged_dx = 0.01;
  app.add_option("scenes", scenes, "Scene files, one per dh")->required();
  app.add_option("--dx", dxs, "Particle spacings (three for an observed order)");
  app.add_option("--reference", reference_path, "Reference problem file (TOML)")->required();
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  app.add_option("--set", overrides, "Scene overrides key.path=value");
  app.add_option("--window", window, "Seconds at the end of the run that are averaged")
      ->check(CLI::PositiveNumber);
  app.add_option("--judged-dx", judged_dx, "Largest dx whose gauge errors are judged");
  app.add_option("--reference-marker-spacing", marker_ref_spacing,
                 "Grid spacing of the reference solution read at the markers");
  app.add_option("--output", output_dir, "Folder for the run files (none: not written)");
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  std::vector<MetricRecord> marker_records; // the piping map: not printed, not judged
  std::map<double, Reference> references;   // per dh, solved once
  // Window-mean gauge heads per (dh, dx) and dimension, for the slab against the section.
  std::map<std::pair<double, double>, std::map<int, std::map<std::string, double>>> heads_of;
  std::map<std::pair<double, double>, MetricRecord> slab_run_of; // the slab's run fields
  std::map<std::pair<double, double>, std::string> section_variant_of;
  // Window-mean levels at the "sea" and "harbour" level gauges, above the head datum, per (dh,
  // dx) and dimension.
  struct HeldLevels {
    double sea = kNaN, harbour = kNaN;
  };
  std::map<std::pair<double, double>, std::map<int, HeldLevels>> levels_of;
  try {
    for (const std::string& path : scenes) {
      const seep::Scene base = seep::load_scene(path, overrides);
      const seep::LevelZone* sea = zone_named(base, "sea");
      const seep::LevelZone* harbour = zone_named(base, "harbour");
      if (!sea || !harbour || base.gauges.empty())
        throw seep::SceneError(path + ": the Kasama case needs a scene with level zones "
                                      "\"sea\" and \"harbour\" and [[gauges]]");
      // The reference solver models the paper's form of the drag (-grad h = (eps/g)(a v + ...)).
      for (std::size_t r = 0; r < base.porous.size(); ++r)
        if (base.porous[r].drag_form != seep::DragForm::paper)
          throw seep::SceneError(path + ": porous[" + std::to_string(r) + "].drag_form = \"" +
                                 seep::name_of(base.porous[r].drag_form) +
                                 "\": the reference solver takes the paper's form only");
      const double dh = sea->level - base.head_datum;
      if (!references.contains(dh)) {
        references.emplace(dh, solve_reference(reference_path, dh, marker_ref_spacing));
        add_reference_model(records, label, references.at(dh).study, dh);
      }
      const Reference& reference = references.at(dh);
      const std::string model = base.dim == 2 ? "isph_2d" : "slab_3d";
      // A kernel width other than the scene file's is part of the variant (--set
      // discretisation.h_over_dx=...), so such runs do not share the shipped scene's series.
      const double own_h_over_dx = seep::load_scene(path, {}).h_over_dx;
      const std::string kernel_key =
          base.h_over_dx == own_h_over_dx ? "" : ",h_over_dx=" + number_text(base.h_over_dx);
      std::vector<double> spacings = dxs.empty() ? std::vector<double>{base.dx} : dxs;
      std::vector<double> rms_errors;
      for (double dx : spacings) {
        std::vector<std::string> set{"discretisation.dx=" + number_text(dx)};
        set.insert(set.end(), overrides.begin(), overrides.end());
        const seep::Scene scene = seep::load_scene(path, set);
        seep::RunOptions options;
        if (!output_dir.empty())
          options.run_file =
              std::filesystem::path(output_dir) / (scene.name + "_dx" + number_text(dx) + ".h5");
        const Outcome outcome =
            scene.dim == 2 ? simulate<2>(scene, options) : simulate<3>(scene, options);
        const seep::RunSummary& run = outcome.run;

        MetricRecord base_record;
        base_record.suite = "validation";
        base_record.case_name = label;
        base_record.variant =
            "model=" + model + ",dh=" + number_text(dh) + ",dx=" + number_text(dx) + kernel_key;
        base_record.dim = scene.dim;
        base_record.dx = dx;
        seep::verification::fill_run_fields(base_record, run);
        const bool ok = run.status == seep::RunStatus::ok;
        const bool judged = dx <= judged_dx * (1 + 1e-9);

        // Window means at the gauges, both interpolations.
        const seep::MarkerSeries& m = outcome.markers;
        const std::size_t nm = m.size();
        const int D = m.dim; // positions and gradients: D per marker, the last one vertical
        std::map<std::string, double>& heads = heads_of[{dh, dx}][scene.dim];
        if (scene.dim == 3) slab_run_of[{dh, dx}] = base_record;
        if (scene.dim == 2) section_variant_of[{dh, dx}] = base_record.variant;
        std::vector<std::size_t> in_window;
        for (std::size_t k = 0; k < m.times.size(); ++k)
          if (m.times[k] >= run.time - window - 1e-9 && m.times[k] > 0) in_window.push_back(k);
        auto mean_head = [&](const seep::MarkerFields& f, std::size_t j) {
          double s = 0;
          for (std::size_t k : in_window)
            s += f.head[k * nm + j];
          return in_window.empty() ? kNaN : s / static_cast<double>(in_window.size());
        };
        double sq = 0, worst = 0, sq_other = 0, worst_other = 0;
        int gauges = 0;
        const bool shepard = m.interpolation == "shepard";
        // Steady: every gauge's head, averaged over the last 2 s, within 2% of dh (the accuracy
        // asked of it) of its window mean. A 2-s mean, because the heads keep a stationary swing
        // (sloshing, pressure noise: 1-s means +-1.7% of dh at dh = 145 mm to t = 16 s), so a
        // narrower band or a shorter mean is never met. settled: the last time one was not.
        const double settle_mean_s = 2.0, settle_band = 0.02;
        double settled = 0.0;
        double swing = 0.0; // the largest |head - window mean| of any gauge in the window
        std::string swing_at;
        // The gauges' noise: the standard deviation of the change of a gauge's head from one
        // marker sample to the next over sqrt(2) (the noise's own for noise uncorrelated
        // between samples), RMS over the gauges, in the window: how much averaging they need.
        double noise_sq = 0.0;
        int noise_gauges = 0;
        for (std::size_t j = 0; j < nm; ++j) {
          if (!m.is_gauge[j]) continue;
          const std::string& name = m.names[j];
          const auto it = reference.head.find(name);
          if (it == reference.head.end())
            throw std::runtime_error(reference_path + ": the reference has no gauge " + name);
          const double h = mean_head(shepard ? m.shepard : m.eq14, j);
          if (ok) heads[name] = h;
          const double h_other = mean_head(shepard ? m.eq14 : m.shepard, j);
          const double e = (h - it->second) / dh, e_other = (h_other - it->second) / dh;
          sq += e * e, sq_other += e_other * e_other;
          worst = std::max(worst, std::abs(e)),
          worst_other = std::max(worst_other, std::abs(e_other));
          ++gauges;
          const auto& f = shepard ? m.shepard : m.eq14;
          for (std::size_t k = 0, first = 0; k < m.times.size(); ++k) {
            while (m.times[first] <= m.times[k] - settle_mean_s)
              ++first;
            if (m.times[k] < settle_mean_s) continue;
            double sum = 0.0;
            for (std::size_t q = first; q <= k; ++q)
              sum += f.head[q * nm + j];
            if (std::abs(sum / static_cast<double>(k - first + 1) - h) > settle_band * dh)
              settled = std::max(settled, m.times[k]);
          }
          for (std::size_t k : in_window)
            if (const double d = std::abs(f.head[k * nm + j] - h); d > swing)
              swing = d, swing_at = name;
          if (in_window.size() >= 3) {
            double s1 = 0, s2 = 0;
            for (std::size_t q = 1; q < in_window.size(); ++q) {
              const double d = f.head[in_window[q] * nm + j] - f.head[in_window[q - 1] * nm + j];
              s1 += d, s2 += d * d;
            }
            const double count = static_cast<double>(in_window.size() - 1);
            noise_sq += (s2 / count - (s1 / count) * (s1 / count)) / 2.0;
            ++noise_gauges;
          }
          const std::string place = "x=" + number_text(m.positions[D * j]) +
                                    ",z=" + number_text(m.positions[D * j + D - 1]);
          const std::string where = place + " unit=m";
          records.add_metric(base_record, "gauge_head:" + name, h, std::nullopt);
          records.last().message =
              where + " " + (shepard ? "eq14=" : "shepard=") + number_text(h_other);
          MetricRecord r = base_record;
          r.metric = "reference_head:" + name;
          r.value = it->second;
          r.status = "ok";
          r.message = where;
          records.add(r);
          if (const auto g = reference.gci_abs.find(name);
              g != reference.gci_abs.end() && it->second != 0.0) {
            r.metric = "reference_gci:" + name;
            r.value = g->second / std::abs(it->second);
            r.message = place + " unit=1 (relative to the reference head)";
            records.add(r);
          }
        }
        const double rms = std::sqrt(sq / std::max(1, gauges));
        const double rms_other = std::sqrt(sq_other / std::max(1, gauges));
        records.add_metric(base_record, "head_rms_error_over_dh", rms,
                           judged ? std::optional<double>(0.02) : std::nullopt);
        records.add_metric(base_record, "head_max_error_over_dh", worst,
                           judged ? std::optional<double>(0.05) : std::nullopt);
        const std::string other = shepard ? "eq14" : "shepard";
        records.add_metric(base_record, "head_rms_error_over_dh_" + other, rms_other, std::nullopt);
        records.add_metric(base_record, "head_max_error_over_dh_" + other, worst_other,
                           std::nullopt);
        records.add_metric(base_record, "steady_after_s", settled, std::nullopt);
        records.last().message =
            std::string(settled >= run.time - window ? "not steady before the window: " : "") +
            "2-s means of every gauge within 2% of dh of their window means after it";
        // How steady the window itself is: the largest excursion of an averaged head.
        records.add_metric(base_record, "head_window_swing_over_dh", swing / dh, std::nullopt);
        records.last().message = "largest at " + swing_at;
        records.add_metric(base_record, "gauge_head_noise_over_dh",
                           noise_gauges ? std::sqrt(noise_sq / noise_gauges) / dh : kNaN,
                           std::nullopt);
        records.last().message = "sample-to-sample, markers every " +
                                 number_text(scene.markers.interval) + " s, RMS over the gauges";
        if (ok) rms_errors.push_back(rms);

        // Levels held: window means and extremes at the level gauges against the targets.
        const seep::LevelSeries& lv = outcome.levels;
        const seep::ProbeSeries& pr = outcome.probes;
        for (std::size_t g = 0; g < lv.names.size(); ++g) {
          if (lv.names[g].rfind("zone:", 0) == 0) continue;
          const seep::LevelZone* zone = zone_named(scene, lv.names[g]);
          if (!zone) continue;
          double s = 0, extreme = 0;
          int n = 0;
          for (std::size_t k = 0; k < pr.times.size(); ++k)
            if (pr.times[k] >= run.time - window - 1e-9) {
              s += lv.level[g][k];
              extreme = std::max(extreme, std::abs(lv.level[g][k] - zone->level));
              ++n;
            }
          const double mean_error = n ? s / n - zone->level : kNaN;
          if (ok && n && (lv.names[g] == "sea" || lv.names[g] == "harbour")) {
            HeldLevels& held = levels_of[{dh, dx}][scene.dim];
            (lv.names[g] == "sea" ? held.sea : held.harbour) = s / n - scene.head_datum;
          }
          records.add_metric(base_record, "level_error:" + lv.names[g], std::abs(mean_error),
                             std::optional<double>(0.002));
          records.last().message = "signed " + number_text(mean_error) +
                                   " m at x=" + number_text(lv.x[g]) + ", target " +
                                   number_text(zone->level);
          records.add_metric(base_record, "level_extreme_error:" + lv.names[g], extreme,
                             std::nullopt);
        }

        // Piping: the markers movable at the end of the run (scene's interpolation), their
        // area and the earliest onset, beside the reference's at the same markers.
        const auto& f = shepard ? m.shepard : m.eq14;
        double area = 0, ref_area = 0, onset = kNaN, total = 0;
        double peak = 0, peak_ref = kNaN; // the largest |i|max / i_c, and the reference's there
        std::string first, peak_at;
        const std::size_t last = m.times.empty() ? 0 : m.times.size() - 1;
        for (std::size_t j = 0; j < nm; ++j) {
          if (m.is_gauge[j]) continue;
          total += m.area[j];
          const double x = m.positions[D * j], z = m.positions[D * j + D - 1];
          const double i_ref = reference.gradient_at(x, z);
          const bool ref_movable = i_ref > m.critical_gradient[j];
          ref_area += ref_movable ? m.area[j] : 0.0;
          if (!m.times.empty() && f.movable[last * nm + j]) area += m.area[j];
          if (!std::isnan(f.onset[j]) && !(f.onset[j] >= onset))
            onset = f.onset[j], first = m.names[j];
          double i_max = 0;
          for (std::size_t k = 1; k < m.times.size(); ++k) {
            double s2 = 0;
            for (int d = 0; d < D; ++d)
              s2 += f.gradient[(k * nm + j) * D + d] * f.gradient[(k * nm + j) * D + d];
            i_max = std::max(i_max, std::sqrt(s2));
          }
          const std::string where = "x=" + number_text(x) + ",z=" + number_text(z);
          if (i_max / m.critical_gradient[j] > peak)
            peak = i_max / m.critical_gradient[j], peak_at = m.names[j] + " " + where,
            peak_ref = i_ref / m.critical_gradient[j];
          MetricRecord r = base_record;
          r.metric = "piping_onset:" + m.names[j];
          r.value =
              ok && !std::isnan(f.onset[j]) ? std::optional<double>(f.onset[j]) : std::nullopt;
          r.message = where + ",i_max=" + number_text(i_max / m.critical_gradient[j]) +
                      ",area=" + number_text(m.area[j]);
          marker_records.push_back(r);
          r.metric = "reference_piping:" + m.names[j];
          r.value = ref_movable ? 1.0 : 0.0;
          r.status = "ok";
          r.message = where;
          marker_records.push_back(r);
        }
        records.add_metric(base_record, "piping_area_fraction", total > 0 ? area / total : kNaN,
                           std::nullopt);
        records.last().message = "movable area " + number_text(area) + " m2 of " +
                                 number_text(total) + "; reference at the markers " +
                                 number_text(ref_area) + " m2 (fraction " +
                                 number_text(ref_area / total) + "), reference grid fraction " +
                                 number_text(reference.critical_area_fraction);
        // How near the SPH comes to piping, and where: the reference's zone is at the caisson
        // edges, where its gradient is unbounded (reference/README.md).
        records.add_metric(base_record, "piping_peak_gradient_over_ic", ok ? peak : kNaN,
                           std::nullopt);
        records.last().message = "largest averaged |i| / i_c at " + peak_at +
                                 "; the reference's there " + number_text(peak_ref);
        records.add_metric(base_record, "piping_onset_s", onset, std::nullopt);
        records.last().message =
            first.empty() ? "no marker became movable" : "first movable: " + first;
        // No onset is a result, not a failed number (a NaN would be written as status failed).
        if (first.empty()) records.last().value.reset();

        // Which gradient decides piping (markers.criterion, docs/method.md section 13): the same
        // series read under each criterion, beside the reference's gradient under it. The maps
        // go to the marker records with the variant key criterion=.
        seep::validation::ReferenceAtMarkers ref_at;
        for (std::size_t j = 0; j < nm; ++j) {
          const double x = m.positions[D * j], z = m.positions[D * j + D - 1];
          const Eigen::Vector2d gr = reference.gradient_vector_at(x, z);
          for (int d = 0; d < D; ++d)
            ref_at.gradient.push_back(d == 0 ? gr[0] : d == D - 1 ? gr[1] : 0.0);
          ref_at.head.push_back(reference.head_at(x, z));
          const double depth = m.prism_depth.size() == nm ? m.prism_depth[j] : kNaN;
          ref_at.exit_head.push_back(std::isnan(depth) ? kNaN : reference.head_at(x, z + depth));
        }
        for (const auto& c : seep::choices_of<seep::PipingCriterion>()) {
          const std::string crit(c.name);
          const seep::validation::PipingZone zone =
              seep::validation::piping_zone(c.value, m, f, ref_at);
          const double union_area = zone.area + zone.reference_area - zone.both_area;
          records.add_metric(base_record, "piping_area_fraction:" + crit,
                             zone.total_area > 0 ? zone.area / zone.total_area : kNaN,
                             std::nullopt);
          records.last().message = "reference " +
                                   number_text(zone.reference_area / zone.total_area) + ", both " +
                                   number_text(zone.both_area / zone.total_area) +
                                   (crit == m.criterion ? "; the scene's criterion" : "");
          // Not reference_...: a `reference_<quantity>:<name>` record is a gauge's reference
          // value to the report (reports/metric_kinds.py).
          records.add_metric(base_record, "piping_area_fraction_reference:" + crit,
                             zone.total_area > 0 ? zone.reference_area / zone.total_area : kNaN,
                             std::nullopt);
          // Overlap of the two zones: the shared area over the area either flags.
          records.add_metric(base_record, "piping_overlap:" + crit,
                             union_area > 0 ? zone.both_area / union_area : 0.0, std::nullopt);
          if (!(union_area > 0)) {
            records.last().value.reset();
            records.last().message = "neither flags a marker";
          }
          records.add_metric(base_record, "piping_onset_s:" + crit, zone.earliest, std::nullopt);
          records.last().message =
              std::isnan(zone.earliest)
                  ? "no marker became movable"
                  : "first movable: " + m.names[zone.earliest_marker] +
                        " x=" + number_text(m.positions[D * zone.earliest_marker]) +
                        ",z=" + number_text(m.positions[D * zone.earliest_marker + D - 1]);
          if (std::isnan(zone.earliest)) records.last().value.reset();
          if (crit == m.criterion) {
            // The criterion read again must give the state the markers recorded.
            double mismatches = 0;
            for (std::size_t j = 0; j < nm; ++j) {
              const bool both_nan = std::isnan(zone.onset[j]) && std::isnan(f.onset[j]);
              mismatches += !both_nan && !(zone.onset[j] == f.onset[j]);
              mismatches += !m.times.empty() && zone.movable_end[j] != f.movable[last * nm + j];
            }
            records.add_metric(base_record, "piping_state_mismatches", mismatches, 0.0);
          }
          for (std::size_t j = 0; j < nm; ++j) {
            if (m.is_gauge[j]) continue;
            MetricRecord r = base_record;
            r.variant += ",criterion=" + crit;
            const std::string where = "x=" + number_text(m.positions[D * j]) +
                                      ",z=" + number_text(m.positions[D * j + D - 1]);
            r.metric = "piping_onset:" + m.names[j];
            r.value = ok && !std::isnan(zone.onset[j]) ? std::optional<double>(zone.onset[j])
                                                       : std::nullopt;
            r.message = where + ",i_max=" + number_text(zone.peak_ratio[j]) +
                        ",area=" + number_text(m.area[j]);
            marker_records.push_back(r);
            r.metric = "reference_piping:" + m.names[j];
            r.value = zone.reference[j] ? 1.0 : 0.0;
            r.status = "ok";
            // How near the reference comes to i_c there, beside the ISPH's i_max: a state alone
            // cannot tell a marker just below i_c from one far below it.
            r.message = where + ",i_ref=" + number_text(zone.reference_ratio[j]);
            marker_records.push_back(r);
          }
        }
        // The slab against the section, once both have run at this dh and dx.
        if (const auto& by_dim = heads_of[{dh, dx}]; by_dim.contains(2) && by_dim.contains(3)) {
          // Beside the raw difference, each model's heads taken at its own held levels,
          // (h - h_harbour) / (h_sea - h_harbour) from its level gauges: what the third dimension
          // changes in the seepage, without what its zones change in the levels
          // (validation/README.md). Recorded; the judged difference is the raw one.
          const HeldLevels held2 = levels_of[{dh, dx}][2], held3 = levels_of[{dh, dx}][3];
          double worst_diff = 0, worst_held = 0;
          std::string where, where_held;
          for (const auto& [name, h2] : by_dim.at(2))
            if (const auto it = by_dim.at(3).find(name); it != by_dim.at(3).end()) {
              const double diff = std::abs(it->second - h2) / dh;
              if (diff >= worst_diff) worst_diff = diff, where = name;
              const double held_diff =
                  std::abs((it->second - held3.harbour) / (held3.sea - held3.harbour) -
                           (h2 - held2.harbour) / (held2.sea - held2.harbour));
              if (held_diff >= worst_held) worst_held = held_diff, where_held = name;
            }
          MetricRecord r = slab_run_of.at({dh, dx}); // the slab's run fields
          const bool complete = by_dim.at(2).size() == by_dim.at(3).size() && !where.empty();
          records.add_metric(r, "slab_head_max_diff_over_dh", complete ? worst_diff : kNaN, 0.01);
          records.last().message =
              "largest at " + where + "; against " + section_variant_of.at({dh, dx});
          const bool held_known =
              std::isfinite(held2.sea + held2.harbour + held3.sea + held3.harbour);
          records.add_metric(r, "slab_head_max_diff_over_dh_at_held_levels",
                             complete && held_known ? worst_held : kNaN, std::nullopt);
          records.last().message =
              "largest at " + where_held + "; held levels above the datum (m): section sea " +
              number_text(held2.sea) + ", harbour " + number_text(held2.harbour) + "; slab sea " +
              number_text(held3.sea) + ", harbour " + number_text(held3.harbour);
        }
        std::printf("%s dh = %s, dx = %s: %s, %ld steps, %.0f s wall, particles %zu (+%ld -%ld)\n",
                    scene.name.c_str(), number_text(dh).c_str(), number_text(dx).c_str(),
                    to_string(run.status), run.steps, run.wall_seconds, run.particles,
                    run.particles_added, run.particles_removed);
        if (!ok) std::printf("  %s\n", run.message.c_str());
        std::fflush(stdout); // a run takes minutes to an hour: show each as it ends, piped or not
      }
      if (spacings.size() >= 3) {
        MetricRecord r;
        r.suite = "validation";
        r.case_name = label;
        r.variant = "model=" + model + ",dh=" + number_text(dh) + kernel_key + ",order";
        records.add(seep::verification::observed_order_record(r, "observed_order_head_rms_error",
                                                              spacings, rms_errors, spacings.size(),
                                                              std::nullopt));
      }
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "kasama_case: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kasama_case: %s\n", e.what());
    return 1;
  }
  seep::append_metric_records(results, marker_records);
  return records.finish();
}
