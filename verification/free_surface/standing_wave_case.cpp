// Standing wave in a closed tank: linear theory's mode n (odd), k = n pi / L in water of depth H,
// against the dispersion relation omega^2 = g k tanh(k H), at each resolution H / N.
//
// Start: the surface flat and the velocity of the potential phi = (a omega / k) cosh(k y) /
// sinh(k H) cos(k x) cos(omega t) at t = 0 (y up from the bed), where the surface eta = a cos(k x)
// sin(omega t) crosses its rest level; the pressure hydrostatic (phi_t = 0 then). Measured: the
// horizontal centre of the water, x_c - L/2 = -(2 a L / (n^2 pi^2 H)) sin(omega t) e^(-gamma t)
// (0 for an even mode, hence odd n): an integral over all the water, so free of the surface's
// particle noise. Its zero crossings give the period (least-squares slope of crossing time against
// crossing number), its extrema between crossings (parabola through the largest three samples) the
// decay rate gamma (slope of log |extremum| against time).
//
// Judged: |omega / omega_theory - 1| <= 1% at the finest resolution (the target;
// recorded at the others) and its observed order >= 1 over the resolutions given (at least
// three: a first-order method in time and space, dt proportional to dx by the CFL limit;
// --order-recorded records it only).
// Recorded: gamma against the viscous decay 2 nu k^2 (Lamb: deep water, free-slip walls; the
// walls' no-slip layers add to it) and the numerical damping per period,
// 1 - exp(-(gamma - 2 nu k^2) T).
#include "../common/case_options.hpp"
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "../common/stepping.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace {

using seep::MetricRecord;
using seep::verification::number_text;

struct Oscillation {
  std::optional<double> period; // none: fewer than three zero crossings
  std::optional<double> decay;  // gamma, 1/s; none: fewer than two extrema
  int crossings = 0;
};

