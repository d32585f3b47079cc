// Porous media: the coefficients of the unified Navier-Stokes / extended-Darcy equation
// (paper eqs. 3-6) and the porosity field of a scene, sharp or averaged over the kernel.
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace seep {

/// Drag-law constants of a = alpha_c nu (1-eps)^2/(eps^3 D50^2), b = beta_c (1-eps)/(eps^3 D50);
/// the named laws' values live with the scene schema (find_drag_law).
/// `head_loss`: the constants are those of the law's own form, -grad h = (a v + b|v|v)/g, in
/// which Ergun, Irmay and Van Gent publish them; the paper's eq. 3 as written gives
/// -grad h = (eps/g)(a v + b|v|v), so a and b are divided by eps (docs/method.md, section 10).
struct DragLaw {
  double alpha_c = 100.0;
  double beta_c = 1.1;
  bool head_loss = false;
};

inline DragLaw drag_law_of(const PorousRegion& region) {
  return {region.alpha_c, region.beta_c, region.drag_form == DragForm::head_loss};
}

/// Local coefficients of the unified equation at porosity eps.
struct PorousCoefficients {
  double eps = 1.0; // porosity
  double cr = 1.0;  // added-mass (inertia) coefficient Cr = 1 + c (1 - eps)/eps
  double a = 0.0;   // linear drag (1/s)
  double b = 0.0;   // nonlinear drag (1/m)
};

inline PorousCoefficients porous_coefficients(double eps, double d50, const DragLaw& law, double nu,
                                              double added_mass) {
  PorousCoefficients c;
  c.eps = eps;
  if (eps >= 1.0) return c;
  const double e3 = eps * eps * eps;
  c.cr = 1.0 + added_mass * (1.0 - eps) / eps;
  c.a = law.alpha_c * nu * (1.0 - eps) * (1.0 - eps) / (e3 * d50 * d50);
  c.b = law.beta_c * (1.0 - eps) / (e3 * d50);
  if (law.head_loss) {
    c.a /= eps;
    c.b /= eps;
  }
  return c;
}

/// The scene's porosity at any point: sharp (the region's value inside it, 1 outside), and
/// averaged over the kernel, eps_W(x) = int eps(y) W(x - y) dy. The average is what the
/// summation density of particles laid at density eps n_0 measures, so it is the target of the
/// density-invariance term and of the free-surface test whatever profile the momentum equation
/// uses. The average is tabulated on a background grid of spacing dx/2 and interpolated.
template <int Dim> class PorosityField {
public:
  PorosityField(const Scene& scene, const Kernel<Dim>& kernel)
      : regions_(scene.porous), box_(periodic_box<Dim>(scene)), nu_(scene.nu),
        added_mass_(scene.added_mass_coefficient),
        smoothed_(scene.porosity_profile == PorosityProfile::smoothed),
        smoothed_resistance_(scene.porosity_profile == PorosityProfile::smoothed_resistance) {
    if (regions_.empty()) return;
    const double support = kernel.support();
    spacing_ = 0.5 * scene.dx;
    for (int d = 0; d < Dim; ++d) {
      origin_[d] = scene.domain_lo[d] - support;
      count_[d] =
          static_cast<long>(std::ceil((scene.domain_hi[d] + support - origin_[d]) / spacing_)) + 1;
    }
    long total = 1;
    for (int d = 0; d < Dim; ++d)
      total *= count_[d];
    table_.assign(static_cast<std::size_t>(total), 1.0);
    region_.assign(static_cast<std::size_t>(total), -1);
    if (smoothed_resistance_) {
      linear_table_.assign(static_cast<std::size_t>(total), 0.0);
      quadratic_table_.assign(static_cast<std::size_t>(total), 0.0);
      inertia_table_.assign(static_cast<std::size_t>(total), 1.0);
    }
    // Sharp coefficients of each region: eps a, eps b and 1/Cr are what the kernel average of
    // the "smoothed_resistance" profile keeps the integrals of.
    std::vector<PorousCoefficients> sharp;
    for (const auto& r : regions_)
      sharp.push_back(porous_coefficients(r.porosity, r.d50, drag_law_of(r), nu_, added_mass_));

    // Quadrature lattice over the support: spacing dx/4 (2D) or dx/2 (3D), weights W dV.
    const double q = scene.dx / (Dim == 2 ? 4.0 : 2.0);
    const int m = static_cast<int>(std::ceil(support / q));
    std::vector<std::pair<Vec<Dim>, double>> stencil;
    std::array<int, Dim> k;
    k.fill(-m);
    double wsum = 0.0;
    while (true) {
      Vec<Dim> r;
      for (int d = 0; d < Dim; ++d)
        r[d] = k[d] * q;
      const double w = kernel.value(r.norm());
      if (w > 0) {
        stencil.push_back({r, w});
        wsum += w;
      }
      int d = 0;
      while (d < Dim && ++k[d] > m)
        k[d++] = -m;
      if (d == Dim) break;
    }
    // Normalise the discrete weights so that a uniform field averages to itself exactly.
    for (auto& s : stencil)
      s.second /= wsum;

    // With pore-velocity advection the density target is the porosity the pore-water lattice
    // represents; with Darcy-velocity advection there is no pore lattice.
    std::vector<double> lattice_porosity;
    for (const auto& r : regions_)
      lattice_porosity.push_back(scene.mound_advection == MoundAdvection::pore
                                     ? pore_lattice<Dim>(scene, r).porosity(scene.dx)
                                     : r.porosity);

#pragma omp parallel for schedule(dynamic, 64)
    for (long node = 0; node < total; ++node) {
      const Vec<Dim> x = node_position(node);
      double sum = 0.0, lin = 0.0, quad = 0.0, inertia = 0.0;
      std::vector<double> weight(regions_.size(), 0.0);
      for (const auto& [r, w] : stencil) {
        Vec<Dim> y = x + r;
        box_.wrap(y);
        // Beyond the domain (walls) the porosity continues that at the domain's edge: the
        // wall lattice stands in for water at the local pore-water density.
        for (int d = 0; d < Dim; ++d)
          if (!box_.periodic[d]) y[d] = std::clamp(y[d], box_.lo[d], box_.hi[d]);
        const int reg = region_at(y);
        sum += w * (reg >= 0 ? lattice_porosity[reg] : 1.0);
        if (reg >= 0) weight[reg] += w;
        if (smoothed_resistance_) {
          lin += reg >= 0 ? w * sharp[reg].eps * sharp[reg].a : 0.0;
          quad += reg >= 0 ? w * sharp[reg].eps * sharp[reg].b : 0.0;
          inertia += reg >= 0 ? w / sharp[reg].cr : w;
        }
      }
      table_[node] = sum;
      if (smoothed_resistance_) {
        linear_table_[node] = lin;
        quadratic_table_[node] = quad;
        inertia_table_[node] = inertia;
      }
      int best = -1;
      for (std::size_t reg = 0; reg < weight.size(); ++reg)
        if (weight[reg] > 0 && (best < 0 || weight[reg] > weight[best]))
          best = static_cast<int>(reg);
      region_[node] = best;
    }
  }

  bool empty() const {
    return regions_.empty();
  }

  /// The smallest porosity of the scene (1 without porous regions).
  double min_porosity() const {
    double m = 1.0;
    for (const auto& r : regions_)
      m = std::min(m, r.porosity);
    return m;
  }

  /// Index of the porous region containing x, or -1.
  int region_at(const Vec<Dim>& x) const {
    for (std::size_t r = 0; r < regions_.size(); ++r)
      if (region_contains<Dim>(regions_[r].region, x)) return static_cast<int>(r);
    return -1;
  }

  /// Kernel-averaged porosity eps_W(x).
  double averaged(const Vec<Dim>& x) const {
    return interpolate(table_, x);
  }

  /// Target of the density-invariance term and the free-surface test: eps_W(x) times the
  /// calibration factor (1 unless calibrate() was called).
  double density_target(const Vec<Dim>& x) const {
    if (calibration_.empty()) return averaged(x);
    return averaged(x) * interpolate(calibration_, x);
  }

  /// Calibrates the density target near porosity jumps to the initial particle arrangement:
  /// where two particle lattices meet, their summation density is off eps_W n_0 by a few
  /// percent, which the alpha term would otherwise turn into flow in still water. ratio[i] =
  /// n_i / (eps_W,i n_0) of water particle i at t = 0 (use[i] false for the free surface and
  /// its neighbours); each grid node within the support of a jump takes the Shepard mean (kernel
  /// of h/2) of the ratios around it, clamped to [0.8, 1.25]; elsewhere the factor stays 1.
  void calibrate(const std::vector<Vec<Dim>>& x, const std::vector<double>& ratio,
                 const std::vector<std::uint8_t>& use, const Kernel<Dim>& kernel) {
    if (regions_.empty()) return;
    calibration_.assign(table_.size(), 1.0);
    const long total = static_cast<long>(table_.size());
    // Grid nodes near a jump, as query points appended to the particles.
    std::vector<Vec<Dim>> all = x;
    std::vector<long> nodes;
    for (long node = 0; node < total; ++node)
      if (table_[node] < 1.0 - 1e-9) {
        nodes.push_back(node);
        all.push_back(node_position(node));
      }
    // A narrow kernel (h/2): the ratios change over a particle spacing at corners.
    const Kernel<Dim> narrow(kernel.type(), 0.5 * kernel.h());
    CellListSearch<Dim> search(narrow.support(), box_);
    const auto list = search.build(all);
    const std::size_t n = x.size();
#pragma omp parallel for schedule(static)
    for (std::int64_t q = 0; q < static_cast<std::int64_t>(nodes.size()); ++q) {
      const std::size_t me = n + static_cast<std::size_t>(q);
      double wsum = 0.0, sum = 0.0;
      for (std::int64_t k = list.begin(me); k < list.end(me); ++k) {
        const auto j = static_cast<std::size_t>(list.index[k]);
        if (j >= n || !use[j]) continue;
        const double w = narrow.value(box_.separation(all[me], x[j]).norm());
        wsum += w;
        sum += w * ratio[j];
      }
      if (wsum > 0) calibration_[nodes[q]] = std::clamp(sum / wsum, 0.8, 1.25);
    }
  }

private:
  double interpolate(const std::vector<double>& table, Vec<Dim> x) const {
    if (regions_.empty()) return 1.0;
    box_.wrap(x);
    // Multilinear interpolation in the background grid.
    std::array<long, Dim> base;
    Vec<Dim> frac;
    for (int d = 0; d < Dim; ++d) {
      const double u = std::clamp((x[d] - origin_[d]) / spacing_, 0.0, count_[d] - 1.000001);
      base[d] = static_cast<long>(std::floor(u));
      frac[d] = u - base[d];
    }
    double value = 0.0;
    for (int corner = 0; corner < (1 << Dim); ++corner) {
      double w = 1.0;
      long node = 0;
      for (int d = Dim - 1; d >= 0; --d) {
        const int bit = (corner >> d) & 1;
        w *= bit ? frac[d] : 1.0 - frac[d];
        node = node * count_[d] + base[d] + bit;
      }
      value += w * table[node];
    }
    return value;
  }

public:
  /// Coefficients of the momentum equation at x, for the scene's porosity profile.
  PorousCoefficients coefficients(Vec<Dim> x) const {
    if (regions_.empty()) return {};
    box_.wrap(x);
    int reg = region_at(x);
    double eps = reg >= 0 ? regions_[reg].porosity : 1.0;
    if (smoothed_resistance_) {
      // eps a, eps b and 1/Cr averaged over the kernel: the drag and inertia change over the
      // support as the particle crosses a face, and the layer's total resistance, int eps a dx,
      // is the sharp one (a smoothed eps put into a(eps) changes it: 6.5% more flux at dx = 1 cm).
      PorousCoefficients c;
      c.eps = averaged(x);
      if (c.eps >= 1.0) return {};
      c.cr = 1.0 / interpolate(inertia_table_, x);
      c.a = interpolate(linear_table_, x) / c.eps;
      c.b = interpolate(quadratic_table_, x) / c.eps;
      return c;
    }
    if (smoothed_) {
      eps = averaged(x);
      if (reg < 0) reg = nearest_node_region(x);
    }
    if (reg < 0 || eps >= 1.0) return {};
    const auto& pr = regions_[reg];
    return porous_coefficients(eps, pr.d50, drag_law_of(pr), nu_, added_mass_);
  }

private:
  Vec<Dim> node_position(long node) const {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) {
      x[d] = origin_[d] + (node % count_[d]) * spacing_;
      node /= count_[d];
    }
    return x;
  }

  int nearest_node_region(const Vec<Dim>& x) const {
    long node = 0;
    for (int d = Dim - 1; d >= 0; --d) {
      const long k = std::lround(std::clamp((x[d] - origin_[d]) / spacing_, 0.0, count_[d] - 1.0));
      node = node * count_[d] + k;
    }
    return region_[node];
  }

  std::vector<PorousRegion> regions_;
  PeriodicBox<Dim> box_;
  double nu_, added_mass_;
  bool smoothed_, smoothed_resistance_;
  double spacing_ = 1.0;
  Vec<Dim> origin_ = Vec<Dim>::Zero();
  std::array<long, Dim> count_{};
  std::vector<double> table_, calibration_;
  std::vector<double> linear_table_, quadratic_table_, inertia_table_; // eps a, eps b, 1/Cr
  std::vector<int> region_;
};

} // namespace seep
