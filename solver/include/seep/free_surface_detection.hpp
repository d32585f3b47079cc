// Free-surface tests: which water particles carry the Dirichlet condition P = P_s. One class per
// test, chosen by solver.surface_detection (docs/method.md, section 3).
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/sph_operators.hpp"

#include <Eigen/Eigenvalues>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace seep {

/// What a surface test reads: the neighbors and pair kernel data of the step's geometry, the
/// particles' types, number densities n_i and density targets (n_i / n_0 of a full support).
template <int Dim> struct SurfaceGeometry {
  const ParticleStore<Dim>& particles;
  const NeighborList& list;
  const PairData<Dim>& pairs;
  std::span<const double> number_density; // n_i
  std::span<const double> target;         // n_i / n_0 of i's full support
  std::span<const double> lattice;        // each particle's lattice density share (eps_W or 1)
  double n0;                              // the lattice's number density
  const Kernel<Dim>& kernel;
};

/// Water mirrored across the walled faces of the domain: where a support reaches a face, the
/// images of the water stand in for the face's wall particles, so that a wall counts as filled
/// only where it stands in for water (not above a water line). Solid bodies inside the domain
/// are not mirrored: their particles count as they are.
template <int Dim> class WallMirror {
public:
  WallMirror(WallFaces<Dim> faces, double reach, PeriodicBox<Dim> box)
      : f_(faces), reach_(reach), box_(box) {}

  /// Visits i's support with the walled faces mirrored: pair(k) for each neighbor entry that
  /// counts (a face's wall particles are left out where the water is mirrored instead), and
  /// image(j, r, d) for each image of i itself and of its water neighbors j within the reach
  /// (r = x_i - image, d = |r|).
  template <class Pair, class Image>
  void visit(const ParticleStore<Dim>& p, const NeighborList& list, std::int64_t i, Pair&& pair,
             Image&& image) const {
    const Near n = near(p.position[i]);
    if (n.count > 0)
      images(n, p.position[i], p.position[i], [&](auto& r, double d) { image(i, r, d); });
    for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
      const auto j = list.index[k];
      const bool water = p.type[j] == ParticleType::fluid;
      if (n.count > 0 && !water && f_.beyond(p.position[j])) continue; // mirrored instead
      pair(k);
      // Mirrored from j's minimum image beside i: across a periodic direction its stored
      // position is a box length away, and the image would fall out of the reach.
      if (water && n.count > 0)
        images(n, p.position[i], box_.nearest_image(p.position[i], p.position[j]),
               [&](auto& r, double d) { image(j, r, d); });
    }
  }

private:
  // The walled faces within the reach of x (their wall particles may be, and the images of
  // water beside x): (direction, the face's coordinate).
  struct Near {
    std::array<std::pair<int, double>, 2 * Dim> face{};
    int count = 0;
  };
  Near near(const Vec<Dim>& x) const {
    Near n;
    for (int d = 0; d < Dim; ++d)
      for (int side = 0; side < 2; ++side) {
        const double at = side ? f_.hi[d] : f_.lo[d];
        if (f_.walled[d][side] && std::abs(x[d] - at) < reach_) n.face[n.count++] = {d, at};
      }
    return n;
  }

  // Calls f(r, d) for each image of x_j (across one near face, or several at a corner) within
  // the reach of x_i, r = x_i - image, d = |r|.
  template <class F>
  void images(const Near& n, const Vec<Dim>& xi, const Vec<Dim>& xj, F&& f) const {
    for (int set = 1; set < (1 << n.count); ++set) {
      Vec<Dim> image = xj;
      for (int k = 0; k < n.count; ++k)
        if (set & (1 << k)) image[n.face[k].first] = 2 * n.face[k].second - image[n.face[k].first];
      const Vec<Dim> r = xi - image;
      const double d = r.norm();
      if (d > 0 && d < reach_) f(r, d);
    }
  }

  WallFaces<Dim> f_;
  double reach_;
  PeriodicBox<Dim> box_;
};

template <int Dim> class FreeSurfaceTest {
public:
  virtual ~FreeSurfaceTest() = default;
  /// Sets open[i] for water particles (1: free surface); leaves boundary particles alone.
  virtual void detect(const SurfaceGeometry<Dim>& g, std::vector<std::uint8_t>& open) const = 0;
};

/// The paper's: n_i / n_0 < beta. A sparse support reads as surface, so a first row lifted off
/// the floor under a deep column (n_i / n_0 ~ 0.95) is flagged.
template <int Dim> class NumberDensityTest final : public FreeSurfaceTest<Dim> {
public:
  explicit NumberDensityTest(double beta) : beta_(beta) {}
  void detect(const SurfaceGeometry<Dim>& g, std::vector<std::uint8_t>& open) const override {
    const auto n = static_cast<std::int64_t>(g.particles.size());
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < n; ++i)
      if (g.particles.type[i] == ParticleType::fluid)
        open[i] = g.number_density[i] / (g.target[i] * g.n0) < beta_;
  }

private:
  double beta_;
};

