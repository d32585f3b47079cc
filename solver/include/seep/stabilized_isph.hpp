// The stabilized ISPH step of Asai et al. (2012): predictor, pressure Poisson equation with the
// relaxed density-invariance source (alpha), corrector, move. docs/method.md states every term.
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/ppe_solvers.hpp"
#include "seep/sph_operators.hpp"

#include <Eigen/SparseCore>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

namespace seep {

template <int Dim> struct IsphSettings {
  double rho0 = 1000.0;
  double nu = 1e-6;
  Vec<Dim> gravity = Vec<Dim>::Zero();
  double alpha = 0.01; // density-invariance relaxation
  double beta = 0.95;  // free surface: n_i / n_0 < beta
  double dx = 0.01;
  double n0 = 1.0;                // lattice number density
  bool corrected_gradient = true; // kernel-gradient-corrected difference form for grad P
  bool smagorinsky = false;
  double smagorinsky_cs = 0.12;
  bool shifting = false;             // Fickian shifting (Lind et al. 2012)
  double shifting_coefficient = 0.5; // D = coefficient * h^2
};

/// Seconds spent in each part of the step, accumulated over the run.
struct StepTimings {
  double neighbors = 0, kernel_pairs = 0, ppe_assembly = 0, ppe_solve = 0, update = 0;
  double total() const { return neighbors + kernel_pairs + ppe_assembly + ppe_solve + update; }
};

struct StepReport {
  int ppe_unknowns = 0;
  int ppe_iterations = 0;
  double ppe_residual = 0.0;
  int surface_particles = 0;
};

template <int Dim> class StabilizedIsph {
public:
  StabilizedIsph(IsphSettings<Dim> settings, Kernel<Dim> kernel, PeriodicBox<Dim> box,
                 std::unique_ptr<PpeSolver> solver)
      : s_(settings), kernel_(kernel), search_(kernel.support(), box), solver_(std::move(solver)),
        eta2_(0.01 * kernel.h() * kernel.h()) {}

  /// Neighbors, pair kernel data, densities and free-surface flags at the current positions.
  /// step() calls it first; callers may call it to inspect the state before the first step.
  void update_geometry(ParticleStore<Dim>& p) {
    auto t0 = clock::now();
    list_ = search_.build(p.position);
    auto t1 = clock::now();
    pairs_.compute(list_, p.position, search_.box(), kernel_);
    n_ = number_density(list_, pairs_, kernel_);
    const std::size_t n = p.size();
    volume_.resize(n);
    surface_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      p.density[i] = p.mass[i] * n_[i];
      const bool fluid = p.type[i] == ParticleType::fluid;
      // Boundary particles keep their lattice volume: their own support is cut off outside.
      volume_[i] = fluid ? p.mass[i] / p.density[i] : 1.0 / s_.n0;
      surface_[i] = fluid && (n_[i] / s_.n0 < s_.beta);
    }
    timings_.neighbors += seconds(t0, t1);
    timings_.kernel_pairs += seconds(t1, clock::now());
  }

  StepReport step(ParticleStore<Dim>& p, double dt) {
    update_geometry(p);
    const std::size_t n = p.size();
    auto t0 = clock::now();

    // 1. Predictor: v* = v + dt (g + div(nu grad v)); boundary particles are fixed (v = 0).
    std::vector<double> nu(n, s_.nu);
    if (s_.smagorinsky) {
      const auto L = gradient_correction(list_, pairs_, volume_);
      const auto nu_t =
          smagorinsky_viscosity(list_, pairs_, volume_, std::span<const Vec<Dim>>(p.velocity), L,
                                s_.smagorinsky_cs * s_.dx);
      for (std::size_t i = 0; i < n; ++i)
        if (p.type[i] == ParticleType::fluid) nu[i] += nu_t[i];
    }
    vstar_.assign(n, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      Vec<Dim> visc = Vec<Dim>::Zero();
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
        const auto j = list_.index[k];
        visc -= volume_[j] * 0.5 * (nu[i] + nu[j]) * laplacian_weight(pairs_, k, eta2_) *
                (p.velocity[i] - p.velocity[j]);
      }
      vstar_[i] = p.velocity[i] + dt * (s_.gravity + visc);
    }
    auto t1 = clock::now();
    timings_.update += seconds(t0, t1);

