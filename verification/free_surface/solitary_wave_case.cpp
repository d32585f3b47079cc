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
// width dx (from the tank's left wall), read two ways: `column_volume` (judged), the water's
// depth over the column's centre, sum_j (m_j / rho_0) K(x_b - x_j) with K the hat of half-width
// 4 dx, minus H; and `top_particle` (recorded), the highest water particle in the column plus
// dx/2, minus H. Then the least-squares fit (Levenberg-Marquardt) of eta = B + A sech^2(kappa
// (x - X)) to the columns within 2/alpha of the crest (and one depth off the walls), A, X and
// kappa free, the level B the median of the columns outside that window (one depth off the
// walls): a still level off by a fraction of dx (the top row settling) does not enter A. (B
// left free instead, it trades against A: the window's edges stand at 7 % of a, and at H/10 B
// came out at -0.2 dx with A 20-40 % high.)
// Why the depth is judged: it is what the wave's height is for an incompressible fluid, it is
// continuous in the particles' positions, and it does not depend on how they stack in the
// column. The two readings agree at t = 0 (within 0.1 % of a at H/10-H/40: the start's rows are
// the lattice's), then part: the top particle sinks below surface - dx/2 under the crest as the
// top row spreads, so that reading drifts low while the depth does not (H/40, cut start: A / a
// 1.009 -> 0.993 by depth against 0.992 -> 0.979 by top particle over depths 10-19; the speed
// is the same under both, -0.60 % and -0.59 %). After a settling time (the wave travelling
// --settle depths, 10 by default) the speed is the least-squares slope of X(t) (line_fit), the
// amplitude A(t) / a.
// The start (--start-lattice): `cut` (the default) keeps the lattice's particles under the
// surface, which takes the crest's cap off or adds to it by up to dx/2 (A / a at t = 0: 1.194,
// 0.850, 1.067, 1.017 at H/10, H/14, H/20, H/40); `volume` re-spaces the rows that the surface
// crosses to the water's volume (0.995-0.998 at t = 0 at every resolution) but starts a longer
// swing of the crest (H/40: the speed -2 to -3 % over the first 3 depths, +8 % at 5-6, -4 % at
// 10-11, still -0.7 % at 16), so that over depths 10-20 it reads A / a 0.997-1.017 and a speed
// of -1.67 % against the cut start's 0.992-1.009 and -0.60 %. Not kept as the default.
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
// against -0.2 to -0.4 % later); from 10 on it is within 0.4 % of every later window. (These
// speeds and the dip were read from the top particle.) The amplitude keeps a slow swing after
// the start and the staircase of the cut start stays in it (A / a by depth over depths 10-20:
// 1.156-1.217, 0.936-0.994, 1.030-1.043 and 0.992-1.009 at H/10, H/14, H/20, H/40). Both
// the start's speed and its amplitude are recorded (speed_start_transient,
// amplitude_start_transient, amplitude_at_start_rel), not hidden. Judged at every resolution
// on the cut start: the two readings agree at t = 0 (surface_readings_start_difference),
// within the hat's smoothing alpha^2 (4 dx)^2 / 6 and the staircase's standard error in the
// fit.
//
// Judged at the finest resolution (recorded at the others; the targets):
//   amplitude_rel_change = max over the samples after settling of |A(t) / a - 1| <= 2%
//   speed_rel_error = |c_measured / sqrt(g (H + a)) - 1| <= 1%
// (--targets-recorded: both recorded only; the quick tier, whose finest H/20 misses the
// amplitude's 2 % by its start's staircase). Recorded: the signed figures, min / max / final
// A / a, the start-up transient, both figures under the other reading (`:top_particle`), the
// higher-order speed c3 for comparison, the observed orders of both errors over the
// resolutions (not judged: the amplitude error is not a clean power of dx),
// particle_steps_per_s.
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
#include <map>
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

