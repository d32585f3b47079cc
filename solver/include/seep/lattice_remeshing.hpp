// Remeshing onto the initial lattice (remeshed SPH, Chaniotis, Poulikakos & Koumoutsakos 2002):
// every few steps the particles are put back on their starting lattice and their velocity and
// pressure are interpolated there by a kernel-weighted quadratic least-squares fit. For flows
// that fill a periodic box (no free surface, no walls), where the flow's strain would otherwise
// pull the lattice into lines along the unstable directions of its stagnation points, which
// Fickian shifting does not undo (docs/method.md, section 11).
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"

#include <Eigen/Dense>

#include <cstdint>
#include <utility>
#include <vector>

namespace seep {

template <int Dim> class LatticeRemesher {
public:
  /// lattice: the sites (the initial fluid positions); the search reaches one kernel support.
  LatticeRemesher(std::vector<Vec<Dim>> lattice, const Kernel<Dim>& kernel,
                  const PeriodicBox<Dim>& box)
      : lattice_(std::move(lattice)), kernel_(kernel), search_(kernel.support(), box) {}

  std::size_t sites() const { return lattice_.size(); }

  /// Moves every fluid particle to a lattice site and sets its velocity and pressure (and the
  /// per-particle vector field `carried`, if given: a stepper's history) to the fit of the
  /// particles' values there. The fit is exact for quadratic fields, so a remesh
  /// smooths the velocity by O(h^4) only (measured: interval 1 step costs 2% in the Taylor-Green
  /// vortex at nx = 25; 5 steps 0.35%). The store must hold one fluid particle per site.
  void remesh(ParticleStore<Dim>& p, std::vector<Vec<Dim>>* carried = nullptr) {
    const std::size_t n = p.size(), m = lattice_.size();
    std::vector<Vec<Dim>> points(lattice_);
    points.insert(points.end(), p.position.begin(), p.position.end());
    const NeighborList list = search_.build(points);
    const bool carry = carried && carried->size() == n;
    const int columns = Dim + 1 + (carry ? Dim : 0);
    Eigen::MatrixXd fitted(m, columns);
    const double h = kernel_.h();
#pragma omp parallel for schedule(static)
    for (std::int64_t s = 0; s < static_cast<std::int64_t>(m); ++s) {
      Basis moments = Basis::Zero();
      Eigen::Matrix<double, size, Eigen::Dynamic> rhs =
          Eigen::Matrix<double, size, Eigen::Dynamic>::Zero(size, columns);
      Eigen::RowVectorXd values(columns);
      for (std::int64_t k = list.begin(s); k < list.end(s); ++k) {
        const std::int64_t q = list.index[k];
        if (q < static_cast<std::int64_t>(m)) continue; // another site
        const std::size_t j = static_cast<std::size_t>(q) - m;
        if (p.type[j] != ParticleType::fluid) continue;
        const Vec<Dim> r = search_.box().separation(p.position[j], lattice_[s]);
        const double w = kernel_.value(r.norm());
        const Column b = monomials(r / h);
        moments += w * b * b.transpose();
        values.head<Dim>() = p.velocity[j].transpose();
        values[Dim] = p.pressure[j];
        if (carry) values.tail<Dim>() = (*carried)[j].transpose();
        rhs += w * b * values;
      }
      fitted.row(s) = moments.ldlt().solve(rhs).row(0);
    }
    std::size_t s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      p.position[i] = lattice_[s];
      p.velocity[i] = fitted.row(s).head<Dim>().transpose();
      p.pressure[i] = fitted(s, Dim);
      if (carry) (*carried)[i] = fitted.row(s).tail<Dim>().transpose();
      ++s;
    }
  }

private:
  // 1, x_d, x_d x_e (d <= e): the complete quadratic basis.
  static constexpr int size = 1 + Dim + Dim * (Dim + 1) / 2;
  using Column = Eigen::Matrix<double, size, 1>;
  using Basis = Eigen::Matrix<double, size, size>;

  static Column monomials(const Vec<Dim>& r) {
    Column b;
    int k = 0;
    b[k++] = 1.0;
    for (int d = 0; d < Dim; ++d)
      b[k++] = r[d];
    for (int d = 0; d < Dim; ++d)
      for (int e = d; e < Dim; ++e)
        b[k++] = r[d] * r[e];
    return b;
  }

  std::vector<Vec<Dim>> lattice_;
  Kernel<Dim> kernel_;
  CellListSearch<Dim> search_;
};

} // namespace seep
