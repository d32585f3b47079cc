// The quick condition: upward seepage through a soil column, its gradient ramped through
// Terzaghi's critical gradient i_c = (Gs - 1)(1 - eps). Checks the marker pipeline end to end
// (heads on the particles, hydraulic gradient, interpolation to the markers, the piping
// criterion, the onset time) where the answer is exact.
//
// The column (scenes/quick_condition_column_2d.toml): a porous layer of length Lm in a channel
// of length L periodic along z, real gravity g, and a uniform body force g + f(t) upward, so the
// water feels f(t) = f_peak t / T. Continuity makes the Darcy velocity v(t) one number; the
// momentum equation integrated over the period (P periodic) is the column's ODE
//   [(L - Lm) + Cr Lm] dv/dt = f L - eps Lm (a v + b v|v|),
// and with the head of the whole body acceleration, h = (P/rho - f z)/g, the layer's gradient
// is uniform, upward and the same at every marker:
//   i(t) = -dh/dz = (Cr dv/dt + eps (a v + b v|v|)) / g,
// and the open water's, its inertia only, i_w(t) = (dv/dt)/g. So the criteria read, exactly:
// "magnitude" and "upward" i(t); "heave_prism", (h - h_exit)/d with the exit head read a
// distance r (two kernel supports, mound_markers.hpp) above the layer, i(t) + i_w(t) r / d.
// The ODE is solved by RK4 (step 1e-5 s, its error far below the figures'), i(t) from it, and
// the onset t* where i(t*) = i_c. f_peak is set so that the steady i at T is --peak i_c.
//
// Recorded per criterion (markers.criterion; all three read the same run's series through
// piping_criteria.hpp, the scene's deciding its state) and dx:
//  - gradient_rel_error: over the samples with i >= i_c/2, the largest RMS over the interior
//    markers of the criterion's reading against its exact one, relative. Interior: farther than
//    three kernel supports from both faces, beyond the smoothed resistance (one support), the
//    head gradient's and the interpolation's reach (one each). Tolerance 1% (issue 36): the
//    corrected gradient and the Shepard head are exact for a linear head, so what is left is the
//    pressure noise and the start-up.
//  - onset_error_s: |first sample with an interior marker movable - t*|, t* that of the first
//    interior marker's exact reading (all alike but for the prism's depth), within one marker
//    interval (issue 36): a sample reads the state at its own time.
//  - onset_share_interior: the share of interior markers movable at that sample: 1 (all at
//    once, the gradient being uniform). _all: over every marker, recorded (the face layers
//    read lower: the kernel spreads the layer's drop over a support on either side).
//  - state_mismatches: (sample, marker) pairs where the scene's criterion, read again from the
//    series, disagrees with the state the markers recorded: 0.
// With >= 3 resolutions: the observed orders of the gradient errors and of the share left
// unflagged, recorded (the targets are the tolerances above at every dx).
#include "../common/case_options.hpp"
#include "../common/case_records.hpp"
#include "../common/number_text.hpp"
#include "seep/piping_criteria.hpp"
#include "seep/porous_media.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The driven column's exact gradient i(t), from the ODE by RK4 on a fine grid.
class ColumnGradient {
public:
  ColumnGradient(const seep::PorousCoefficients& c, double L, double Lm, double g, double f_peak,
                 double ramp_time, double t_end) {
    const double inertia = (L - Lm) + c.cr * Lm;
    auto force = [&](double t) { return f_peak * t / ramp_time; };
    auto drag = [&](double v) { return c.eps * (c.a * v + c.b * v * std::abs(v)); };
    auto dvdt = [&](double t, double v) { return (force(t) * L - Lm * drag(v)) / inertia; };
    const long n = static_cast<long>(std::ceil(t_end / step_));
    double v = 0.0;
    for (long k = 0; k <= n; ++k) {
      const double t = k * step_;
      gradient_.push_back((c.cr * dvdt(t, v) + drag(v)) / g);
      open_water_.push_back(dvdt(t, v) / g);
      const double k1 = dvdt(t, v), k2 = dvdt(t + step_ / 2, v + step_ / 2 * k1),
                   k3 = dvdt(t + step_ / 2, v + step_ / 2 * k2),
                   k4 = dvdt(t + step_, v + step_ * k3);
      v += step_ / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  /// i(t) + w i_w(t): a criterion's exact reading (w = 0: the layer's gradient).
  double at(double t, double w = 0.0) const {
    const double s = std::clamp(t / step_, 0.0, static_cast<double>(gradient_.size() - 1));
    const auto k = std::min(static_cast<std::size_t>(s), gradient_.size() - 2);
    return reading(k, w) + (s - static_cast<double>(k)) * (reading(k + 1, w) - reading(k, w));
  }
  /// The first time i + w i_w reaches `level` (NaN: never before t_end).
  double first_time_at(double level, double w = 0.0) const {
    for (std::size_t k = 1; k < gradient_.size(); ++k)
      if (reading(k, w) >= level)
        return step_ * (static_cast<double>(k - 1) +
                        (level - reading(k - 1, w)) / (reading(k, w) - reading(k - 1, w)));
    return kNaN;
  }

private:
  double reading(std::size_t k, double w) const { return gradient_[k] + w * open_water_[k]; }
  double step_ = 1e-5;
  std::vector<double> gradient_, open_water_;
};

struct CriterionFigures {
  double gradient_error = 0, gradient_error_all = 0; // largest RMS relative error over samples
  double onset = kNaN, share_interior = kNaN, share_all = kNaN;
  long mismatches = 0;
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Quick condition: upward seepage through a soil column past i_c"};
  std::string scene_path;
  seep::verification::CaseOptions o;
  o.label = "quick_condition_column_2d";
  std::vector<double> dxs;
  double peak = 1.5;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--dx", dxs, "Particle spacings (>= 3 for an observed order)");
  app.add_option("--peak", peak, "Steady gradient at the end of the ramp, over i_c")
      ->check(CLI::Range(1.05, 10.0));
  seep::verification::add_case_options(app, o);
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(o.results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, o.overrides);
    if (base.dim != 2 || base.porous.size() != 1 || !base.markers.spacing ||
        !base.markers.specific_gravity || !base.periodic[1])
      throw seep::SceneError(scene_path + ": the quick-condition case needs a 2D scene periodic "
                                          "along z with one porous layer and a marker lattice");
    if (dxs.empty()) dxs.push_back(base.dx);
    const auto& layer = base.porous[0];
    const double z0 = layer.region.lo[1], z1 = layer.region.hi[1], Lm = z1 - z0;
    const double L = base.domain_hi[1] - base.domain_lo[1];
    const double g = std::abs(base.gravity[1]);
    const auto coef = seep::porous_coefficients(layer.porosity, layer.d50, seep::drag_law_of(layer),
                                                base.nu, base.added_mass_coefficient);
    const double ic = (*base.markers.specific_gravity - 1.0) * (1.0 - layer.porosity);
    const double f_peak = g * peak * ic * Lm / L; // steady: f L = eps Lm (a v + b v|v|) = g i Lm
    const ColumnGradient exact(coef, L, Lm, g, f_peak, base.t_end, base.t_end);
    std::printf("i_c = %.6g, f_peak = %.6g m/s2, onset of the layer's gradient %.6g s\n", ic,
                f_peak, exact.first_time_at(ic));

    const auto criteria = seep::choices_of<seep::PipingCriterion>();
    std::map<seep::PipingCriterion, std::vector<double>> errors, errors_all, shares_all;
    for (double dx : dxs) {
      std::vector<std::string> set{"discretisation.dx=" + number_text(dx),
                                   "markers.spacing=" + number_text(dx)};
      set.insert(set.end(), o.overrides.begin(), o.overrides.end());
      const seep::Scene scene = seep::load_scene(scene_path, set);
      seep::Simulation<2> sim(scene);
      const double T = scene.t_end;
      sim.set_body_force([g, f_peak, T](const seep::Vec<2>&, double t) {
        return seep::Vec<2>(0.0, g + f_peak * t / T);
      });
      const seep::RunSummary run = sim.run();
      const seep::MarkerSeries& m = sim.marker_series();
      const seep::MarkerFields& f = m.interpolation == "shepard" ? m.shepard : m.eq14;
      const std::size_t nm = m.size();
      const double reach = 3 * 2 * scene.h_over_dx * dx; // three kernel supports
      std::vector<std::size_t> interior, lattice;
      for (std::size_t j = 0; j < nm; ++j) {
        if (m.is_gauge[j]) continue;
        lattice.push_back(j);
        const double z = m.positions[2 * j + 1];
        if (z - z0 >= reach && z1 - z >= reach) interior.push_back(j);
      }
      const bool ok = run.status == seep::RunStatus::ok && !interior.empty();

      MetricRecord r;
      r.suite = "verification";
      r.case_name = o.label;
      r.dim = 2;
      r.dx = dx;
      seep::verification::fill_run_fields(r, run);
      if (run.status == seep::RunStatus::ok && interior.empty()) {
        r.status = "failed";
        r.message = "no marker lies three kernel supports inside the layer at this dx";
      }
      const double exit_reach = 2 * 2 * scene.h_over_dx * dx; // two supports past the top
      for (const auto& c : criteria) {
        const auto rule = seep::make_piping_criterion(c.value, m);
        // The weight of the open water's gradient in marker j's exact reading.
        auto weight = [&](std::size_t j) {
          return c.value == seep::PipingCriterion::heave_prism ? exit_reach / m.prism_depth[j]
                                                               : 0.0;
        };
        // Predicted onset: the first interior marker's exact reading at i_c (the shallowest's,
        // for the prism: i_w >= 0 on the ramp).
        double w_max = 0;
        for (std::size_t j : interior)
          w_max = std::max(w_max, weight(j));
        const double t_star = exact.first_time_at(ic, w_max);
        CriterionFigures fig;
        for (std::size_t k = 0; ok && k < m.times.size(); ++k) {
          const double t = m.times[k];
          const std::vector<double> driving = rule->driving_gradient(f, k);
          if (exact.at(t) >= 0.5 * ic) {
            auto rms = [&](const std::vector<std::size_t>& set) {
              double sq = 0;
              for (std::size_t j : set) {
                const double i = exact.at(t, weight(j));
                sq += std::pow((driving[j] - i) / i, 2);
              }
              return std::sqrt(sq / static_cast<double>(set.size()));
            };
            fig.gradient_error = std::max(fig.gradient_error, rms(interior));
            fig.gradient_error_all = std::max(fig.gradient_error_all, rms(lattice));
          }
          if (t < m.judged_from) continue;
          const std::vector<std::int8_t> movable = seep::movable_under(*rule, m, f, k);
          if (c.name == m.criterion)
            for (std::size_t j = 0; j < nm; ++j)
              fig.mismatches += movable[j] != f.movable[k * nm + j];
          auto share = [&](const std::vector<std::size_t>& set) {
            double n = 0;
            for (std::size_t j : set)
              n += movable[j];
            return n / static_cast<double>(set.size());
          };
          if (std::isnan(fig.onset) && share(interior) > 0)
            fig.onset = t, fig.share_interior = share(interior), fig.share_all = share(lattice);
        }
        MetricRecord rc = r;
        rc.variant = "criterion=" + std::string(c.name) + ",dx=" + number_text(dx);
        records.add_metric(rc, "gradient_rel_error", fig.gradient_error, 0.01);
        records.last().message = "interior markers (" + std::to_string(interior.size()) + " of " +
                                 std::to_string(lattice.size()) + "), samples with i >= i_c/2";
        records.add_metric(rc, "gradient_rel_error_all", fig.gradient_error_all, std::nullopt);
        const bool onset_found = ok && !std::isnan(fig.onset);
        records.add_metric(rc, "onset_error_s", std::abs(fig.onset - t_star),
                           scene.markers.interval);
        records.last().message = "onset " + number_text(fig.onset) + " s, predicted " +
                                 number_text(t_star) + " s; the tolerance is one marker interval";
        if (ok && !onset_found) {
          records.last().value.reset();
          records.last().status = "failed";
          records.last().message = "no interior marker became movable";
        }
        MetricRecord share = rc; // judged as >= 1: every interior marker at once
        share.metric = "onset_share_interior";
        share.comparison = ">=";
        share.tolerance = 1.0;
        if (rc.status == "ok" && onset_found) share.value = fig.share_interior;
        records.add(share);
        records.add_metric(rc, "onset_share_all", onset_found ? fig.share_all : 0.0, std::nullopt);
        if (c.name == m.criterion) {
          records.add_metric(rc, "state_mismatches", static_cast<double>(fig.mismatches), 0.0);
          records.last().message = "the markers' recorded state against the criterion read again";
        }
        if (onset_found) {
          errors[c.value].push_back(fig.gradient_error);
          errors_all[c.value].push_back(fig.gradient_error_all);
          shares_all[c.value].push_back(1.0 - fig.share_all);
        }
        std::printf("dx = %g, %s: gradient error %.4g (all %.4g), onset %.4g s (t* %.4g), share "
                    "%.3g (all %.3g)\n",
                    dx, std::string(c.name).c_str(), fig.gradient_error, fig.gradient_error_all,
                    fig.onset, t_star, fig.share_interior, fig.share_all);
      }
      std::printf("dx = %g: %s, %ld steps, %zu particles, %.1f s\n", dx,
                  seep::to_string(run.status), run.steps, run.particles, run.wall_seconds);
      std::fflush(stdout);
    }
    if (dxs.size() >= 3)
      for (const auto& c : criteria) {
        MetricRecord r;
        r.suite = "verification";
        r.case_name = o.label;
        r.variant = "criterion=" + std::string(c.name) + ",order";
        using seep::verification::observed_order_record;
        records.add(observed_order_record(r, "observed_order_gradient_error", dxs, errors[c.value],
                                          dxs.size(), std::nullopt));
        records.add(observed_order_record(r, "observed_order_gradient_error_all", dxs,
                                          errors_all[c.value], dxs.size(), std::nullopt));
        // The share left unflagged at the onset has an order only while it is not zero (the
        // prism flags the face layers too: its exit head lies past their smoothing).
        const auto& left = shares_all[c.value];
        if (std::all_of(left.begin(), left.end(), [](double v) { return v > 0; }))
          records.add(observed_order_record(r, "observed_order_unflagged_share_all", dxs, left,
                                            dxs.size(), std::nullopt));
      }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "quick_condition_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