/// How the start is built and how the surface is read (--start-lattice, --reading).
enum class StartLattice { cut, volume };
constexpr const char* start_names[] = {"cut", "volume"};
enum class SurfaceReading { top_particle, column_volume };
constexpr const char* reading_names[] = {"top_particle", "column_volume"};

/// What one reading's crest fits give after the settling time.
struct TrackSummary {
  double amp_min = 1e300, amp_max = -1e300, amp_final = 0, amp_change = 0, transient = 0;
  double amp_start = 0, speed = 0, start_speed = 0;
  std::size_t samples = 0;
  bool measured = false;
};

/// The crest fits of one surface reading, sample by sample.
struct CrestTrack {
  CrestFit guess;
  std::vector<double> ts, Xs, As;
  std::vector<CrestFit> fits;

  /// Fits the columns (x, eta) within `reach` of where the crest should be now (one depth off
  /// the walls), the still level B the median of the columns outside that window.
  void fit(const std::vector<double>& cx, const std::vector<double>& ceta, double now,
           double c_start, double reach, double x_lo, double L, double H) {
    const double centre = guess.X + c_start * (now - (ts.empty() ? 0.0 : ts.back()));
    std::vector<double> fx, feta, still;
    for (std::size_t b = 0; b < cx.size(); ++b) {
      if (cx[b] < x_lo + H || cx[b] > x_lo + L - H) continue;
      if (std::abs(cx[b] - centre) < reach) {
        fx.push_back(cx[b]);
        feta.push_back(ceta[b]);
      } else {
        still.push_back(ceta[b]);
      }
    }
    CrestFit from = guess;
    from.X = centre;
    from.B = 0.0; // none outside the window: the start's level
    if (still.size() >= 10) {
      std::nth_element(still.begin(), still.begin() + still.size() / 2, still.end());
      from.B = still[still.size() / 2];
    }
    const CrestFit f = fit_sech2(fx, feta, from);
    if (!f.ok) return;
    guess = f;
    ts.push_back(now);
    Xs.push_back(f.X);
    As.push_back(f.A);
    fits.push_back(f);
  }

  /// After settling: X(t) for the speed, A(t) / a for the amplitude; before it, the start.
  TrackSummary summary(double a, double t_settle) const {
    TrackSummary s;
    std::vector<double> tm, Xm, t0, X0;
    if (!As.empty() && ts.front() == 0.0) s.amp_start = As.front() / a;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      if (ts[k] < t_settle * (1 - 1e-9)) {
        if (k == 0) continue; // t = 0: the start as built, not yet the wave
        s.transient = std::max(s.transient, std::abs(As[k] / a - 1));
        t0.push_back(ts[k]);
        X0.push_back(Xs[k]);
        continue;
      }
      tm.push_back(ts[k]);
      Xm.push_back(Xs[k]);
      const double ratio = As[k] / a;
      s.amp_min = std::min(s.amp_min, ratio);
      s.amp_max = std::max(s.amp_max, ratio);
      s.amp_final = ratio;
      s.amp_change = std::max(s.amp_change, std::abs(ratio - 1));
    }
    s.samples = tm.size();
    s.measured = tm.size() >= 3;
    if (s.measured) s.speed = seep::verification::line_fit(tm, Xm).first;
    if (t0.size() >= 3) s.start_speed = seep::verification::line_fit(t0, X0).first;
    return s;
  }
};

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

