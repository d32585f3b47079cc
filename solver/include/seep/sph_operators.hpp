// SPH operators of docs/method.md section 2 on precomputed pair data: summation density,
// difference and symmetric gradients (with optional kernel-gradient correction), divergence,
// and the Morris (1997) Laplacian; for disordered particles a corrected divergence and a
// least-squares (LSMPS) Laplacian, exact for linear and quadratic fields respectively.
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace seep {

/// Kernel data for every neighbor entry k of a NeighborList (k indexes list.index):
/// r = x_i - x_j (minimum image), W_ij and grad_i W_ij.
template <int Dim> class PairData {
public:
  PairData() = default;
  // A copy would read the original's list; a move keeps the list's buffer, as the list's own
  // move does.
  PairData(const PairData&) = delete;
  PairData& operator=(const PairData&) = delete;
  PairData(PairData&&) noexcept = default;
  PairData& operator=(PairData&&) noexcept = default;

  /// W'(|r|) / |r| (0 at |r| = 0): grad W = r W'/|r| is formed where it is read, not stored.
  std::vector<double> slope;

  /// r_ij = x_i - x_j (minimum image) of entry k of particle i's list, from the positions the
  /// pairs were computed at. Formed where it is read, not stored: the pairs were the largest
  /// part of a run's memory (a pair kept 4 numbers in 2D, 5 in 3D; now 2), and the positions
  /// it reads stay in cache where the stored separations streamed from memory.
  Vec<Dim> r(std::int64_t i, std::int64_t k) const {
    return box_.separation(x_[static_cast<std::size_t>(i)], x_[static_cast<std::size_t>(j_[k])]);
  }
  Vec<Dim> grad_w(std::int64_t i, std::int64_t k) const { return r(i, k) * slope[k]; }
  double distance(std::int64_t i, std::int64_t k) const { return r(i, k).norm(); }
  /// W_ij of entry k, formed where it is read, as r is: a stored W took 8 bytes a pair (in 3D,
  /// 54 pairs a particle, a sixth of a run's peak memory), and the few sums that read it are
  /// not slower for the square root and the polynomial (docs/performance.md).
  double w(std::int64_t i, std::int64_t k) const { return w_at(i, k, distance(i, k)); }
  /// W_ij of entry k at its distance d (where d is at hand).
  double w_at(std::int64_t i, std::int64_t k, double d) const {
    // At the kernel's own h, its one-length form: the same number, without two divisions.
    return h_.empty() ? kernel_->value(d) : kernel_->value(d, smoothing(i, k));
  }

  /// With per-particle smoothing lengths h (variable resolution), each pair uses
  /// h_ij = (h_i + h_j)/2, which keeps W_ij = W_ji; empty h: the kernel's own h. The pairs
  /// read list's entries until they are computed again: list must outlive them unchanged.
  /// row(i, d), where given, is called after particle i's pairs with d[k - list.begin(i)]
  /// the distance of its entry k: the sums that read only W and the distance are formed in
  /// the same pass (a pass of their own formed r and its root again for every pair).
  template <class Row = std::nullptr_t>
  void compute(const NeighborList& list, const std::vector<Vec<Dim>>& x,
               const PeriodicBox<Dim>& box, const Kernel<Dim>& kernel,
               std::span<const double> h = {}, Row&& row = nullptr) {
    const std::size_t m = list.index.size();
    x_ = x;
    box_ = box;
    j_ = list.index.data();
    kernel_ = kernel;
    h_.assign(h.begin(), h.end());
    // The pair count drifts from step to step. Grown by a few entries, resize doubled the
    // capacity and copied the old values beside the new (in 3D at 390k, 168 MB more of the
    // run's peak); every value is recomputed, so the old go first, and 5% is kept in hand
    // (reserved, not touched: no resident memory).
    if (m > slope.capacity()) {
      std::vector<double>().swap(slope);
      slope.reserve(m + m / 20);
    }
    slope.resize(m);
    constexpr bool rows = !std::is_same_v<std::decay_t<Row>, std::nullptr_t>;
#pragma omp parallel
    {
      std::vector<double> d; // this thread's distances of one list (rows only)
#pragma omp for schedule(static, kParticleChunk)
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(list.size()); ++i) {
        const std::int64_t begin = list.begin(i);
        if constexpr (rows) d.resize(static_cast<std::size_t>(list.end(i) - begin));
        for (std::int64_t k = begin; k < list.end(i); ++k) {
          const double distance = r(i, k).norm();
          const double dw = h_.empty() ? kernel.derivative(distance)
                                       : kernel.derivative(distance, smoothing(i, k));
          slope[k] = distance > 0 ? dw / distance : 0.0;
          if constexpr (rows) d[static_cast<std::size_t>(k - begin)] = distance;
        }
        if constexpr (rows) row(i, std::span<const double>(d));
      }
    }
  }

private:
  /// h_ij = (h_i + h_j) / 2 of entry k, with per-particle lengths (h_ not empty; at the
  /// kernel's own h the callers use its one-length forms).
  double smoothing(std::int64_t i, std::int64_t k) const {
    return 0.5 * (h_[static_cast<std::size_t>(i)] + h_[static_cast<std::size_t>(j_[k])]);
  }

  std::vector<Vec<Dim>> x_;
  PeriodicBox<Dim> box_;
  const std::int32_t* j_ = nullptr; // the list's entries
  std::optional<Kernel<Dim>> kernel_;
  std::vector<double> h_; // per-particle smoothing lengths, or empty
};