// Period and decay rate of y(t), an oscillation about 0.
Oscillation measure_oscillation(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossing, index;
  for (std::size_t k = 1; k + 1 < y.size(); ++k)
    if ((y[k] < 0) != (y[k + 1] < 0) && y[k] != 0 && y[k + 1] != 0) {
      crossing.push_back(t[k] + (t[k + 1] - t[k]) * y[k] / (y[k] - y[k + 1]));
      index.push_back(static_cast<double>(crossing.size() - 1));
    }
  Oscillation o;
  o.crossings = static_cast<int>(crossing.size());
  if (crossing.size() >= 3) o.period = 2.0 * seep::verification::line_fit(index, crossing).first;
  // Extrema: from t = 0 (where y starts at 0) to the first crossing, then between crossings.
  std::vector<double> at, log_amp;
  std::size_t from = 1;
  for (std::size_t c = 0; c < crossing.size(); ++c) {
    std::size_t best = from;
    for (std::size_t k = from; k < y.size() && t[k] < crossing[c]; ++k)
      if (std::abs(y[k]) > std::abs(y[best])) best = k;
    if (best > 0 && best + 1 < y.size()) {
      // Parabola through the three samples around the largest (equal steps assumed locally).
      const double a = y[best - 1], b = y[best], d = y[best + 1];
      const double denom = a - 2 * b + d;
      const double shift = denom != 0 ? 0.5 * (a - d) / denom : 0.0;
      const double peak = b - 0.25 * (a - d) * shift;
      at.push_back(t[best] + shift * 0.5 * (t[best + 1] - t[best - 1]));
      log_amp.push_back(std::log(std::abs(peak)));
    }
    while (from < y.size() && t[from] < crossing[c])
      ++from;
  }
  if (at.size() >= 2) o.decay = -seep::verification::line_fit(at, log_amp).first;
  return o;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Standing wave verification case: frequency and damping against linear theory"};
  std::string scene_path, series_path;
  seep::verification::CaseOptions opt;
  opt.label = "standing_wave_2d";
  std::vector<int> resolutions;
  double amplitude = 0.01;
  int mode = 1;
  bool order_recorded = false;
  app.add_option("scene", scene_path, "Scene file (one water box filling the tank's length)")
      ->required();
  app.add_option("--resolutions", resolutions, "Particles per depth H (>= 3 for the order)")
      ->required();
  app.add_option("--amplitude", amplitude, "Wave amplitude a (m)")->check(CLI::PositiveNumber);
  app.add_option("--mode", mode, "Mode n, odd: k = n pi / L")
      ->check(CLI::PositiveNumber & CLI::Validator(
                                        [](std::string& v) {
                                          return std::stoi(v) % 2 == 1
                                                     ? std::string()
                                                     : std::string("the mode must be odd");
                                        },
                                        "ODD"));
  app.add_flag("--order-recorded", order_recorded, "Record the observed order without judging it");
  app.add_option("--series", series_path, "CSV file for t, x_c - L/2 and the theory, per run");
  seep::verification::add_case_options(app, opt);
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(opt.results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, opt.overrides);
    if (base.dim != 2 || base.fluid.size() != 1)
      throw seep::SceneError(scene_path + ": the standing wave case needs a 2D scene with one "
                                          "water box");
    const auto& box = base.fluid[0];
    const double L = box.hi.at(0) - box.lo.at(0), H = box.hi.at(1) - box.lo.at(1);
    const double x0 = box.lo.at(0), y0 = box.lo.at(1);
    const double g = std::abs(base.gravity.at(1)), k = mode * std::numbers::pi / L;
    const double omega = std::sqrt(g * k * std::tanh(k * H)), period = 2 * std::numbers::pi / omega;
    const double gamma_viscous = 2 * base.nu * k * k;
    const int finest = *std::max_element(resolutions.begin(), resolutions.end());
    std::printf("standing wave: L = %g, H = %g, a = %g (ka = %.3g), omega = %.6g, T = %.6g s, "
                "%.3g periods, viscous decay %.3g 1/s\n",
                L, H, amplitude, k * amplitude, omega, period, base.t_end / period, gamma_viscous);

    std::vector<double> dxs, errors;
    for (int N : resolutions) {
      auto set = opt.overrides;
      const double dx = H / N;
      set.push_back("discretisation.dx=" + number_text(dx, 17));
      const seep::Scene scene = seep::load_scene(scene_path, set);
      const auto start = std::chrono::steady_clock::now();
      seep::Simulation<2> sim(scene);
      auto& p = sim.mutable_particles();
      double sum_x = 0;
      long water = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.type[i] != seep::ParticleType::fluid) continue;
        const double x = p.position[i][0] - x0, y = p.position[i][1] - y0;
        const double s = amplitude * omega / std::sinh(k * H);
        p.velocity[i] = {-s * std::cosh(k * y) * std::sin(k * x),
                         s * std::sinh(k * y) * std::cos(k * x)};
        p.pressure[i] = scene.rho * g * (H - y);
        sum_x += p.position[i][0];
        ++water;
      }
      const double centre0 = sum_x / water;
      std::vector<double> ts{0.0}, xc{0.0};
      seep::RunSummary run;
      run.particles = p.size();
      run.fluid_particles = static_cast<std::size_t>(water);
      double t = 0;
      seep::verification::timed_run(run, t, start, [&] {
        seep::verification::advance_to(sim, scene.t_end, t, run, [&](double now) {
          double s = 0;
          for (std::size_t i = 0; i < p.size(); ++i)
            if (p.type[i] == seep::ParticleType::fluid) s += p.position[i][0];
          ts.push_back(now);
          xc.push_back(s / water - centre0);
        });
      });
      const Oscillation o = measure_oscillation(ts, xc);
      if (!series_path.empty()) {
        std::FILE* f = std::fopen(series_path.c_str(), N == resolutions.front() ? "w" : "a");
        if (!f) throw seep::SceneError(series_path + ": cannot write the series");
        if (N == resolutions.front()) std::fprintf(f, "N,t,centre,theory\n");
        const double c = -2 * amplitude * L / (std::pow(mode * std::numbers::pi, 2) * H);
        for (std::size_t q = 0; q < ts.size(); ++q)
          std::fprintf(f, "%d,%.6g,%.6g,%.6g\n", N, ts[q], xc[q],
                       c * std::sin(omega * ts[q]) * std::exp(-gamma_viscous * ts[q]));
        std::fclose(f);
      }

      MetricRecord r;
      r.suite = "verification";
      r.case_name = opt.label;
      r.variant = "mode=" + std::to_string(mode) + ",H/" + std::to_string(N);
      r.dim = 2;
      r.dx = dx;
      seep::verification::fill_run_fields(r, run);
      if (r.status == "ok" && !o.period) {
        r.status = "failed";
        r.message = "fewer than three zero crossings of the water's centre (" +
                    std::to_string(o.crossings) + ")";
      }
      const double w = o.period ? 2 * std::numbers::pi / *o.period : 0.0;
      const double error = w / omega - 1.0;
      records.add_metric(r, "frequency_rel_error", std::abs(error),
                         N == finest ? std::optional<double>(0.01) : std::nullopt);
      records.last().message += (records.last().message.empty() ? "" : "; ") +
                                std::string("omega ") + number_text(w, 6) + " vs " +
                                number_text(omega, 6) + " (signed " + number_text(error, 3) + ")";
      if (r.status == "ok" && error != 0.0) {
        dxs.push_back(dx);
        errors.push_back(std::abs(error));
      }
      const double gamma = o.decay.value_or(0.0);
      records.add_metric(r, "decay_rate", gamma, std::nullopt);
      records.last().message += (records.last().message.empty() ? "" : "; ") +
                                std::string("1/s; viscous theory 2 nu k^2 = ") +
                                number_text(gamma_viscous, 3);
      records.add_metric(r, "numerical_damping_per_period",
                         1.0 - std::exp(-(gamma - gamma_viscous) * period), std::nullopt);
      records.add_metric(r, "particle_steps_per_s",
                         run.wall_seconds > 0
                             ? run.steps * static_cast<double>(run.particles) / run.wall_seconds
                             : 0.0,
                         std::nullopt);
      std::printf("H/%d: %s, %ld steps to t = %.4g s, %.1f s wall; omega %.6g (%+.3g), decay "
                  "%.3g 1/s, largest speed %.3g m/s%s%s\n",
                  N, r.status.c_str(), run.steps, run.time, run.wall_seconds, w, error, gamma,
                  run.max_speed, run.message.empty() ? "" : ": ", run.message.c_str());
      std::fflush(stdout);
    }
    if (resolutions.size() < 2) return records.finish();
    MetricRecord order;
    order.suite = "verification";
    order.case_name = opt.label;
    order.variant = "mode=" + std::to_string(mode) + ",order";
    order.dim = 2;
    records.add(seep::verification::observed_order_record(
        order, "observed_order_frequency", dxs, errors, resolutions.size(),
        resolutions.size() >= 3 && !order_recorded ? std::optional<double>(1.0) : std::nullopt));
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "standing_wave_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
