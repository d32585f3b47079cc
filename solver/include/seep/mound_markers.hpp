// Mound markers (Goda & Asai, section 4): fixed points in a porous region, not SPH particles,
// at which the piezometric head, the hydraulic gradient, the permeability and the fixed/movable
// state are observed. The quantities are computed on the water particles and interpolated to
// the markers with the kernel (paper eq. 14, and its Shepard-normalised variant). Which
// gradient decides the state is the scene's piping criterion (piping_criteria.hpp).
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/piping_criteria.hpp"
#include "seep/run_file.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace seep {

template <int Dim> class MoundMarkers {
public:
  MoundMarkers(const Scene& s, const Kernel<Dim>& kernel, const PeriodicBox<Dim>& box)
      : kernel_(kernel), search_(kernel.support(), box), rho_(s.rho),
        corrected_(s.markers.gradient == MarkerGradient::corrected),
        tau_(s.markers.averaging_time) {
    double g = 0.0;
    for (double c : s.gravity)
      g += c * c;
    rho_g_ = s.rho * (g > 0 ? std::sqrt(g) : 1.0);
    series_.dim = Dim;
    series_.interpolation = name_of(s.markers.interpolation); // the run file names them
    series_.gradient = name_of(s.markers.gradient);
    series_.criterion = name_of(s.markers.criterion);
    series_.datum = s.head_datum;
    series_.averaging_time = s.markers.averaging_time;
    series_.judged_from = tau_; // at the latest; observe() sets it
    if (!s.has_markers()) {
      criterion_ = make_piping_criterion(s.markers.criterion, series_);
      return;
    }
    const double gs = *s.markers.specific_gravity;
    // Terzaghi: i_c = (Gs - 1)/(1 + e), e = eps/(1 - eps), so i_c = (Gs - 1)(1 - eps).
    auto critical = [&](const Vec<Dim>& x) {
      for (const PorousRegion& r : s.porous)
        if (region_contains<Dim>(r.region, x)) return (gs - 1.0) * (1.0 - r.porosity);
      return std::numeric_limits<double>::quiet_NaN();
    };
    for (const Gauge& gauge : s.gauges) {
      Vec<Dim> x;
      for (int d = 0; d < Dim; ++d)
        x[d] = gauge.position[d];
      push(gauge.name, x, true, critical(x), 0.0);
    }
    if (s.markers.spacing) {
      const PorousRegion& region = s.porous[s.markers.porous];
      const double h = *s.markers.spacing;
      const auto [lo, hi] = region_bounds<Dim>(region.region);
      std::array<long, Dim> n, k{};
      for (int d = 0; d < Dim; ++d)
        n[d] = std::max(1L, static_cast<long>(std::floor((hi[d] - lo[d]) / h + 1e-9)));
      long count = 0;
      while (true) {
        Vec<Dim> x;
        for (int d = 0; d < Dim; ++d)
          x[d] = lo[d] + (k[d] + 0.5) * h;
        if (region_contains<Dim>(region.region, x))
          push("M" + std::to_string(++count), x, false, critical(x), std::pow(h, Dim));
        int d = 0;
        while (d < Dim && ++k[d] >= n[d])
          k[d++] = 0;
        if (d == Dim) break;
      }
      if (count == 0)
        throw SceneError(s.source_path + ": markers.spacing = " + std::to_string(h) +
                         ": no marker lattice point lies inside porous[" +
                         std::to_string(s.markers.porous) + "]");
    }
    // Each marker's exit (the heave prism's top, piping_criteria.hpp): straight up to the top
    // of its region, then two kernel supports on into the open water, past the smoothed
    // resistance's and the interpolation's reach, where the head is that of the water the
    // seepage leaves into. A solid there (the caisson on the crest) or the domain's end: none.
    // A prism shallower than the least depth (markers.min_prism_depth, else the region's D50:
    // one grain) is loose grains at the face, not a body of soil: no prism reading.
    const int up = Dim - 1;
    for (std::size_t j = 0; j < size(); ++j) {
      const Region* holding = nullptr;
      double least_depth = 0.0;
      for (const PorousRegion& r : s.porous)
        if (!holding && region_contains<Dim>(r.region, positions_[j])) {
          holding = &r.region;
          least_depth = s.markers.min_prism_depth.value_or(r.d50);
        }
      Vec<Dim> top = positions_[j];
      if (holding) {
        const double step = 0.25 * s.dx;
        Vec<Dim> above = top;
        while (above[up] < s.domain_hi[up] && region_contains<Dim>(*holding, above))
          top = above, above[up] += step;
        for (int k = 0; k < 40; ++k) { // the face between top (inside) and above (outside)
          Vec<Dim> mid = 0.5 * (top + above);
          (region_contains<Dim>(*holding, mid) ? top : above) = mid;
        }
      }
      Vec<Dim> exit = top;
      exit[up] += 2.0 * kernel.support();
      bool open = holding && exit[up] <= s.domain_hi[up];
      for (const Region& solid : s.solids)
        open = open && !region_contains<Dim>(solid, exit);
      exits_.push_back(exit);
      has_exit_.push_back(open);
      const double depth = top[up] - positions_[j][up];
      // (A marker exactly one least depth deep keeps its prism: the face's bisection rounds.)
      series_.prism_depth.push_back(open && depth >= least_depth * (1.0 - 1e-9)
                                        ? depth
                                        : std::numeric_limits<double>::quiet_NaN());
    }
    series_.eq14.onset.assign(size(), std::numeric_limits<double>::quiet_NaN());
    series_.shepard.onset = series_.eq14.onset;
    criterion_ = make_piping_criterion(s.markers.criterion, series_);
  }

  /// A body force per unit mass f(x, t) beside gravity (Simulation::set_body_force). The head
  /// is then that of the whole body acceleration b = g + f, h = (P/rho - b.x)/|g| - datum,
  /// which is P/(rho g) + z - datum for gravity alone: a uniform f (the driving of a periodic
  /// column) has the potential -f.x, and the grains' buoyant weight stays that of g.
  void set_body_force(std::function<Vec<Dim>(const Vec<Dim>&, double)> f) {
    body_force_ = std::move(f);
  }

  std::size_t size() const { return positions_.size(); }
  bool empty() const { return positions_.empty(); }
  const MarkerSeries& series() const { return series_; }

  /// Folds the fields at the end of a step (time t, size dt) into the running averages
  /// (markers.averaging_time > 0; else nothing): a_k = a_(k-1) + (1 - exp(-dt/tau)) (f_k -
  /// a_(k-1)), from the first call on. No marker turns movable before one time constant has
  /// passed: until then the average is mostly the start-up's first pressures.
  void observe(const ParticleStore<Dim>& p, double t, double dt) {
    if (empty() || !(tau_ > 0)) return;
    const Fields now = interpolate(p, t);
    if (!mean_) {
      mean_ = now;
      formed_at_ = t + tau_;
      series_.judged_from = formed_at_;
      return;
    }
    const double a = 1.0 - std::exp(-dt / tau_);
    for (int v = 0; v < 2; ++v)
      for (std::size_t k = 0; k < size(); ++k) {
        // A dry marker's average restarts when it is wet again.
        auto blend = [&](double& m, double f) { m = std::isnan(m) ? f : m + a * (f - m); };
        blend(mean_->head[v][k], now.head[v][k]);
        blend(mean_->exit_head[v][k], now.exit_head[v][k]);
        for (int d = 0; d < Dim; ++d) {
          blend(mean_->gradient[v][k][d], now.gradient[v][k][d]);
          blend(mean_->velocity[v][k][d], now.velocity[v][k][d]);
        }
      }
  }

  /// Puts back the samples a checkpoint recorded (times and both interpolations' fields).
  void restore_samples(std::vector<double> times, MarkerFields eq14, MarkerFields shepard) {
    const std::size_t m = size(), nt = times.size();
    for (const MarkerFields* f : {&eq14, &shepard})
      if (f->head.size() != nt * m || f->gradient.size() != nt * m * Dim ||
          f->permeability.size() != nt * m || f->movable.size() != nt * m || f->onset.size() != m ||
          f->exit_head.size() != nt * m)
        throw SceneError("checkpoint marker samples do not fit the scene's " + std::to_string(m) +
                         " markers at " + std::to_string(nt) + " times");
    series_.times = std::move(times);
    series_.eq14 = std::move(eq14);
    series_.shepard = std::move(shepard);
  }

  /// The running averages flattened for a checkpoint (per interpolation: head and exit head
  /// [m], gradient and velocity [m x dim]; empty before the first observe()), and when they
  /// were formed.
  std::vector<double> averages() const {
    std::vector<double> out;
    if (!mean_) return out;
    for (int v = 0; v < 2; ++v) {
      out.insert(out.end(), mean_->head[v].begin(), mean_->head[v].end());
      out.insert(out.end(), mean_->exit_head[v].begin(), mean_->exit_head[v].end());
      for (const auto* field : {&mean_->gradient[v], &mean_->velocity[v]})
        for (const Vec<Dim>& x : *field)
          out.insert(out.end(), x.data(), x.data() + Dim);
    }
    return out;
  }
  double averages_formed_at() const { return formed_at_; }

  /// Puts back what averages() returned.
  void restore_averages(const std::vector<double>& flat, double formed_at) {
    const std::size_t m = size();
    if (flat.empty()) return;
    if (flat.size() != 2 * m * (2 + 2 * Dim))
      throw SceneError("checkpoint marker averages do not fit the scene's " + std::to_string(m) +
                       " markers");
    Fields f;
    auto at = flat.begin();
    for (int v = 0; v < 2; ++v) {
      for (auto* field : {&f.head[v], &f.exit_head[v]}) {
        field->assign(at, at + static_cast<std::ptrdiff_t>(m));
        at += static_cast<std::ptrdiff_t>(m);
      }
      for (auto* field : {&f.gradient[v], &f.velocity[v]}) {
        field->resize(m);
        for (Vec<Dim>& x : *field)
          for (int d = 0; d < Dim; ++d)
            x[d] = *at++;
      }
    }
    mean_ = std::move(f);
    formed_at_ = formed_at;
    series_.judged_from = formed_at;
  }

  /// Records every marker at time t: the instant's fields from the water particles, or with
  /// averaging their running averages (the instant's before the first observe()).
  void sample(const ParticleStore<Dim>& p, double t) {
    if (empty()) return;
    record(mean_ ? *mean_ : interpolate(p, t), t, !(tau_ > 0) || (mean_ && t >= formed_at_));
  }

private:
  // Per marker, for the two interpolations (0: eq. 14, 1: Shepard): head, hydraulic gradient
  // and Darcy velocity, and the head at its exit; NaN where no water reaches the point.
  struct Fields {
    std::array<std::vector<double>, 2> head, exit_head;
    std::array<std::vector<Vec<Dim>>, 2> gradient, velocity;
  };

  Fields interpolate(const ParticleStore<Dim>& p, double t) {
    const std::size_t n = p.size(), m = size();
    // The markers' neighbors, then those of the water particles among them: only those carry a
    // gradient to a marker (the mound and a support around it, not the whole flume).
    // The particles binned once for the three queries: binning is serial, and this
    // interpolation, every step, was 8% of the Kasama flume's run at dx = 1 cm on one thread.
    search_.bin_points(p.position);
    const NeighborList around = search_.query_binned(positions_);
    std::vector<char> reaches(n, 0);
    for (std::int32_t j : around.index)
      reaches[j] = p.type[j] == ParticleType::fluid;
    std::vector<std::int64_t> water;
    std::vector<Vec<Dim>> water_at;
    for (std::size_t i = 0; i < n; ++i)
      if (reaches[i])
        water.push_back(static_cast<std::int64_t>(i)), water_at.push_back(p.position[i]);
    const NeighborList list = search_.query_binned(water_at, water);
    const PeriodicBox<Dim>& box = search_.box();

    // Head on every particle that carries pressure (water, and boundary particles, whose
    // pressure continues the water's into the wall), and the volume m/rho of each.
    std::vector<double> head(n), volume(n), rho(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      head[i] = p.pressure[i] / rho_g_ + p.position[i][Dim - 1] - series_.datum;
      if (body_force_) head[i] -= body_force_(p.position[i], t).dot(p.position[i]) * rho_ / rho_g_;
      const bool fluid = p.type[i] == ParticleType::fluid;
      rho[i] = fluid ? p.density[i] : rho_;
      volume[i] = p.mass[i] / rho[i];
    }
    // Hydraulic gradient on those water particles.
    std::vector<Vec<Dim>> grad(n, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(water.size()); ++k) {
      const auto i = static_cast<std::size_t>(water[k]);
      Vec<Dim> sum = Vec<Dim>::Zero();
      Mat<Dim> moment = Mat<Dim>::Zero();
      for (std::int64_t q = list.begin(k); q < list.end(k); ++q) {
        const auto j = static_cast<std::size_t>(list.index[q]);
        const Vec<Dim> r = box.separation(p.position[i], p.position[j]); // x_i - x_j
        const double d = r.norm();
        if (d <= 0) continue;
        const Vec<Dim> gw = r / d * kernel_.derivative(d); // grad_i W_ij
        if (corrected_) {
          sum += volume[j] * (head[j] - head[i]) * gw;
          moment += volume[j] * gw * (-r).transpose();
        } else {
          // Paper eq. 12: rho_i sum_j m_j (phi_j / rho_j^2 + phi_i / rho_i^2) grad W_ij.
          sum += p.mass[j] * (head[j] / (rho[j] * rho[j]) + head[i] / (rho[i] * rho[i])) * gw;
        }
      }
      // The corrected form solves M g = sum, M = sum_j V_j grad W_ij (x_j - x_i)^T: exact for
      // a linear head; where M is singular (a lone particle) the plain sum stays.
      if (corrected_)
        grad[i] = std::abs(moment.determinant()) > 1e-12 ? Vec<Dim>(moment.inverse() * sum) : sum;
      else
        grad[i] = rho[i] * sum;
    }

    // Interpolation to the markers, paper eq. 14 (sum_j phi_j W_ij m_j / rho_j) and divided
    // by sum_j W_ij m_j / rho_j (Shepard), over the water particles.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Fields out;
    for (int v = 0; v < 2; ++v) {
      out.head[v].assign(m, nan);
      out.exit_head[v].assign(m, nan);
      out.gradient[v].assign(m, Vec<Dim>::Constant(nan));
      out.velocity[v].assign(m, Vec<Dim>::Constant(nan));
    }
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < static_cast<std::int64_t>(m); ++a) {
      double wsum = 0.0, hsum = 0.0;
      Vec<Dim> gsum = Vec<Dim>::Zero(), vsum = Vec<Dim>::Zero();
      for (std::int64_t q = around.begin(a); q < around.end(a); ++q) {
        const auto j = static_cast<std::size_t>(around.index[q]);
        if (p.type[j] != ParticleType::fluid) continue;
        const double w =
            kernel_.value(box.separation(positions_[a], p.position[j]).norm()) * volume[j];
        wsum += w;
        hsum += w * head[j];
        gsum += w * grad[j];
        vsum += w * p.velocity[j];
      }
      if (!(wsum > 0)) continue; // dry
      for (int v = 0; v < 2; ++v) {
        const double scale = v == 0 ? 1.0 : 1.0 / wsum;
        out.head[v][a] = hsum * scale;
        out.gradient[v][a] = gsum * scale;
        out.velocity[v][a] = vsum * scale;
      }
    }
    // The head beyond each exit, by the same two interpolations.
    const NeighborList beyond = search_.query_binned(exits_);
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < static_cast<std::int64_t>(m); ++a) {
      if (!has_exit_[a]) continue;
      double wsum = 0.0, hsum = 0.0;
      for (std::int64_t q = beyond.begin(a); q < beyond.end(a); ++q) {
        const auto j = static_cast<std::size_t>(beyond.index[q]);
        if (p.type[j] != ParticleType::fluid) continue;
        const double w = kernel_.value(box.separation(exits_[a], p.position[j]).norm()) * volume[j];
        wsum += w;
        hsum += w * head[j];
      }
      if (!(wsum > 0)) continue;
      out.exit_head[0][a] = hsum;
      out.exit_head[1][a] = hsum / wsum;
    }
    return out;
  }

  void record(const Fields& f, double t, bool judge_state) {
    const std::size_t m = size();
    series_.times.push_back(t);
    const std::size_t k0 = series_.times.size() - 1;
    for (int v = 0; v < 2; ++v) {
      MarkerFields& out = v == 0 ? series_.eq14 : series_.shepard;
      out.head.resize((k0 + 1) * m);
      out.exit_head.resize((k0 + 1) * m);
      out.gradient.resize((k0 + 1) * m * Dim);
      out.permeability.resize((k0 + 1) * m);
      out.movable.resize((k0 + 1) * m);
      for (std::size_t a = 0; a < m; ++a) {
        const std::size_t at = k0 * m + a;
        const double h = f.head[v][a];
        const Vec<Dim>& g = f.gradient[v][a];
        out.head[at] = h;
        out.exit_head[at] = f.exit_head[v][a];
        for (int d = 0; d < Dim; ++d)
          out.gradient[at * Dim + d] = g[d];
        const double gnorm = g.norm();
        out.permeability[at] = std::isnan(h) || !(gnorm > 0)
                                   ? std::numeric_limits<double>::quiet_NaN()
                                   : f.velocity[v][a].norm() / gnorm;
      }
      const std::vector<std::int8_t> movable = movable_under(*criterion_, series_, out, k0);
      for (std::size_t a = 0; a < m; ++a) {
        out.movable[k0 * m + a] = judge_state && movable[a];
        if (out.movable[k0 * m + a] && std::isnan(out.onset[a])) out.onset[a] = t;
      }
    }
  }

  void push(const std::string& name, const Vec<Dim>& x, bool gauge, double ic, double area) {
    positions_.push_back(x);
    series_.names.push_back(name);
    series_.is_gauge.push_back(gauge);
    for (int d = 0; d < Dim; ++d)
      series_.positions.push_back(x[d]);
    series_.critical_gradient.push_back(ic);
    series_.area.push_back(area);
  }

  Kernel<Dim> kernel_;
  CellListSearch<Dim> search_;
  double rho_, rho_g_ = 1.0;
  bool corrected_;
  double tau_ = 0.0;       // averaging time constant; 0: instantaneous samples
  double formed_at_ = 0.0; // the first time the average has seen one time constant
  std::vector<Vec<Dim>> positions_;
  std::vector<Vec<Dim>> exits_; // per marker: two kernel supports above its region's top
  std::vector<char> has_exit_;  // false: a solid or the domain's end there
  std::optional<Fields> mean_;
  MarkerSeries series_;
  std::shared_ptr<const PipingCriterionRule> criterion_; // markers.criterion
  std::function<Vec<Dim>(const Vec<Dim>&, double)> body_force_;
};

} // namespace seep
