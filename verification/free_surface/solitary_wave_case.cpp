// Solitary wave on a flat bed: a wave of amplitude a on still water of depth H, run over a
// given number of depths, against its speed c = sqrt(g (H + a)) and its constant amplitude, at
// each resolution H / N.
//
// Start (--order 3, the default): Grimshaw's (1971) third-order wave, as Fenton (1972) writes
// it, in eps = a / H with s = sech(alpha (x - x0)), q = tanh(alpha (x - x0)), Y = y / H (y up
// from the bed), alpha H = sqrt(3 eps / 4) (1 - 5/8 eps + 71/128 eps^2):
//   eta / H = eps s^2 - 3/4 eps^2 s^2 q^2 + eps^3 (5/8 s^2 q^2 - 101/80 s^4 q^2),
//   u / sqrt(g H) = eps s^2 + eps^2 (1/4 s^2 - s^4 + Y^2 (-3/2 s^2 + 9/4 s^4))
//       + eps^3 (-19/40 s^2 - 1/5 s^4 + 6/5 s^6 + Y^2 (3/2 s^2 + 15/4 s^4 - 15/2 s^6)
//                + Y^4 (3/8 s^2 - 45/16 s^4 + 45/16 s^6)),
// and the vertical velocity from continuity, w = -int_0^y du/dx dy, exact for this u (the
// third-order term of w as the series is commonly transcribed left an O(eps^3.5) residual in
// the kinematic surface condition). Checked numerically over eps = 0.005..0.1: with this w the
// dynamic surface condition and the curl leave O(eps^4), the kinematic one O(eps^4.5).
// Its speed is c3 = sqrt(g H) sqrt(1 + eps - eps^2/20 - 3/70 eps^3). --order 1: the Boussinesq
// (Rayleigh) wave eta = a s^2, alpha H = sqrt(3 eps / 4), u = c eta / (H + eta) over the depth,
// w = -y du/dx, c = sqrt(g (H + a)); it is a solution to O(eps) only and sheds a dispersive
// tail as it adjusts. The pressure is hydrostatic under the surface, rho g (H + eta - y) (the
// default scheme's projection does not read it: its first pressure is the first solve's).
//
// Particles: the scene's water box is the still water (depth H, the tank's length L). The case
// raises the box's top to H + a + dx before it builds the simulation, so that the lattice covers
// the crest, and removes the water above H + eta(x) before the first step: a uniform lattice
// everywhere (a column stretched to H + eta would start under-dense, which the density-
// invariance term then pulls back), whose top particles lie within dx of the surface, dx/2 on
// average as in still water. Nothing in the stepper is cached across steps about the particles
// (the geometry, number densities and free-surface flags are rebuilt at each step; the wall
// mirror depends on the domain's faces only); the one figure taken from the built water is the
// velocity scale, sqrt(2 g (H + a + dx)) with the raised box, which sets the CFL step and the
// artificial viscosity C h U.
//
// Measured: per sample (every --sample depths of travel), the surface eta_b of each column of
// width dx (from the tank's left wall) as the highest water particle in it plus dx/2, minus H;
// then the least-squares fit (Levenberg-Marquardt) of eta = B + A sech^2(kappa (x - X)) to the
// columns within 2/alpha of the crest (and one depth off the walls), A, X and kappa free, the
// level B the median of the columns outside that window (one depth off the walls): a still
// level off by a fraction of dx (the top row settling) does not enter A. (B left free instead,
// it trades against A: the window's edges stand at 7 % of a, and at H/10 B came out at -0.2 dx
// with A 20-40 % high.) After a settling time (the wave travelling --settle depths, 10 by
// default) the speed is the least-squares slope of X(t) (line_fit), the amplitude A(t) / a.
// Why 10: the cut-lattice start relaxes with a dip of the amplitude, 2.6-4.1 % at 3-4 depths, the
// same at H/14, H/20 and H/40 and at a / H = 0.1 and 0.2, and with the shifting, the artificial
// viscosity, the surface test or the surface pressure changed (measured): a property of the
// start, not of the propagation. During the dip the crest runs ahead (up to +26 % over 0.1 s
// at H/20), then lags until about 8 depths. Measured over 40 depths in a 60 H tank (one
// thread; the speed's slope over 10 depths from the depth given):
//
//   from depth              6       8.3     10.4    12.5    15.6    21.8    30.1
//   H/10 (a = 1 dx)       -3.7 %  -2.4 %  -2.1 %  -2.2 %  -2.1 %  -1.8 %  -1.7 %
//   H/14                  -3.6 %  -2.1 %  -1.4 %  -1.1 %  -1.3 %  -1.4 %  -1.5 %
//   H/20                  -1.43 % -0.61 % -0.35 % -0.18 % -0.17 % -0.43 % -0.44 %
//   H/40 (40 H tank)      -1.22 % -0.70 % -0.50 %
//
// From 6 depths the speed mixes the start's lag into the propagation's (at H/20 -1.43 %
// against -0.2 to -0.4 % later); from 10 on it is within 0.4 % of every later window. The
// amplitude keeps a slow swing after the start (H/20: A / a 1.035 at 7 depths, 1.016 at 18,
// 1.028 at 36; H/40: 1.004 at 7, 0.976 at 17-20), which no settling time removes. Both the
// start's speed and its amplitude are recorded (speed_start_transient,
// amplitude_start_transient), not hidden.
//
// Judged at the finest resolution (recorded at the others; the targets):
//   amplitude_rel_change = max over the samples after settling of |A(t) / a - 1| <= 2%
//   speed_rel_error = |c_measured / sqrt(g (H + a)) - 1| <= 1%
// (--targets-recorded: both recorded only; the quick tier, while the targets are open).
// Recorded: the signed figures, min / max / final A / a, the start-up transient, the higher-
// order speed c3 for comparison, the observed orders of both errors over the resolutions (not
// judged: the amplitude error is not a clean power of dx), particle_steps_per_s.
#include "../common/case_options.hpp"
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "../common/stepping.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;