/// The surface columns (width dx from x_lo) read from the water's volume: the depth of water
/// over each column's centre, sum_j V_j K(x_b - x_j) with V_j = m_j / rho_0 and K the hat of
/// half-width `width` (a multiple of dx, so that the hats over the columns sum to one and the
/// volume is kept), minus the still depth. Continuous in the particles' positions and blind to
/// how they stack in the column; the hat's smoothing lowers a crest by alpha^2 a width^2 / 6
/// (0.2 % of a at H/10 with width 4 dx, 0.01 % at H/40).
template <int Dim>
void depth_columns(const seep::ParticleStore<Dim>& p, double rho0, double x_lo, double H, double dx,
                   std::size_t columns, double width, std::vector<double>& xs,
                   std::vector<double>& etas) {
  std::vector<double> depth(columns, 0.0);
  const auto reach = static_cast<std::int64_t>(std::ceil(width / dx));
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != seep::ParticleType::fluid) continue;
    const double x = p.position[i][0], v = p.mass[i] / rho0;
    const auto b0 = static_cast<std::int64_t>(std::floor((x - x_lo) / dx));
    for (std::int64_t b = std::max<std::int64_t>(b0 - reach, 0);
         b <= std::min<std::int64_t>(b0 + reach, static_cast<std::int64_t>(columns) - 1); ++b) {
      const double r = std::abs(x_lo + (b + 0.5) * dx - x) / width;
      if (r < 1) depth[b] += v * (1 - r) / width;
    }
  }
  xs.resize(columns);
  etas.resize(columns);
  for (std::size_t b = 0; b < columns; ++b) {
    xs[b] = x_lo + (b + 0.5) * dx;
    etas[b] = depth[b] - H;
  }
}

