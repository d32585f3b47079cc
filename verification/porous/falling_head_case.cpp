// Falling-head permeameter: seepage with a moving free surface. A soil column (porous box, top
// z_t) in a channel periodic across, water above it to H0; its base z_b drains freely (P = 0: the
// top face of the scene's outlet, whose buffer the soil continues through). The standpipe's level
// H(t) (the scene's first level gauge) falls as the column drains; Ls = z_t - z_b.
//
// Exact (scenes/falling_head_*_2d.toml): the Darcy velocity v (downward) is one number in the
// standpipe and the soil (continuity, one width), and dH/dt = -v. Momentum integrated from the
// surface (P = 0) through the still-water column of height D = H - z_t and the soil to its base
// (P = 0):
//   (D + Cr Ls) dv/dt = g (H - z_b) - eps Ls (a v + b v|v|),
// solved by RK4 at 1e-5 s from rest (the exact level). Its quasi-steady limit with b = 0 is the
// closed form of the Darcy scene, v = K (H - z_b)/Ls with K = g/(eps a):
//   H(t) = z_b + (H0 - z_b) exp(-K t / Ls),
// an exponential approach to the drained level z_b; the inertia makes the ODE's level lag it by
// the column's relaxation time, (D + Cr Ls)/(eps a Ls), 0.034-0.050 s here (recorded:
// closed_form_rms_over_h0, the two against each other).
//
// Recorded per dx, over the level gauge's samples to t_end (the level 10 cm above the soil, past
// a kernel's reach of its top): level_rms_error_over_h0, the RMS of H_sph - H_exact over h0 =
// H0 - z_b, the head that drives the drainage; tolerance 1% (issue 36). level_max_error_over_h0
// recorded. With >= 3 spacings, the observed order of the RMS error, judged >= 0.7.
#include "../common/case_options.hpp"
#include "../common/case_records.hpp"
#include "../common/number_text.hpp"
#include "seep/porous_media.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;

/// The column's level H(t) by RK4 on a fine grid, and the closed form's (Darcy, quasi-steady).
class DrainingColumn {
public:
  DrainingColumn(const seep::PorousCoefficients& c, double g, double z_b, double z_t, double H0,
                 double t_end)
      : c_(c), g_(g), z_b_(z_b), ls_(z_t - z_b), h0_(H0) {
    auto rate = [&](double H, double v, double& dH, double& dv) {
      const double D = H - z_t;
      dH = -v;
      dv = (g * (H - z_b) - c.eps * ls_ * (c.a * v + c.b * v * std::abs(v))) / (D + c.cr * ls_);
    };
    double H = H0, v = 0.0;
    const long n = static_cast<long>(std::ceil(t_end / step_)) + 1;
    for (long k = 0; k <= n; ++k) {
      level_.push_back(H);
      double h1, v1, h2, v2, h3, v3, h4, v4;
      rate(H, v, h1, v1);
      rate(H + step_ / 2 * h1, v + step_ / 2 * v1, h2, v2);
      rate(H + step_ / 2 * h2, v + step_ / 2 * v2, h3, v3);
      rate(H + step_ * h3, v + step_ * v3, h4, v4);
      H += step_ / 6 * (h1 + 2 * h2 + 2 * h3 + h4);
      v += step_ / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    }
  }
  double level(double t) const {
    const double s = std::clamp(t / step_, 0.0, static_cast<double>(level_.size() - 1));
    const auto k = std::min(static_cast<std::size_t>(s), level_.size() - 2);
    return level_[k] + (s - static_cast<double>(k)) * (level_[k + 1] - level_[k]);
  }
  /// The closed form (b = 0, no inertia): z_b + (H0 - z_b) exp(-K t / Ls).
  double closed_form(double t) const {
    const double K = g_ / (c_.eps * c_.a);
    return z_b_ + (h0_ - z_b_) * std::exp(-K * t / ls_);
  }

private:
  seep::PorousCoefficients c_;
  double g_, z_b_, ls_, h0_;
  double step_ = 1e-5;
  std::vector<double> level_;
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Falling-head permeameter: a draining soil column's level against its ODE"};
  std::string scene_path;
  seep::verification::CaseOptions o;
  o.label = "falling_head_2d";
  std::vector<double> dxs;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--dx", dxs, "Particle spacings (>= 3 for an observed order)");
  seep::verification::add_case_options(app, o);
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(o.results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, o.overrides);
    if (base.dim != 2 || base.porous.size() != 1 || base.fluid.size() != 1 ||
        base.level_gauges.empty() || base.outlets.size() != 1)
      throw seep::SceneError(scene_path + ": the falling-head case needs a 2D scene with one "
                                          "porous column, one water region, a level gauge and "
                                          "an outlet at the column's base");
    if (dxs.empty()) dxs.push_back(base.dx);
    const auto& soil = base.porous[0];
    const double z_b = base.outlets[0].hi[1], z_t = soil.region.hi[1];
    const double H0 = base.fluid[0].hi[1];
    const double h0 = H0 - z_b;
    const double g = std::abs(base.gravity[1]);
    const auto coef = seep::porous_coefficients(soil.porosity, soil.d50, seep::drag_law_of(soil),
                                                base.nu, base.added_mass_coefficient);
    const DrainingColumn exact(coef, g, z_b, z_t, H0, base.t_end);
    const std::string gauge = base.level_gauges[0].name;