/// The solitary wave in units of H and sqrt(g H), crest at x = 0, travelling to +x.
class SolitaryWave {
public:
  SolitaryWave(double eps, int order) : eps_(eps), order_(order) {
    const double e2 = eps * eps, e3 = e2 * eps;
    alpha_ = std::sqrt(0.75 * eps) * (order == 3 ? 1 - 0.625 * eps + 71.0 / 128.0 * e2 : 1.0);
    speed_ = order == 3 ? std::sqrt(1 + eps - 0.05 * e2 - 3.0 / 70.0 * e3) : std::sqrt(1 + eps);
    // u = sum over k, n of C[k][n] s^(2n) Y^(2k).
    C_[0] = {0.0, eps + 0.25 * e2 - 0.475 * e3, -e2 - 0.2 * e3, 1.2 * e3};
    C_[1] = {0.0, -1.5 * e2 + 1.5 * e3, 2.25 * e2 + 3.75 * e3, -7.5 * e3};
    C_[2] = {0.0, 0.375 * e3, -45.0 / 16.0 * e3, 45.0 / 16.0 * e3};
  }
  double alpha() const { return alpha_; }
  double speed() const { return speed_; }

  double eta(double x) const {
    const double s2 = sech2(x), q2 = std::pow(std::tanh(alpha_ * x), 2);
    if (order_ == 1) return eps_ * s2;
    return eps_ * s2 - 0.75 * eps_ * eps_ * s2 * q2 +
           std::pow(eps_, 3) * (0.625 * s2 * q2 - 1.2625 * s2 * s2 * q2);
  }

  /// (u, w) at (x, y), y up from the bed.
  std::array<double, 2> velocity(double x, double y) const {
    const double s2 = sech2(x), q = std::tanh(alpha_ * x);
    if (order_ == 1) {
      const double e = eta(x);
      return {speed_ * e / (1 + e), y * speed_ * 2 * alpha_ * e * q / ((1 + e) * (1 + e))};
    }
    double u = 0, w = 0;
    for (int k = 0; k < 3; ++k)
      for (int n = 1; n <= 3; ++n) {
        const double term = C_[k][n] * std::pow(s2, n) * std::pow(y, 2 * k);
        u += term;
        w += term * 2 * n * alpha_ * q * y / (2 * k + 1);
      }
    return {u, w};
  }

private:
  double sech2(double x) const { return 1.0 / std::pow(std::cosh(alpha_ * x), 2); }
  double eps_, alpha_, speed_;
  int order_;
  std::array<std::array<double, 4>, 3> C_{};
};