/// The volume-true start: each lattice row that the surface crosses, its particles re-spaced
/// along the row so that their number over any stretch is the water's volume in the row's slab
/// there (fill fraction f(x) = clamp((H + eta(x) - k dx) / dx, 0, 1) for row k; the particles
/// where the cumulative fill crosses q + 1/2), the row's spare particles dropped. The cut
/// lattice keeps a row's particle wherever f >= 1/2, which takes the crest's cap off or adds to
/// it by up to dx/2 (A / a read 1.194, 0.850 and 1.067 at t = 0 at H/10, H/14 and H/20). Rows
/// that the surface does not reach are left as they are.
template <int Dim>
void place_volume_rows(seep::ParticleStore<Dim>& p, const SolitaryWave& wave, double x0,
                       double y_bed, double H, double dx, std::vector<std::uint8_t>& drop) {
  std::vector<std::vector<std::size_t>> rows;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != seep::ParticleType::fluid) continue;
    const auto k = static_cast<std::size_t>(std::lround((p.position[i][1] - y_bed) / dx - 0.5));
    if (k >= rows.size()) rows.resize(k + 1);
    rows[k].push_back(i);
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    auto& row = rows[k];
    std::sort(row.begin(), row.end(),
              [&](std::size_t a, std::size_t b) { return p.position[a][0] < p.position[b][0]; });
    std::vector<double> fill(row.size()), lattice_x(row.size());
    bool full = true;
    for (std::size_t m = 0; m < row.size(); ++m) {
      lattice_x[m] = p.position[row[m]][0];
      const double s = H * (1 + wave.eta((lattice_x[m] - x0) / H));
      fill[m] = std::clamp((s - y_bed - static_cast<double>(k) * dx) / dx, 0.0, 1.0);
      full = full && fill[m] >= 1.0;
    }
    if (full) continue;
    // The cumulative fill is linear across each lattice cell [x_m - dx/2, x_m + dx/2].
    std::size_t q = 0, m = 0;
    double before = 0.0; // the cumulative fill at cell m's left edge
    for (; m < row.size() && q < row.size(); ++m) {
      while (q < row.size() && before + fill[m] >= q + 0.5 && fill[m] > 0) {
        p.position[row[q]][0] = lattice_x[m] - 0.5 * dx + dx * (q + 0.5 - before) / fill[m];
        ++q;
      }
      before += fill[m];
    }
    for (; q < row.size(); ++q)
      drop[row[q]] = 1;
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
  StartLattice start_lattice = StartLattice::cut;
  SurfaceReading reading = SurfaceReading::column_volume;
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
  app.add_option("--series", series_path,
                 "CSV file for t, X, A, kappa, B per run and surface reading");
  app.add_option("--start-lattice", start_lattice,
                 "Start: cut (the lattice's particles under the surface) or volume (the rows "
                 "that the surface crosses re-spaced to the water's volume)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, StartLattice>{
          {"cut", StartLattice::cut}, {"volume", StartLattice::volume}}));
  app.add_option("--reading", reading,
                 "Surface reading judged: top_particle (highest particle + dx/2) or "
                 "column_volume (the water's depth over each column); the other is recorded")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, SurfaceReading>{{"top_particle", SurfaceReading::top_particle},
                                                {"column_volume", SurfaceReading::column_volume}}));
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
      if (start_lattice == StartLattice::volume) place_volume_rows(p, wave, x0, y_bed, H, dx, drop);
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.type[i] != seep::ParticleType::fluid) continue;
        const double xi = (p.position[i][0] - x0) / H, y = (p.position[i][1] - y_bed) / H;
        const double surface = 1 + wave.eta(xi);
        if (start_lattice == StartLattice::cut) drop[i] = y > surface;
        const auto [u, w] = wave.velocity(xi, y);
        p.velocity[i] = {u * std::sqrt(g * H), w * std::sqrt(g * H)};
        p.pressure[i] = scene.rho * g * H * std::max(surface - y, 0.0);
      }
      p.erase(drop);

      const auto columns = static_cast<std::size_t>(std::lround(L / dx));
      std::array<CrestTrack, 2> tracks; // by SurfaceReading
      for (auto& track : tracks)
        track.guess = {a, x0, alpha, 0.0, true};
      std::vector<double> cx, ceta;
      auto measure = [&](double now) {
        surface_columns(p, x_lo, y_bed, H, dx, columns, cx, ceta);
        tracks[0].fit(cx, ceta, now, c_start, reach, x_lo, L, H);
        depth_columns(p, scene.rho, x_lo, H, dx, columns, 4 * dx, cx, ceta);
        tracks[1].fit(cx, ceta, now, c_start, reach, x_lo, L, H);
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

      std::array<TrackSummary, 2> read{tracks[0].summary(a, t_settle),
                                       tracks[1].summary(a, t_settle)};
      const auto judged_reading = static_cast<std::size_t>(reading);
      const TrackSummary& judged = read[judged_reading];
      const double speed_error = judged.speed / c_target - 1;
      if (!series_path.empty()) {
        std::FILE* f = std::fopen(series_path.c_str(), N == resolutions.front() ? "w" : "a");
        if (!f) throw seep::SceneError(series_path + ": cannot write the series");
        if (N == resolutions.front()) std::fprintf(f, "N,reading,t,X,A,kappa,B\n");
        for (std::size_t m = 0; m < tracks.size(); ++m)
          for (std::size_t k = 0; k < tracks[m].fits.size(); ++k) {
            const CrestFit& c = tracks[m].fits[k];
            std::fprintf(f, "%d,%s,%.6g,%.8g,%.6g,%.6g,%.6g\n", N, reading_names[m],
                         tracks[m].ts[k], c.X, c.A, c.kappa, c.B);
          }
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
      if (r.status == "ok" && !judged.measured) {
        r.status = "failed";
        r.message =
            "fewer than three crest fits after settling (" + std::to_string(judged.samples) + ")";
      }
      auto note = [&](const std::string& text) {
        records.last().message += (records.last().message.empty() ? "" : "; ") + text;
      };
      const std::string start_text = std::string(start_names[static_cast<int>(start_lattice)]) +
                                     " start, read from the " + reading_names[judged_reading];
      auto amplitude_note = [&](const TrackSummary& s) {
        return "A / a min " + number_text(s.amp_min, 4) + ", max " + number_text(s.amp_max, 4) +
               ", final " + number_text(s.amp_final, 4) + " over " + std::to_string(s.samples) +
               " samples after t = " + number_text(t_settle, 3) + " s; at t = 0 " +
               number_text(s.amp_start, 4);
      };
      records.add_metric(r, "amplitude_rel_change", judged.amp_change,
                         N == finest && !targets_recorded ? std::optional<double>(0.02)
                                                          : std::nullopt);
      note(start_text + "; " + amplitude_note(judged));
      records.add_metric(r, "amplitude_start_transient", judged.transient, std::nullopt);
      note("largest |A / a - 1| before t = " + number_text(t_settle, 3) + " s");
      records.add_metric(r, "amplitude_at_start_rel", judged.amp_start - 1, std::nullopt);
      note("A / a - 1 of the start as built (t = 0), the reading's and the start's own error");
      // The depth reading checked where the top particle is exact: on the cut start every
      // column is lattice rows, so both read its staircase. They may differ by the hat's
      // smoothing of the crest, alpha^2 w^2 / 6 of a, and by the smoothing of the staircase's
      // rounding, at most its standard error in the fit (dx / sqrt(12) a column over the
      // window's 2 reach / dx columns).
      if (start_lattice == StartLattice::cut) {
        const double smoothing = std::pow(alpha * 4 * dx, 2) / 6;
        const double rounding = dx / std::sqrt(12.0) / std::sqrt(2 * reach / dx) / a;
        records.add_metric(r, "surface_readings_start_difference",
                           std::abs(read[1].amp_start - read[0].amp_start), smoothing + rounding);
        note("|A_depth - A_top| / a at t = 0, against the hat's smoothing " +
             number_text(smoothing, 3) + " and the staircase's standard error " +
             number_text(rounding, 3));
      }
      records.add_metric(r, "speed_start_transient", judged.start_speed / c_target - 1,
                         std::nullopt);
      note("signed, c over the settling samples (t = 0 excluded) against sqrt(g (H + a))");
      records.add_metric(r, "speed_rel_error", std::abs(speed_error),
                         N == finest && !targets_recorded ? std::optional<double>(0.01)
                                                          : std::nullopt);
      note("c " + number_text(judged.speed, 6) + " vs sqrt(g (H + a)) " + number_text(c_target, 6) +
           " (signed " + number_text(speed_error, 3) + "); higher-order theory " +
           number_text(c3, 6) + " (" + number_text(judged.speed / c3 - 1, 3) + ")");
      // The other reading, recorded beside the judged one (they differ by the reading's error).
      const TrackSummary& other = read[1 - judged_reading];
      const std::string other_tag = std::string(":") + reading_names[1 - judged_reading];
      records.add_metric(r, "amplitude_rel_change" + other_tag, other.amp_change, std::nullopt);
      note(amplitude_note(other));
      records.add_metric(r, "speed_rel_error" + other_tag, std::abs(other.speed / c_target - 1),
                         std::nullopt);
      if (r.status == "ok" && judged.amp_change > 0 && speed_error != 0.0) {
        dxs.push_back(dx);
        amp_errors.push_back(judged.amp_change);
        speed_errors.push_back(std::abs(speed_error));
      }
      records.add_metric(r, "particle_steps_per_s",
                         run.wall_seconds > 0
                             ? run.steps * static_cast<double>(run.particles) / run.wall_seconds
                             : 0.0,
                         std::nullopt);
      for (std::size_t m = 0; m < read.size(); ++m)
        std::printf("H/%d %s: A / a %.4f at start, %.4f..%.4f, final %.4f; c %.6g (%+.3g vs "
                    "sqrt(g (H + a)), %+.3g vs higher order)\n",
                    N, reading_names[m], read[m].amp_start, read[m].amp_min, read[m].amp_max,
                    read[m].amp_final, read[m].speed, read[m].speed / c_target - 1,
                    read[m].speed / c3 - 1);
      std::printf("H/%d: %s, %zu particles, %ld steps to t = %.4g s, %.1f s wall; largest speed "
                  "%.3g m/s%s%s\n",
                  N, r.status.c_str(), run.particles, run.steps, run.time, run.wall_seconds,
                  run.max_speed, run.message.empty() ? "" : ": ", run.message.c_str());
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