    // 2. Pressure Poisson equation.
    StepReport report;
    assemble_ppe(p, dt, report);
    auto t2 = clock::now();
    timings_.ppe_assembly += seconds(t1, t2);
    Eigen::VectorXd x(unknown_particle_.size());
    for (std::size_t u = 0; u < unknown_particle_.size(); ++u)
      x[u] = p.pressure[unknown_particle_[u]]; // warm start
    if (x.size() > 0) {
      const auto r = solver_->solve(A_, b_, x);
      report.ppe_iterations = r.iterations;
      report.ppe_residual = r.residual;
    }
    auto t3 = clock::now();
    timings_.ppe_solve += seconds(t2, t3);
    std::fill(p.pressure.begin(), p.pressure.end(), 0.0);
    for (std::size_t u = 0; u < unknown_particle_.size(); ++u)
      p.pressure[unknown_particle_[u]] = x[u];

    // 3. Corrector and 4. move.
    if (s_.corrected_gradient) correction_ = gradient_correction(list_, pairs_, volume_);
    const std::span<const double> P(p.pressure);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      const Vec<Dim> grad_p =
          s_.corrected_gradient ? gradient_difference(i, list_, pairs_, volume_, P, &correction_[i])
                                : gradient_symmetric(i, list_, pairs_, p.mass, p.density, P);
      p.velocity[i] = vstar_[i] - dt / s_.rho0 * grad_p;
    }
    if (s_.shifting) shift(p);
    for (std::size_t i = 0; i < n; ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      p.position[i] += dt * p.velocity[i];
      search_.box().wrap(p.position[i]);
    }
    timings_.update += seconds(t3, clock::now());
    return report;
  }

  const NeighborList& neighbors() const {
    return list_;
  }
  const std::vector<std::uint8_t>& free_surface() const {
    return surface_;
  }
  const std::vector<double>& number_densities() const {
    return n_;
  }
  const StepTimings& timings() const {
    return timings_;
  }
  const Kernel<Dim>& kernel() const {
    return kernel_;
  }
  const PeriodicBox<Dim>& box() const {
    return search_.box();
  }
  const IsphSettings<Dim>& settings() const {
    return s_;
  }
  const SparseMatrix& ppe_matrix() const {
    return A_;
  }

