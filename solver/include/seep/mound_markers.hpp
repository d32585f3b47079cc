// Mound markers (Goda & Asai, section 4): fixed points in a porous region, not SPH particles,
// at which the piezometric head, the hydraulic gradient, the permeability and the fixed/movable
// state are observed. The quantities are computed on the water particles and interpolated to
// the markers with the kernel (paper eq. 14, and its Shepard-normalised variant).
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/run_file.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace seep {

template <int Dim> class MoundMarkers {
public:
  MoundMarkers(const Scene& s, const Kernel<Dim>& kernel, const PeriodicBox<Dim>& box)
      : kernel_(kernel), search_(kernel.support(), box), rho_(s.rho),
        corrected_(s.markers.gradient == "corrected") {
    double g = 0.0;
    for (double c : s.gravity)
      g += c * c;
    rho_g_ = s.rho * (g > 0 ? std::sqrt(g) : 1.0);
    series_.dim = Dim;
    series_.interpolation = s.markers.interpolation;
    series_.gradient = s.markers.gradient;
    series_.datum = s.head_datum;
    if (!s.has_markers()) return;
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
    series_.eq14.onset.assign(size(), std::numeric_limits<double>::quiet_NaN());
    series_.shepard.onset = series_.eq14.onset;
  }

  std::size_t size() const { return positions_.size(); }
  bool empty() const { return positions_.empty(); }
  const MarkerSeries& series() const { return series_; }

  /// Puts back the samples a checkpoint recorded (times and both interpolations' fields).
  void restore_samples(std::vector<double> times, MarkerFields eq14, MarkerFields shepard) {
    const std::size_t m = size(), nt = times.size();
    for (const MarkerFields* f : {&eq14, &shepard})
      if (f->head.size() != nt * m || f->gradient.size() != nt * m * Dim ||
          f->permeability.size() != nt * m || f->movable.size() != nt * m || f->onset.size() != m)
        throw SceneError("checkpoint marker samples do not fit the scene's " + std::to_string(m) +
                         " markers at " + std::to_string(nt) + " times");
    series_.times = std::move(times);
    series_.eq14 = std::move(eq14);
    series_.shepard = std::move(shepard);
  }

  /// Samples every marker from the water particles at time t.
  void sample(const ParticleStore<Dim>& p, double t) {
    if (empty()) return;
    const std::size_t n = p.size(), m = size();
    // One search over particles and markers: markers query the particles around them.
    std::vector<Vec<Dim>> points(p.position);
    points.insert(points.end(), positions_.begin(), positions_.end());
    const NeighborList list = search_.build(points);
    const PeriodicBox<Dim>& box = search_.box();

    // Head on every particle that carries pressure (water, and boundary particles, whose
    // pressure continues the water's into the wall), and the volume m/rho of each.
    std::vector<double> head(n), volume(n), rho(n);
    for (std::size_t i = 0; i < n; ++i) {
      head[i] = p.pressure[i] / rho_g_ + p.position[i][Dim - 1] - series_.datum;
      const bool fluid = p.type[i] == ParticleType::fluid;
      rho[i] = fluid ? p.density[i] : rho_;
      volume[i] = p.mass[i] / rho[i];
    }
    // Hydraulic gradient on the water particles.
    std::vector<Vec<Dim>> grad(n, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      Vec<Dim> sum = Vec<Dim>::Zero();
      Mat<Dim> moment = Mat<Dim>::Zero();
      for (std::int64_t q = list.begin(i); q < list.end(i); ++q) {
        const auto j = static_cast<std::size_t>(list.index[q]);
        if (j >= n) continue;                                            // a marker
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
    series_.times.push_back(t);
    const std::size_t k0 = series_.times.size() - 1;
    for (MarkerFields* f : {&series_.eq14, &series_.shepard}) {
      f->head.resize((k0 + 1) * m);
      f->gradient.resize((k0 + 1) * m * Dim);
      f->permeability.resize((k0 + 1) * m);
      f->movable.resize((k0 + 1) * m);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < static_cast<std::int64_t>(m); ++a) {
      const std::size_t i = n + static_cast<std::size_t>(a);
      double wsum = 0.0, hsum = 0.0;
      Vec<Dim> gsum = Vec<Dim>::Zero(), vsum = Vec<Dim>::Zero();
      for (std::int64_t q = list.begin(i); q < list.end(i); ++q) {
        const auto j = static_cast<std::size_t>(list.index[q]);
        if (j >= n || p.type[j] != ParticleType::fluid) continue;
        const double w = kernel_.value(box.separation(points[i], p.position[j]).norm()) * volume[j];
        wsum += w;
        hsum += w * head[j];
        gsum += w * grad[j];
        vsum += w * p.velocity[j];
      }
      for (int variant = 0; variant < 2; ++variant) {
        MarkerFields& f = variant == 0 ? series_.eq14 : series_.shepard;
        const double scale = variant == 0 ? 1.0 : (wsum > 0 ? 1.0 / wsum : nan);
        const std::size_t at = k0 * m + static_cast<std::size_t>(a);
        const bool dry = !(wsum > 0);
        f.head[at] = dry ? nan : hsum * scale;
        const Vec<Dim> gi = gsum * scale;
        for (int d = 0; d < Dim; ++d)
          f.gradient[at * Dim + d] = dry ? nan : gi[d];
        const double gnorm = gi.norm();
        f.permeability[at] = dry || !(gnorm > 0) ? nan : (vsum * scale).norm() / gnorm;
        const bool movable = !dry && gnorm > series_.critical_gradient[a];
        f.movable[at] = movable;
        if (movable && std::isnan(f.onset[a])) f.onset[a] = t;
      }
    }
  }

private:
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
  std::vector<Vec<Dim>> positions_;
  MarkerSeries series_;
};

} // namespace seep