struct CrestFit {
  double A = 0, X = 0, kappa = 0, B = 0;
  bool ok = false;
};

/// Least-squares fit of f.B + A sech^2(kappa (x - X)) to (x, y), the level B given, from the
/// guess f (Levenberg-Marquardt on A, X, kappa).
CrestFit fit_sech2(const std::vector<double>& x, const std::vector<double>& y, CrestFit f) {
  auto residuals = [&](const Eigen::Vector3d& p, Eigen::MatrixX3d* J) {
    Eigen::VectorXd r(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double z = p[2] * (x[i] - p[1]), s2 = 1.0 / std::pow(std::cosh(z), 2);
      r[i] = f.B + p[0] * s2 - y[i];
      if (J) {
        const double d = -2 * p[0] * s2 * std::tanh(z); // d(A s^2)/dz
        J->row(i) << s2, -d * p[2], d * (x[i] - p[1]);
      }
    }
    return r;
  };
  if (x.size() < 8) return {};
  Eigen::Vector3d p(f.A, f.X, f.kappa);
  Eigen::MatrixX3d J(x.size(), 3);
  Eigen::VectorXd r = residuals(p, &J);
  double cost = r.squaredNorm(), lambda = 1e-3;
  for (int it = 0; it < 100; ++it) {
    const Eigen::Matrix3d JtJ = J.transpose() * J;
    Eigen::Matrix3d M = JtJ;
    M.diagonal() += lambda * JtJ.diagonal();
    const Eigen::Vector3d step = M.ldlt().solve(-J.transpose() * r);
    const Eigen::Vector3d trial = p + step;
    const Eigen::VectorXd rt = residuals(trial, nullptr);
    if (trial.allFinite() && trial[2] > 0 && rt.squaredNorm() < cost) {
      const bool done = step.cwiseAbs().maxCoeff() < 1e-10 * (1 + p.cwiseAbs().maxCoeff());
      p = trial;
      r = residuals(p, &J);
      cost = r.squaredNorm();
      lambda = std::max(lambda / 3, 1e-9);
      if (done) break;
    } else {
      lambda *= 4;
      if (lambda > 1e9) break;
    }
  }
  return {p[0], p[1], p[2], f.B, p.allFinite() && p[0] > 0};
}