private:
  using clock = std::chrono::steady_clock;
  static double seconds(clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }

  // Unknowns: non-surface fluid particles, and boundary particles with a fluid neighbor.
  // Rows (weights w_ij = V_0 * Morris weight, symmetric because V_0 is one constant):
  //   fluid i:    sum_j w_ij (P_i - P_j) = -[rho0/dt div v*_i + alpha (rho0 - <rho_i>)/dt^2]
  //               over fluid and boundary neighbors j (surface neighbors: P_j = 0);
  //   boundary i: sum_j w_ij (P_i - P_j) = rho0/dt sum_j w_ij (v*_j - v_i) . r_ij over fluid
  //               neighbors j: the projection's Neumann condition dP/dn = rho0/dt (v* - v_wall).n
  //               (rho0 g.n in still water), which extrapolates pressure into the wall.
  // No boundary-boundary couplings, so A is a weighted graph Laplacian plus Dirichlet terms:
  // symmetric positive definite whenever each connected part touches the free surface.
  void assemble_ppe(const ParticleStore<Dim>& p, double dt, StepReport& report) {
    const std::size_t n = p.size();
    unknown_of_.assign(n, -1);
    unknown_particle_.clear();
    auto is_fluid = [&](std::size_t i) { return p.type[i] == ParticleType::fluid; };
    for (std::size_t i = 0; i < n; ++i) {
      bool unknown = false;
      if (is_fluid(i))
        unknown = !surface_[i];
      else
        for (std::int64_t k = list_.begin(i); k < list_.end(i) && !unknown; ++k)
          unknown = is_fluid(list_.index[k]);
      if (unknown) {
        unknown_of_[i] = static_cast<int>(unknown_particle_.size());
        unknown_particle_.push_back(static_cast<std::int32_t>(i));
      }
      report.surface_particles += surface_[i];
    }
    // Closed or periodic water with no free surface: pin one pressure to fix the constant.
    if (report.surface_particles == 0 && !unknown_particle_.empty()) {
      for (auto& u : unknown_of_)
        u = u > 0 ? u - 1 : -1;
      unknown_particle_.erase(unknown_particle_.begin());
    }
    const auto nu = static_cast<int>(unknown_particle_.size());
    report.ppe_unknowns = nu;

    const double v0 = 1.0 / s_.n0;
    const std::span<const Vec<Dim>> vstar(vstar_);
    std::vector<std::vector<Eigen::Triplet<double>>> local(nu);
    b_.resize(nu);
#pragma omp parallel for schedule(static)
    for (int u = 0; u < nu; ++u) {
      const std::int64_t i = unknown_particle_[u];
      const bool fluid_row = is_fluid(i);
      double diag = 0.0, rhs = 0.0;
      auto& row = local[u];
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
        const auto j = list_.index[k];
        if (!fluid_row && !is_fluid(j)) continue;
        const double w = v0 * laplacian_weight(pairs_, k, eta2_);
        if (!fluid_row) rhs += s_.rho0 / dt * w * (vstar[j] - p.velocity[i]).dot(pairs_.r[k]);
        diag += w;
        if (unknown_of_[j] >= 0) row.emplace_back(u, unknown_of_[j], -w);
      }
      if (fluid_row) {
        // Divergence over water neighbors only: the wall's flux condition is the boundary
        // rows' job; counting it here as well would double the wall's push.
        double div = 0.0;
        for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
          const auto j = list_.index[k];
          if (is_fluid(j)) div += volume_[j] * (vstar[j] - vstar[i]).dot(pairs_.grad_w[k]);
        }
        rhs = -(s_.rho0 / dt * div + s_.alpha * (s_.rho0 - p.density[i]) / (dt * dt));
      }
      row.emplace_back(u, u, diag);
      b_[u] = rhs;
    }
    std::vector<Eigen::Triplet<double>> triplets;
    std::size_t total = 0;
    for (const auto& r : local)
      total += r.size();
    triplets.reserve(total);
    for (const auto& r : local)
      triplets.insert(triplets.end(), r.begin(), r.end());
    A_.resize(nu, nu);
    A_.setFromTriplets(triplets.begin(), triplets.end());
  }

  // Fickian shifting (Lind et al. 2012): dr_i = -D grad C_i, C_i = sum_j V_j W_ij, D = c h^2,
  // on interior fluid only (at the surface grad C points out of the water), capped at 0.2 dx.
  void shift(ParticleStore<Dim>& p) {
    const double D = s_.shifting_coefficient * kernel_.h() * kernel_.h();
    const double cap = 0.2 * s_.dx;
    std::vector<Vec<Dim>> dr(p.size(), Vec<Dim>::Zero());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(p.size()); ++i) {
      if (p.type[i] != ParticleType::fluid || surface_[i]) continue;
      bool near_surface = false;
      Vec<Dim> grad_c = Vec<Dim>::Zero();
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
        const auto j = list_.index[k];
        near_surface |= static_cast<bool>(surface_[j]);
        grad_c += volume_[j] * pairs_.grad_w[k];
      }
      if (near_surface) continue;
      Vec<Dim> d = -D * grad_c;
      const double len = d.norm();
      if (len > cap) d *= cap / len;
      dr[i] = d;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      p.position[i] += dr[i];
  }

  IsphSettings<Dim> s_;
  Kernel<Dim> kernel_;
  CellListSearch<Dim> search_;
  std::unique_ptr<PpeSolver> solver_;
  double eta2_;

  NeighborList list_;
  PairData<Dim> pairs_;
  std::vector<double> n_, volume_;
  std::vector<std::uint8_t> surface_;
  std::vector<Vec<Dim>> vstar_;
  std::vector<Mat<Dim>> correction_;
  std::vector<int> unknown_of_;
  std::vector<std::int32_t> unknown_particle_;
  SparseMatrix A_;
  Eigen::VectorXd b_;
  StepTimings timings_;
};

} // namespace seep