/// div r_i = -sum_j V_j r_ij . grad W_ij (lattice volumes) below `threshold` (Lee et al. 2008;
/// Lind et al. 2012: 1.5 of 2 in 2D). It reads the support's lopsidedness, not its density.
/// Next to a walled face of the domain the wall counts as filled only where it stands in for
/// water: the face's wall particles are left out and the water in the support is mirrored
/// across the face (and across both faces at a corner). Counted as filled, the dry wall above a
/// water line made the water's corner there read 3/4 of the lattice's value, on Lind's
/// threshold; unflagged, its row pulled it down and still water moved (0.009 m/s in 6 s at
/// H/20, verification/free_surface). Solid bodies inside the domain still count as filled.
template <int Dim> class PositionDivergenceTest final : public FreeSurfaceTest<Dim> {
public:
  PositionDivergenceTest(double threshold, WallMirror<Dim> mirror)
      : threshold_(threshold), mirror_(mirror) {}
  void detect(const SurfaceGeometry<Dim>& g, std::vector<std::uint8_t>& open) const override {
    const auto n = static_cast<std::int64_t>(g.particles.size());
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < n; ++i) {
      if (g.particles.type[i] != ParticleType::fluid) continue;
      double div_r = 0.0;
      mirror_.visit(
          g.particles, g.list, i,
          [&](std::int64_t k) {
            // r . grad W = W'/|r| |r|^2
            div_r -= g.pairs.slope[k] * g.pairs.r(i, k).squaredNorm();
          },
          [&](std::int64_t, const Vec<Dim>&, double d) { div_r -= d * g.kernel.derivative(d); });
      open[i] = div_r / (g.target[i] * g.n0) < threshold_;
    }
  }

private:
  double threshold_;
  WallMirror<Dim> mirror_;
};

/// Marrone et al. (2010, J. Comput. Phys. 229): lambda_i, the least eigenvalue of
/// M_i = -sum_j V_j r_ij (x) grad W_ij (the identity on a full lattice, after dividing by the
/// lattice's value), sorts the water: lambda <= 0.2 is surface (splash, a thin jet), lambda >
/// 0.75 interior, and in between the umbrella-shaped region along the normal n_i = -M_i^-1 grad
/// C_i / |.| decides: a neighbor j (water or wall) with |x_ji| >= sqrt(2) h and |x_j - T| < h,
/// T = x_i + h n_i, or with |x_ji| < sqrt(2) h and |n.x_jT| + |t.x_jT| < h (t the tangent; in
/// 3D the distance from the axis; a cone of half-angle 45 degrees at x_i), occupies it; an empty
/// region is a free surface. The corner of the water at a wall's water line is flagged: the region
/// above and beside it holds neither water nor wall.
template <int Dim> class ScanRegionTest final : public FreeSurfaceTest<Dim> {
public:
  explicit ScanRegionTest(double lattice_divergence) : lattice_(lattice_divergence / Dim) {}
  void detect(const SurfaceGeometry<Dim>& g, std::vector<std::uint8_t>& open) const override {
    const auto n = static_cast<std::int64_t>(g.particles.size());
    const double h = g.kernel.h(), far = std::sqrt(2.0) * h;
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < n; ++i) {
      if (g.particles.type[i] != ParticleType::fluid) continue;
      Mat<Dim> M = Mat<Dim>::Zero();
      Vec<Dim> grad_c = Vec<Dim>::Zero();
      for (std::int64_t k = g.list.begin(i); k < g.list.end(i); ++k) {
        const double v = 1.0 / (g.lattice[g.list.index[k]] * g.n0);
        const Vec<Dim> r = g.pairs.r(i, k), grad = r * g.pairs.slope[k];
        M -= v * r * grad.transpose();
        grad_c += v * grad;
      }
      M /= lattice_ * g.target[i] / g.lattice[i];
      Eigen::SelfAdjointEigenSolver<Mat<Dim>> eig;
      eig.computeDirect(M, Eigen::EigenvaluesOnly);
      const double lambda = eig.eigenvalues()[0];
      if (lambda <= 0.2) {
        open[i] = 1;
        continue;
      }
      if (lambda > 0.75) {
        open[i] = 0;
        continue;
      }
      Vec<Dim> normal = -M.inverse() * grad_c;
      if (!(normal.norm() > 0)) {
        open[i] = 0;
        continue;
      }
      normal.normalize();
      const Vec<Dim> T = h * normal; // relative to x_i
      bool occupied = false;
      for (std::int64_t k = g.list.begin(i); k < g.list.end(i) && !occupied; ++k) {
        const Vec<Dim> x = -g.pairs.r(i, k); // x_j - x_i
        const double d = x.norm();
        if (d == 0.0) continue;
        const Vec<Dim> y = x - T;
        if (d >= far) {
          occupied = y.norm() < h;
        } else {
          const double along = normal.dot(y);
          occupied = std::abs(along) + (y - along * normal).norm() < h;
        }
      }
      open[i] = !occupied;
    }
  }

private:
  double lattice_; // a full lattice's M_i = lattice_ I
};

} // namespace seep
