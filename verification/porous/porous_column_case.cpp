// Porous column: steady flow through a porous layer between two open-water reservoirs, in a
// channel periodic in x and y and driven by a constant acceleration f along x (the scene's
// gravity). With h = P/(rho g) - f x/g the head of the flow, each reservoir has constant head
// and the layer takes the whole drop f L/g; continuity makes the Darcy velocity the same
// upstream, inside and downstream; the model (method-notes section 1) gives, inside the layer,
//   -dh/dx = (eps/g) (a v + b v|v|),   so   eps (a v + b v^2) = f L / L_layer.
// Measured, averaged over the end of the run: the Darcy velocity in three slabs, the head along
// the layer (least-squares line through the particles of its middle part, and the time-averaged
// profile in bins across it). The run first settles for --settle relaxation times of the
// column, then averages while the flow moves --moved particle spacings: a steady state must
// hold as particles cross the layer's faces, not only before they reach them.
//
// Tolerances (from the issue, the model being exact): linearity of the time-averaged head
// profile within 1% of the head difference; flux within 2% of the exact one; mass-flux
// continuity within 2%, and every slab's mean within 2% of its time mean (steady); head loss within
// 2% of (eps/g)(a v + b v|v|) at the measured v. The largest single-particle deviation from the
// line is recorded as pressure noise, no tolerance.
#include "../common/case_records.hpp"
#include "../common/convergence.hpp"
#include "../common/number_text.hpp"
#include "seep/porous_media.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