/// Number density n_i = sum_j W_ij (including i itself).
template <int Dim>
std::vector<double> number_density(const NeighborList& list, const PairData<Dim>& pairs,
                                   const Kernel<Dim>& kernel) {
  std::vector<double> n(list.size());
  const double w0 = kernel.value(0.0);
#pragma omp parallel for schedule(static, kParticleChunk)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(list.size()); ++i) {
    double s = w0;
    for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
      s += pairs.w(i, k);
    n[i] = s;
  }
  return n;
}

/// Kernel-gradient correction matrices L_i = [sum_j V_j grad W_ij (x_j - x_i)^T]^{-1}, which
/// make the difference gradient exact for linear fields (Bonet & Lok 1999). Where the moment
/// matrix is near singular (isolated particles) L_i = I, the uncorrected operator.
/// L_i over the neighbors that `counts(j)` admits (all by default).
template <int Dim, class Admit = decltype([](std::int64_t) { return true; })>
Mat<Dim> gradient_correction_at(std::int64_t i, const NeighborList& list,
                                const PairData<Dim>& pairs, std::span<const double> volume,
                                Admit counts = {}) {
  // The moment matrix -sum_j V_j W'/|r| r r^T is symmetric: in 3D its upper triangle is
  // summed (6 products a pair instead of 9) and mirrored, 4.6 ms less in the 40k step. (In 2D
  // the whole 2 x 2, two packed products, was faster than three single ones.)
  Mat<Dim> m = Mat<Dim>::Zero();
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
    if (counts(list.index[k])) {
      const Vec<Dim> r = pairs.r(i, k); // formed once: the pairs do not store it
      const Vec<Dim> g = (volume[list.index[k]] * pairs.slope[k]) * r;
      if constexpr (Dim == 3) {
        for (int a = 0; a < Dim; ++a)
          for (int b = a; b < Dim; ++b)
            m(a, b) -= g[a] * r[b];
      } else {
        m -= g * r.transpose();
      }
    }
  if constexpr (Dim == 3)
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < a; ++b)
        m(a, b) = m(b, a);
  const double det = m.determinant();
  return (std::abs(det) > 1e-3) ? Mat<Dim>(m.inverse()) : Mat<Dim>::Identity();
}