/// The surface columns (width dx from x_lo): the highest water particle of each plus dx/2,
/// minus the still depth, at that particle's x.
template <int Dim>
void surface_columns(const seep::ParticleStore<Dim>& p, double x_lo, double y_bed, double H,
                     double dx, std::size_t columns, std::vector<double>& xs,
                     std::vector<double>& etas) {
  std::vector<double> top(columns, -1e300), at(columns, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != seep::ParticleType::fluid) continue;
    const double x = p.position[i][0], y = p.position[i][Dim - 1];
    const auto b = static_cast<std::int64_t>(std::floor((x - x_lo) / dx));
    if (b < 0 || b >= static_cast<std::int64_t>(columns)) continue;
    if (y > top[b]) {
      top[b] = y;
      at[b] = x;
    }
  }
  xs.clear();
  etas.clear();
  for (std::size_t b = 0; b < columns; ++b)
    if (top[b] > -1e300) {
      xs.push_back(at[b]);
      etas.push_back(top[b] + 0.5 * dx - y_bed - H);
    }
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Solitary wave verification case: speed and amplitude on a flat bed"};
  std::string scene_path, series_path;
  seep::verification::CaseOptions opt;
  opt.label = "solitary_wave_2d";
  std::vector<int> resolutions;
  double amplitude = 0.1, start = 10.0, settle = 10.0, travel = 10.0, sample = 0.05;
  int order = 3;
  bool targets_recorded = false;
  app.add_option("scene", scene_path,
                 "Scene file (one water box of the still depth H filling the tank's length)")
      ->required();
  app.add_option("--resolutions", resolutions, "Particles per depth H (>= 2 for the orders)")
      ->required();
  app.add_option("--amplitude", amplitude, "Wave amplitude a / H")->check(CLI::Range(0.01, 0.5));
  app.add_option("--order", order, "Initial condition: 3 (Grimshaw) or 1 (Boussinesq)")
      ->check(CLI::IsMember({1, 3}));
  app.add_option("--start", start, "Crest's start, in depths from the left wall")
      ->check(CLI::PositiveNumber);
  app.add_option("--settle", settle, "Depths travelled before the measurement starts")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--travel", travel, "Depths travelled while measured (the run's end)")
      ->check(CLI::PositiveNumber);
  app.add_option("--sample", sample, "Depths of travel between samples")
      ->check(CLI::PositiveNumber);
  app.add_option("--series", series_path, "CSV file for t, X, A, kappa, B per run");
  app.add_flag("--targets-recorded", targets_recorded,
               "Record the amplitude and the speed without judging them (the quick tier)");
  seep::verification::add_case_options(app, opt);
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(opt.results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, opt.overrides);
    if (base.dim != 2 || base.fluid.size() != 1 || base.fluid[0].shape != seep::Region::Shape::box)
      throw seep::SceneError(scene_path + ": the solitary wave case needs a 2D scene with one "
                                          "water box");
    const auto& box = base.fluid[0];
    const double L = box.hi.at(0) - box.lo.at(0), H = box.hi.at(1) - box.lo.at(1);
    const double x_lo = box.lo.at(0), y_bed = box.lo.at(1);
    const double g = std::abs(base.gravity.at(1)), a = amplitude * H;
    const SolitaryWave wave(amplitude, order);
    const double c_target = std::sqrt(g * (H + a));
    const double c3 = std::sqrt(g * H) * SolitaryWave(amplitude, 3).speed();
    const double c_start = std::sqrt(g * H) * wave.speed(); // the start's own speed
    const double alpha = wave.alpha() / H;                  // 1/m
    const double x0 = x_lo + start * H;
    const double t_settle = settle * H / c_start, t_end = (settle + travel) * H / c_start;
    const double reach = 2.0 / alpha; // the fit's half-width
    if (start * H < reach || x0 + (settle + travel) * H + reach > box.hi.at(0))
      throw seep::SceneError(
          scene_path + ": the tank (" + number_text(L / H, 4) +
          " depths) is too short: the wave needs 2 / alpha = " + number_text(reach / H, 3) +
          " depths between its crest and each "
          "wall, from --start " +
          number_text(start, 4) + " to " + number_text(start + settle + travel, 4) + " depths");
    if (base.domain_hi.at(1) < y_bed + H + 2 * a)
      throw seep::SceneError(scene_path + ": domain.hi must leave room above the crest");
    const int finest = *std::max_element(resolutions.begin(), resolutions.end());
    std::printf("solitary wave: H = %g, a / H = %g, L = %g H, start %s order, crest from %g H, "
                "alpha H = %.4g; c = sqrt(g (H + a)) = %.6g m/s (higher order: %.6g, "
                "%+.3g%%); settling %.4g s, to t = %.4g s\n",
                H, amplitude, L / H, order == 3 ? "third" : "first", start, wave.alpha(), c_target,
                c3, 100 * (c3 / c_target - 1), t_settle, t_end);

    std::vector<double> dxs, amp_errors, speed_errors;
    for (int N : resolutions) {
      auto set = opt.overrides;
      const double dx = H / N;
      set.push_back("discretisation.dx=" + number_text(dx, 17));
      set.push_back("time.t_end=" + number_text(t_end, 17));
      seep::Scene scene = seep::load_scene(scene_path, set);
      scene.fluid[0].hi[1] = y_bed + H + a + dx; // the lattice over the crest; cut below
      const auto begin = std::chrono::steady_clock::now();
      seep::Simulation<2> sim(scene);
      auto& p = sim.mutable_particles();
      std::vector<std::uint8_t> drop(p.size(), 0);
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.type[i] != seep::ParticleType::fluid) continue;
        const double xi = (p.position[i][0] - x0) / H, y = (p.position[i][1] - y_bed) / H;
        const double surface = 1 + wave.eta(xi);
        drop[i] = y > surface;
        const auto [u, w] = wave.velocity(xi, y);
        p.velocity[i] = {u * std::sqrt(g * H), w * std::sqrt(g * H)};
        p.pressure[i] = scene.rho * g * H * (surface - y);
      }
      p.erase(drop);

      const auto columns = static_cast<std::size_t>(std::lround(L / dx));
      std::vector<double> cx, ceta, fx, feta, ts, Xs, As;
      std::vector<CrestFit> fits;
      CrestFit guess{a, x0, alpha, 0.0, true};
      auto measure = [&](double now) {
        surface_columns(p, x_lo, y_bed, H, dx, columns, cx, ceta);
        const double centre = guess.X + c_start * (now - (ts.empty() ? 0.0 : ts.back()));
        fx.clear();
        feta.clear();
        std::vector<double> still;
        for (std::size_t b = 0; b < cx.size(); ++b) {
          if (cx[b] < x_lo + H || cx[b] > x_lo + L - H) continue;
          if (std::abs(cx[b] - centre) < reach) {
            fx.push_back(cx[b]);
            feta.push_back(ceta[b]);
          } else {
            still.push_back(ceta[b]);
          }
        }
        CrestFit start_from = guess;
        start_from.X = centre;
        // The still level: the median column outside the window (none: the start's, 0).
        start_from.B = 0.0;
        if (still.size() >= 10) {
          std::nth_element(still.begin(), still.begin() + still.size() / 2, still.end());
          start_from.B = still[still.size() / 2];
        }
        const CrestFit f = fit_sech2(fx, feta, start_from);
        if (!f.ok) return;
        guess = f;
        ts.push_back(now);
        Xs.push_back(f.X);
        As.push_back(f.A);
        fits.push_back(f);
      };
      measure(0.0);
      seep::RunSummary run;
      run.particles = p.size();
      run.fluid_particles = p.count(seep::ParticleType::fluid);
      double t = 0, next_sample = sample * H / c_start;
      seep::verification::timed_run(run, t, begin, [&] {
        seep::verification::advance_to(sim, t_end, t, run, [&](double now) {
          if (now < next_sample * (1 - 1e-9) && now < t_end * (1 - 1e-12)) return;
          measure(now);
          next_sample += sample * H / c_start;
        });
      });

      // After settling: X(t) for the speed, A(t) / a for the amplitude.
      std::vector<double> tm, Xm;
      double amp_min = 1e300, amp_max = -1e300, amp_final = 0, amp_change = 0, transient = 0;
      for (std::size_t k = 0; k < ts.size(); ++k) {
        if (ts[k] < t_settle * (1 - 1e-9)) {
          // The start-up transient (the sample at t = 0 is the cut lattice, not yet the wave).
          if (k > 0) transient = std::max(transient, std::abs(As[k] / a - 1));
          continue;
        }
        tm.push_back(ts[k]);
        Xm.push_back(Xs[k]);
        const double ratio = As[k] / a;
        amp_min = std::min(amp_min, ratio);
        amp_max = std::max(amp_max, ratio);
        amp_final = ratio;
        amp_change = std::max(amp_change, std::abs(ratio - 1));
      }
      // The start's speed: the slope of X(t) over the settling samples after t = 0.
      std::vector<double> ts_start, Xs_start;
      for (std::size_t k = 1; k < ts.size() && ts[k] < t_settle * (1 - 1e-9); ++k) {
        ts_start.push_back(ts[k]);
        Xs_start.push_back(Xs[k]);
      }
      const double start_speed =
          ts_start.size() >= 3 ? seep::verification::line_fit(ts_start, Xs_start).first : 0.0;
      const bool measured = tm.size() >= 3;
      const double speed = measured ? seep::verification::line_fit(tm, Xm).first : 0.0;
      const double speed_error = speed / c_target - 1;
      if (!series_path.empty()) {
        std::FILE* f = std::fopen(series_path.c_str(), N == resolutions.front() ? "w" : "a");
        if (!f) throw seep::SceneError(series_path + ": cannot write the series");
        if (N == resolutions.front()) std::fprintf(f, "N,t,X,A,kappa,B\n");
        for (std::size_t k = 0; k < ts.size(); ++k)
          std::fprintf(f, "%d,%.6g,%.8g,%.6g,%.6g,%.6g\n", N, ts[k], fits[k].X, fits[k].A,
                       fits[k].kappa, fits[k].B);
        std::fclose(f);
      }

      MetricRecord r;
      r.suite = "verification";
      r.case_name = opt.label;
      r.variant = "a/H=" + number_text(amplitude, 3) + ",order=" + std::to_string(order) + ",H/" +
                  std::to_string(N);
      r.dim = 2;
      r.dx = dx;
      seep::verification::fill_run_fields(r, run);
      if (r.status == "ok" && !measured) {
        r.status = "failed";
        r.message =
            "fewer than three crest fits after settling (" + std::to_string(tm.size()) + ")";
      }
      auto note = [&](const std::string& text) {
        records.last().message += (records.last().message.empty() ? "" : "; ") + text;
      };
      records.add_metric(r, "amplitude_rel_change", amp_change,
                         N == finest && !targets_recorded ? std::optional<double>(0.02)
                                                          : std::nullopt);
      note("A / a min " + number_text(amp_min, 4) + ", max " + number_text(amp_max, 4) +
           ", final " + number_text(amp_final, 4) + " over " + std::to_string(tm.size()) +
           " samples after t = " + number_text(t_settle, 3) + " s; at t = 0 " +
           number_text(As.empty() ? 0.0 : As.front() / a, 4));
      records.add_metric(r, "amplitude_start_transient", transient, std::nullopt);
      note("largest |A / a - 1| before t = " + number_text(t_settle, 3) + " s");
      records.add_metric(r, "speed_start_transient", start_speed / c_target - 1, std::nullopt);
      note("signed, c over the settling samples (t = 0 excluded) against sqrt(g (H + a))");
      records.add_metric(r, "speed_rel_error", std::abs(speed_error),
                         N == finest && !targets_recorded ? std::optional<double>(0.01)
                                                          : std::nullopt);
      note("c " + number_text(speed, 6) + " vs sqrt(g (H + a)) " + number_text(c_target, 6) +
           " (signed " + number_text(speed_error, 3) + "); higher-order theory " +
           number_text(c3, 6) + " (" + number_text(speed / c3 - 1, 3) + ")");
      if (r.status == "ok" && amp_change > 0 && speed_error != 0.0) {
        dxs.push_back(dx);
        amp_errors.push_back(amp_change);
        speed_errors.push_back(std::abs(speed_error));
      }
      records.add_metric(r, "particle_steps_per_s",
                         run.wall_seconds > 0
                             ? run.steps * static_cast<double>(run.particles) / run.wall_seconds
                             : 0.0,
                         std::nullopt);
      std::printf("H/%d: %s, %zu particles, %ld steps to t = %.4g s, %.1f s wall; A / a %.4f at "
                  "start, %.4f..%.4f, final %.4f; c %.6g (%+.3g vs sqrt(g (H + a)), %+.3g vs "
                  "higher order); largest speed %.3g m/s%s%s\n",
                  N, r.status.c_str(), run.particles, run.steps, run.time, run.wall_seconds,
                  As.empty() ? 0.0 : As.front() / a, amp_min, amp_max, amp_final, speed,
                  speed_error, speed / c3 - 1, run.max_speed, run.message.empty() ? "" : ": ",
                  run.message.c_str());
      std::fflush(stdout);
    }
    if (resolutions.size() < 2) return records.finish();
    MetricRecord base_order;
    base_order.suite = "verification";
    base_order.case_name = opt.label;
    base_order.variant =
        "a/H=" + number_text(amplitude, 3) + ",order=" + std::to_string(order) + ",order";
    base_order.dim = 2;
    records.add(seep::verification::observed_order_record(
        base_order, "observed_order_amplitude", dxs, amp_errors, resolutions.size(), std::nullopt));
    records.add(seep::verification::observed_order_record(
        base_order, "observed_order_speed", dxs, speed_errors, resolutions.size(), std::nullopt));
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "solitary_wave_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