namespace {

using seep::verification::number_text;

using seep::MetricRecord;
constexpr double g_ref = 9.81; // g of the head h = P/(rho g) - f x/g (any constant works)

struct ColumnFigures {
  double v_up = 0, v_in = 0, v_down = 0; // mean Darcy velocity in three slabs
  double slope = 0;                      // dh/dx in the layer, fitted
  double linearity = 0;                  // max |binned mean h - fit| in the layer's middle
  double noise = 0;                      // max |h - fit| of single particles
  double unsteadiness = 0; // max over samples and slabs of |slab mean - its time mean| / v
  // both over the head drop
  double head_drop = 0; // f L / g
};

// Mean x-velocity of water particles with x in [a, b), and a line fit of h(x) in [c, d).
struct Sampler {
  double a, b;
  double sum = 0;
  long n = 0;
  void add(double x, double v) {
    if (x >= a && x < b) sum += v, ++n;
  }
  double mean() const { return n ? sum / n : std::nan(""); }
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Porous column verification case (Darcy and Forchheimer)"};
  std::string scene_path, results = "results", label = "porous_column";
  std::vector<double> dxs;
  std::vector<double> forcings;
  std::vector<std::string> overrides;
  double settle = 20.0;    // relaxation times before averaging (e^-20 of the start-up left)
  long settle_steps = 500; // and steps: the alpha term relaxes density over dt/alpha = 100 steps
  double moved = 3.0;      // particle spacings the flow moves while averaging
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--dx", dxs, "Particle spacings (>= 3 for an observed order)");
  app.add_option("--forcing", forcings, "Driving accelerations f (default: the scene's)");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records");
  app.add_option("--set", overrides, "Scene overrides key.path=value");
  app.add_option("--settle", settle, "Relaxation times of the column before averaging")
      ->check(CLI::PositiveNumber);
  app.add_option("--settle-steps", settle_steps, "Least number of steps before averaging")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--moved", moved, "Particle spacings the flow moves while averaging")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  seep::verification::CaseRecords records(results);
  try {
    const seep::Scene base = seep::load_scene(scene_path, overrides);
    if (base.porous.size() != 1 || base.dim != 2)
      throw seep::SceneError(scene_path +
                             ": the column case needs a 2D scene with one porous layer");
    if (dxs.empty()) dxs.push_back(base.dx);
    if (forcings.empty()) forcings.push_back(base.gravity[0]);
    const auto& layer = base.porous[0];
    const double L = base.domain_hi[0] - base.domain_lo[0];
    const double x0 = layer.region.lo[0], x1 = layer.region.hi[0], Lm = x1 - x0;
    const auto coef = seep::porous_coefficients(layer.porosity, layer.d50, seep::drag_law_of(layer),
                                                base.nu, base.added_mass_coefficient);
    const double eps = coef.eps, a = coef.a, b = coef.b;

    // Errors per resolution, for the observed orders.
    std::vector<double> flux_errors, continuity_errors, linearity_errors, loss_errors;
    for (double f : forcings) {
      // Exact Darcy velocity: eps (a v + b v^2) = f L / Lm.
      const double rhs = f * L / Lm;
      const double v_exact =
          b > 0 ? (-eps * a + std::sqrt(eps * eps * a * a + 4 * eps * b * rhs)) / (2 * eps * b)
                : rhs / (eps * a);
      // Relaxation time of the column's velocity (linearised drag), the whole column's inertia
      // (Cr in the layer) against the layer's drag.
      const double t_relax = (L - Lm + coef.cr * Lm) / (Lm * eps * (a + 2 * b * v_exact));
      flux_errors.clear(), continuity_errors.clear(), linearity_errors.clear(), loss_errors.clear();
      for (double dx : dxs) {
        std::vector<std::string> set{"discretisation.dx=" + number_text(dx),
                                     "physics.gravity=[" + number_text(f) + ", 0.0]"};
        set.insert(set.end(), overrides.begin(), overrides.end());
        const seep::Scene scene = seep::load_scene(scene_path, set);
        seep::Simulation<2> sim(scene);
        // Sampling keeps 2 h_i clear of the faces (the kernel of the pore water is wider).
        const double h =
            scene.h_over_dx * dx *
            (scene.mound_advection == seep::MoundAdvection::pore ? std::pow(eps, -0.5) : 1.0);
        // Average the end of the run, sampled every step; the head also in bins.
        constexpr int bins = 8;
        const double b0 = x0 + 2 * h, bw = (x1 - 2 * h - b0) / bins;
        std::vector<double> bin_sum(bins, 0.0);
        std::vector<long> bin_count(bins, 0);
        ColumnFigures fig;
        fig.head_drop = f * L / g_ref;
        double t = 0, slope_sum = 0, lin_max = 0, vu = 0, vi = 0, vd = 0;
        long samples = 0, steps = 0;
        std::vector<std::array<double, 3>> history; // slab means (up, in, down) per sample
        seep::RunStatus status = seep::RunStatus::ok;
        std::string message;
        // The scene's t_end is not used: the run settles for settle * t_relax and at least
        // settle_steps steps, then averages until the flow has moved `moved` spacings.
        double t_avg = -1, t_end = 0;
        const auto start = std::chrono::steady_clock::now();
        try {
          while (t_avg < 0 || t < t_end * (1 - 1e-12)) {
            double dt = sim.stable_dt();
            if (t_avg < 0 && t >= settle * t_relax && steps >= settle_steps) {
              t_avg = t;
              t_end = t + moved * dx / v_exact;
            }
            // What remains split into equal steps, as run() does: a sliver of a last step
            // would scale the PPE source by 1/dt^2 (alpha term) and spike the pressure.
            if (t_avg >= 0) dt = (t_end - t) / std::ceil((t_end - t) / dt - 1e-9);
            sim.advance(dt);
            t += dt;
            ++steps;
            if (const auto bad = sim.check_state(steps, t); !bad.empty()) {
              status = seep::RunStatus::diverged;
              message = bad;
              break;
            }
            if (t_avg < 0) continue;
            const auto& p = sim.particles();
            Sampler up{x0 - 0.5 * (L - Lm) + 2 * h, x0 - 2 * h}, in{x0 + 2 * h, x1 - 2 * h},
                down{x1 + 2 * h, x1 + 0.5 * (L - Lm) - 2 * h};
            double sx = 0, sy = 0, sxx = 0, sxy = 0;
            long n = 0;
            std::vector<std::pair<double, double>> pts;
            for (std::size_t i = 0; i < p.size(); ++i) {
              if (p.type[i] != seep::ParticleType::fluid) continue;
              const double x = p.position[i][0], v = p.velocity[i][0];
              up.add(x, v);
              in.add(x, v);
              down.add(x, v);
              if (x >= x0 + 2 * h && x < x1 - 2 * h) {
                const double head = p.pressure[i] / (scene.rho * g_ref) - f * x / g_ref;
                sx += x, sy += head, sxx += x * x, sxy += x * head, ++n;
                pts.push_back({x, head});
                const int bin = std::min(bins - 1, static_cast<int>((x - b0) / bw));
                bin_sum[bin] += head;
                ++bin_count[bin];
              }
            }
            const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
            const double icpt = (sy - slope * sx) / n;
            for (const auto& [x, head] : pts)
              lin_max = std::max(lin_max, std::abs(head - (icpt + slope * x)) / fig.head_drop);
            slope_sum += slope;
            vu += up.mean(), vi += in.mean(), vd += down.mean();
            history.push_back({up.mean(), in.mean(), down.mean()});
            ++samples;
          }
        } catch (const seep::PpeError& e) {
          status = seep::RunStatus::diverged;
          message = e.what();
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (samples > 0) {
          fig.slope = slope_sum / samples;
          fig.noise = lin_max;
          // Linearity of the time-averaged profile: a line through the bin means.
          double sx = 0, sy = 0, sxx = 0, sxy = 0;
          std::vector<std::pair<double, double>> mean;
          for (int k = 0; k < bins; ++k)
            if (bin_count[k] > 0) {
              const double x = b0 + (k + 0.5) * bw, y = bin_sum[k] / bin_count[k];
              mean.push_back({x, y});
              sx += x, sy += y, sxx += x * x, sxy += x * y;
            }
          const double m = static_cast<double>(mean.size());
          const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
          const double icpt = (sy - slope * sx) / m;
          for (const auto& [x, y] : mean)
            fig.linearity =
                std::max(fig.linearity, std::abs(y - (icpt + slope * x)) / fig.head_drop);
          fig.v_up = vu / samples, fig.v_in = vi / samples, fig.v_down = vd / samples;
          const std::array<double, 3> mean_of{fig.v_up, fig.v_in, fig.v_down};
          for (const auto& slabs : history)
            for (int k = 0; k < 3; ++k)
              fig.unsteadiness =
                  std::max(fig.unsteadiness, std::abs(slabs[k] - mean_of[k]) / std::abs(fig.v_in));
        } else if (status == seep::RunStatus::ok) {
          status = seep::RunStatus::failed;
          message = "no samples";
        }

        MetricRecord r;
        r.suite = "verification";
        r.case_name = label;
        r.variant = "f=" + number_text(f) + ",drag=" + seep::name_of(scene.drag_treatment) +
                    ",advection=" + seep::name_of(scene.mound_advection) + ",dx=" + number_text(dx);
        r.dim = 2;
        r.dx = dx;
        r.n_particles = static_cast<long>(sim.particles().size());
        r.steps = steps;
        r.dt = steps ? t / steps : 0;
        r.t_end = t;
        r.wall_s = wall;
        r.threads = seep::omp_threads();
        r.status = seep::to_string(status);
        r.message = message;
        const double v_mean = (fig.v_up + fig.v_in + fig.v_down) / 3.0;
        const double loss_model =
            (eps / g_ref) * (a * fig.v_in + b * fig.v_in * std::abs(fig.v_in));
        const double flux_error = std::abs(fig.v_in - v_exact) / v_exact;
        const double continuity_error =
            std::max({std::abs(fig.v_up - fig.v_in), std::abs(fig.v_down - fig.v_in),
                      std::abs(fig.v_up - fig.v_down)}) /
            std::abs(v_mean);
        const double loss_error = std::abs(-fig.slope - loss_model) / loss_model;
        records.add_metric(r, "flux_rel_error", flux_error, 0.02);
        records.add_metric(r, "continuity_rel_error", continuity_error, 0.02);
        // Steady: the slab means at every sample, not only on average (an oscillation as
        // particles cross the faces averages out of the continuity figure). Same 2%.
        records.add_metric(r, "unsteadiness_rel", fig.unsteadiness, 0.02);
        records.add_metric(r, "head_linearity_rel", fig.linearity, 0.01);
        records.add_metric(r, "head_noise_rel", fig.noise, std::nullopt);
        records.add_metric(r, "head_loss_rel_error", loss_error, 0.02);
        records.add_metric(r, "forchheimer_number", b * std::abs(fig.v_in) / a, std::nullopt);
        records.add_metric(r, "darcy_velocity", fig.v_in, std::nullopt);
        if (status == seep::RunStatus::ok) {
          flux_errors.push_back(flux_error);
          continuity_errors.push_back(continuity_error);
          linearity_errors.push_back(fig.linearity);
          loss_errors.push_back(loss_error);
        }
        std::printf("f = %g dx = %g: v_up %.6g v_in %.6g v_down %.6g exact %.6g (unsteady %.3g), "
                    "slope %.6g model %.6g, linearity %.3g (noise %.3g), %ld steps to t = %.3g s, "
                    "%.1f s\n",
                    f, dx, fig.v_up, fig.v_in, fig.v_down, v_exact, fig.unsteadiness, -fig.slope,
                    loss_model, fig.linearity, fig.noise, steps, t, wall);
      }
      if (dxs.size() >= 3) {
        MetricRecord r;
        r.suite = "verification";
        r.case_name = label;
        r.variant = "f=" + number_text(f) + ",order";
        // Recorded, not judged: with the resistance integral kept (smoothed_resistance), the
        // discrete steady state carries the exact flux and the errors sit at 1e-4 and below,
        // where what remains (start-up left after --settle, table interpolation) has no order.
        using seep::verification::observed_order_record;
        for (const auto& [name, errors] :
             {std::pair{"observed_order_flux", &flux_errors},
              std::pair{"observed_order_continuity", &continuity_errors},
              std::pair{"observed_order_head_linearity", &linearity_errors},
              std::pair{"observed_order_head_loss", &loss_errors}})
          records.add(observed_order_record(r, name, dxs, *errors, dxs.size(), std::nullopt));
      }
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "porous_column_case: %s\n", e.what());
    return 2;
  }
  return records.finish();
}