template <int Dim>
std::vector<Mat<Dim>> gradient_correction(const NeighborList& list, const PairData<Dim>& pairs,
                                          std::span<const double> volume) {
  std::vector<Mat<Dim>> L(list.size());
#pragma omp parallel for schedule(static, kParticleChunk)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(list.size()); ++i)
    L[i] = gradient_correction_at(i, list, pairs, volume);
  return L;
}

/// The difference gradient's sum, sum_j V_j (f_j - f_i) grad W_ij, with f_j = f_of(k) the value
/// pair k reads (the stepper's wall model stands in for a boundary neighbor's).
template <int Dim, class NeighborValue>
Vec<Dim> difference_gradient_sum(std::int64_t i, const NeighborList& list,
                                 const PairData<Dim>& pairs, std::span<const double> volume,
                                 double f_i, NeighborValue f_of) {
  Vec<Dim> g = Vec<Dim>::Zero();
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
    g += volume[list.index[k]] * (f_of(k) - f_i) * pairs.grad_w(i, k);
  return g;
}

/// Difference gradient sum_j V_j (f_j - f_i) grad W_ij, corrected by L_i when given.
template <int Dim>
Vec<Dim> gradient_difference(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                             std::span<const double> volume, std::span<const double> f,
                             const Mat<Dim>* L = nullptr) {
  const Vec<Dim> g = difference_gradient_sum(i, list, pairs, volume, f[i],
                                             [&](std::int64_t k) { return f[list.index[k]]; });
  return L ? Vec<Dim>(*L * g) : g;
}

/// The symmetric gradient rho_i sum_j m_j (f_i/rho_i^2 + f_j/rho_j^2) grad W_ij with
/// (f_j, rho_j) = sample_of(k) what pair k reads (as in difference_gradient_sum).
template <int Dim, class NeighborSample>
Vec<Dim> symmetric_gradient_sum(std::int64_t i, const NeighborList& list,
                                const PairData<Dim>& pairs, std::span<const double> mass,
                                double f_i, double rho_i, NeighborSample sample_of) {
  Vec<Dim> g = Vec<Dim>::Zero();
  const double ai = f_i / (rho_i * rho_i);
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
    const auto [f_j, rho_j] = sample_of(k);
    g += mass[list.index[k]] * (ai + f_j / (rho_j * rho_j)) * pairs.grad_w(i, k);
  }
  return rho_i * g;
}

/// Symmetric gradient rho_i sum_j m_j (f_i/rho_i^2 + f_j/rho_j^2) grad W_ij (paper eq. 12).
template <int Dim>
Vec<Dim> gradient_symmetric(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                            std::span<const double> mass, std::span<const double> rho,
                            std::span<const double> f) {
  return symmetric_gradient_sum(i, list, pairs, mass, f[i], rho[i], [&](std::int64_t k) {
    const auto j = list.index[k];
    return std::pair{f[j], rho[j]};
  });
}

/// Divergence sum_j V_j (v_j - v_i) . grad W_ij, i.e. (1/rho_i) sum_j m_j v_ji . grad W_ij
/// with V_j = m_j / rho_j.
template <int Dim>
double divergence(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                  std::span<const double> volume, std::span<const Vec<Dim>> v) {
  double s = 0.0;
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
    const auto j = list.index[k];
    s += volume[j] * (v[j] - v[i]).dot(pairs.grad_w(i, k));
  }
  return s;
}

/// Morris (1997) Laplacian weight: the pair coefficient w_ij >= 0 with
/// lap f_i = -sum_j V_j w_ij (f_i - f_j), w_ij = -2 r.gradW / (r^2 + eta^2), eta = 0.1 h.
/// (r . grad W = |r|^2 W'/|r|: the squared distance alone, without a square root.)
inline double morris_weight(double slope, double r2, double eta2) {
  return -2.0 * slope * r2 / (r2 + eta2);
}
template <int Dim>
inline double laplacian_weight(const PairData<Dim>& pairs, std::int64_t i, std::int64_t k,
                               double eta2) {
  return morris_weight(pairs.slope[k], pairs.r(i, k).squaredNorm(), eta2);
}