    std::vector<double> rms_errors;
    for (double dx : dxs) {
      std::vector<std::string> set{"discretisation.dx=" + number_text(dx)};
      set.insert(set.end(), o.overrides.begin(), o.overrides.end());
      const seep::Scene scene = seep::load_scene(scene_path, set);
      seep::Simulation<2> sim(scene);
      const seep::RunSummary run = sim.run();
      const seep::LevelSeries& lv = sim.level_series();
      const std::vector<double>& times = sim.probe_series().times;
      const auto found = std::find(lv.names.begin(), lv.names.end(), gauge);
      if (found == lv.names.end())
        throw seep::SceneError(scene_path + ": no level series of gauge " + gauge);
      const auto at = static_cast<std::size_t>(found - lv.names.begin());
      double sq = 0, worst = 0, sq_closed = 0;
      long n = 0;
      for (std::size_t k = 0; k < times.size(); ++k) {
        const double e = lv.level[at][k] - exact.level(times[k]);
        sq += e * e, worst = std::max(worst, std::abs(e));
        sq_closed += std::pow(exact.closed_form(times[k]) - exact.level(times[k]), 2);
        ++n;
      }
      MetricRecord r;
      r.suite = "verification";
      r.case_name = o.label;
      r.variant =
          "drag=" + std::string(coef.b > 0 ? "forchheimer" : "darcy") + ",dx=" + number_text(dx);
      r.dim = 2;
      r.dx = dx;
      seep::verification::fill_run_fields(r, run);
      if (run.status == seep::RunStatus::ok && n == 0) r.status = "failed", r.message = "no level";
      const double rms = n ? std::sqrt(sq / n) / h0 : 0.0;
      records.add_metric(r, "level_rms_error_over_h0", rms, 0.01);
      records.last().message = "h0 = H0 - z_b = " + number_text(h0) + " m, " + std::to_string(n) +
                               " samples to t = " + number_text(run.time) +
                               " s; level at the end " + number_text(lv.level[at].back()) +
                               " m, exact " + number_text(exact.level(run.time));
      records.add_metric(r, "level_max_error_over_h0", worst / h0, std::nullopt);
      if (coef.b == 0) {
        records.add_metric(r, "closed_form_rms_over_h0", n ? std::sqrt(sq_closed / n) / h0 : 0.0,
                           std::nullopt);
        records.last().message = "the closed form (no inertia) against the ODE";
      }
      if (r.status == "ok") rms_errors.push_back(rms);
      std::printf("dx = %g: %s, level RMS error %.4g of h0 (largest %.4g), %ld steps, %zu "
                  "particles (-%ld), %.1f s\n",
                  dx, seep::to_string(run.status), rms, worst / h0, run.steps, run.particles,
                  run.particles_removed, run.wall_seconds);
      std::fflush(stdout);
    }
    if (dxs.size() >= 3) {
      MetricRecord r;
      r.suite = "verification";
      r.case_name = o.label;
      r.variant = "drag=" + std::string(coef.b > 0 ? "forchheimer" : "darcy") + ",order";
      // Judged from the extrapolated outlet on: first order expected (1.18 Darcy, 1.40
      // Forchheimer measured; docs/method.md section 10), 0.7 the riccati case's margin.
      records.add(seep::verification::observed_order_record(r, "observed_order_level_rms_error",
                                                            dxs, rms_errors, dxs.size(), 0.7));
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "falling_head_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