/// Morris Laplacian of a scalar field.
template <int Dim>
double laplacian(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                 std::span<const double> volume, std::span<const double> f, double eta2) {
  double s = 0.0;
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
    const auto j = list.index[k];
    s -= volume[j] * laplacian_weight(pairs, i, k, eta2) * (f[i] - f[j]);
  }
  return s;
}

/// Morris Laplacian of a vector field.
template <int Dim>
Vec<Dim> laplacian(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                   std::span<const double> volume, std::span<const Vec<Dim>> f, double eta2) {
  Vec<Dim> s = Vec<Dim>::Zero();
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
    const auto j = list.index[k];
    s -= volume[j] * laplacian_weight(pairs, i, k, eta2) * (f[i] - f[j]);
  }
  return s;
}

/// Smagorinsky eddy viscosity nu_T = (Cs dx)^2 |S|, |S| = sqrt(2 S:S), with the strain rate S
/// from the corrected velocity gradient (exact for linear velocity fields).
/// The velocity gradient's difference sum G(d, e) = sum_j V_j dW_ij/dx_d (v_j - v_i)_e over
/// the neighbors that `counts(j)` admits (all by default); L_i G is d v_e / d x_d, exact for
/// linear fields when L_i is taken over the same neighbors.
template <int Dim, class Admit = decltype([](std::int64_t) { return true; })>
Mat<Dim> velocity_gradient_sum(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                               std::span<const double> volume, std::span<const Vec<Dim>> v,
                               Admit counts = {}) {
  Mat<Dim> g = Mat<Dim>::Zero();
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
    const auto j = list.index[k];
    if (counts(j)) g += volume[j] * pairs.grad_w(i, k) * (v[j] - v[i]).transpose();
  }
  return g;
}

template <int Dim>
std::vector<double> smagorinsky_viscosity(const NeighborList& list, const PairData<Dim>& pairs,
                                          std::span<const double> volume,
                                          std::span<const Vec<Dim>> v,
                                          const std::vector<Mat<Dim>>& L, double length) {
  std::vector<double> nu_t(list.size());
#pragma omp parallel for schedule(static, kParticleChunk)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(list.size()); ++i) {
    const Mat<Dim> grad = L[i] * velocity_gradient_sum(i, list, pairs, volume, v);
    const Mat<Dim> strain = 0.5 * (grad + grad.transpose());
    nu_t[i] = length * length * std::sqrt(2.0 * strain.squaredNorm());
  }
  return nu_t;
}

/// Divergence with the kernel-gradient correction, sum_j V_j (v_j - v_i) . (L_i grad W_ij):
/// the trace of the corrected velocity gradient, exact for linear fields on any arrangement
/// where L_i is well defined (gradient_correction).
template <int Dim>
double divergence_corrected(std::int64_t i, const NeighborList& list, const PairData<Dim>& pairs,
                            std::span<const double> volume, std::span<const Vec<Dim>> v,
                            const Mat<Dim>& L) {
  return (L * velocity_gradient_sum(i, list, pairs, volume, v)).trace();
}

/// Unknowns of the quadratic least-squares fit: Dim gradient and Dim (Dim + 1) / 2 Hessian
/// entries (5 in 2D, 9 in 3D).
template <int Dim> inline constexpr int quadratic_fit_size = Dim + Dim*(Dim + 1) / 2;

template <int Dim> using QuadraticBasis = Eigen::Matrix<double, quadratic_fit_size<Dim>, 1>;

/// Monomials of the fit at an offset d: d_a, then d_a^2 / 2, then d_a d_b (a < b), so that
/// f(x + d) - f(x) = c . p(d) with c = (grad f, H_aa, H_ab) for a quadratic f.
template <int Dim> QuadraticBasis<Dim> quadratic_monomials(const Vec<Dim>& d) {
  QuadraticBasis<Dim> p;
  int m = 0;
  for (int a = 0; a < Dim; ++a)
    p[m++] = d[a];
  for (int a = 0; a < Dim; ++a)
    p[m++] = 0.5 * d[a] * d[a];
  for (int a = 0; a < Dim; ++a)
    for (int b = a + 1; b < Dim; ++b)
      p[m++] = d[a] * d[b];
  return p;
}

/// Least-squares Laplacian weights (LSMPS, Tamai & Koshizuka 2014): for every neighbor entry k
/// of list, a_k with lap f_i = sum_k a_k (f_j - f_i). At each particle the quadratic
/// f_j - f_i = g . r + 1/2 r^T H r (r = x_j - x_i) is fitted to its neighbors with weights W_ij
/// and the Laplacian is trace(H): exact for quadratic fields on any arrangement where the fit
/// is well posed; the cubic remainder leaves O(h) on disordered particles, O(h^2) on symmetric
/// lattices (there it enters only the gradient part of the fit). Offsets are scaled by the
/// farthest neighbor for conditioning. Where the weighted moment matrix is singular or
/// ill-conditioned (fewer than quadratic_fit_size<Dim> well-spread neighbors) the weights of
/// that particle are NaN: its Laplacian is NaN, never a silent wrong value.
template <int Dim>
std::vector<double> least_squares_laplacian_weights(const NeighborList& list,
                                                    const PairData<Dim>& pairs) {
  constexpr int N = quadratic_fit_size<Dim>;
  using Moment = Eigen::Matrix<double, N, N>;
  std::vector<double> a(list.index.size());
#pragma omp parallel for schedule(static, kParticleChunk)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(list.size()); ++i) {
    double s = 0.0;
    for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
      s = std::max(s, pairs.distance(i, k));
    Moment m = Moment::Zero();
    for (std::int64_t k = list.begin(i); k < list.end(i); ++k) {
      const QuadraticBasis<Dim> p = quadratic_monomials<Dim>(-pairs.r(i, k) / s);
      m += pairs.w(i, k) * p * p.transpose();
    }
    // trace(H) = e . c with e selecting H_aa; c = m^{-1} sum_k W_k p_k (f_j - f_i) (scaled), so
    // a_k = W_k (m^{-1} e) . p_k / s^2 (m is symmetric).
    QuadraticBasis<Dim> e = QuadraticBasis<Dim>::Zero();
    e.template segment<Dim>(Dim).setOnes();
    // Cholesky: m is a weighted Gram matrix, positive definite when the fit is well posed.
    const Eigen::LLT<Moment> llt(m);
    // Ill-conditioned: the factor's diagonal spans over 1e6 (its squares, the pivots, 1e12).
    const auto pivots = llt.matrixLLT().diagonal();
    const bool ok =
        s > 0 && llt.info() == Eigen::Success && pivots.minCoeff() > 1e-6 * pivots.maxCoeff();
    const QuadraticBasis<Dim> z =
        ok ? QuadraticBasis<Dim>(llt.solve(e) / (s * s)) : QuadraticBasis<Dim>::Zero();
    for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
      a[k] = ok ? pairs.w(i, k) * z.dot(quadratic_monomials<Dim>(-pairs.r(i, k) / s))
                : std::numeric_limits<double>::quiet_NaN();
  }
  return a;
}

/// Least-squares Laplacian of a scalar field from least_squares_laplacian_weights; NaN where
/// the fit was ill posed (including particles without neighbors).
inline double laplacian_least_squares(std::int64_t i, const NeighborList& list,
                                      std::span<const double> weights, std::span<const double> f) {
  if (list.begin(i) == list.end(i)) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
    s += weights[k] * (f[list.index[k]] - f[i]);
  return s;
}

} // namespace seep
