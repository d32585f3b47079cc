// Linear stability of still water: the Jacobian of one step (positions and velocities of the
// water particles) about a settled still strip (still_strip_2d.toml), by central differences,
// and its eigenvalues. A growing mode is one the scheme amplifies from round-off, however long
// it takes to show in a run: this study finds it in seconds where the long-run tank needs
// 10^4 steps to blow up (docs/method.md, section 14).
#pragma once

#include "../common/case_records.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"
#include "stability_rule.hpp"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

namespace seep::verification {

/// Eigenvalues of the one-step map's Jacobian (scaled so that a unit change is 1e-6 dx of
/// position or 1e-6 dx/dt of velocity) about the state `rest`, stepped by dt.
inline Eigen::VectorXcd one_step_spectrum(Simulation<2>& sim, const ParticleStore<2>& rest,
                                          double dt, double dx) {
  std::vector<std::size_t> water;
  for (std::size_t i = 0; i < rest.size(); ++i)
    if (rest.type[i] == ParticleType::fluid) water.push_back(i);
  const auto m = static_cast<Eigen::Index>(water.size());
  const double ex = 1e-6 * dx, ev = ex / dt;
  // The state in scaled units: [x / ex, y / ex] per particle, then [u / ev, v / ev].
  auto stepped = [&](Eigen::Index column, double sign) {
    sim.mutable_particles() = rest;
    auto& p = sim.mutable_particles();
    const auto q = water[(column % (2 * m)) / 2];
    const int d = static_cast<int>(column % 2);
    if (column < 2 * m)
      p.position[q][d] += sign * ex;
    else
      p.velocity[q][d] += sign * ev;
    sim.advance(dt);
    Eigen::VectorXd s(4 * m);
    for (Eigen::Index k = 0; k < m; ++k)
      for (int c = 0; c < 2; ++c) {
        s[2 * k + c] = sim.particles().position[water[k]][c] / ex;
        s[2 * m + 2 * k + c] = sim.particles().velocity[water[k]][c] / ev;
      }
    return s;
  };
  Eigen::MatrixXd J(4 * m, 4 * m);
  for (Eigen::Index c = 0; c < 4 * m; ++c)
    J.col(c) = 0.5 * (stepped(c, 1.0) - stepped(c, -1.0));
  sim.mutable_particles() = rest;
  // Eigen's real QR iteration can stall on these matrices (C = 0.02, alpha = 0.01, dt = 3 ms:
  // no convergence even with 1000 sweeps per row) and its values then are not eigenvalues; the
  // complex Schur form converges there. Neither converging is an error, never a figure.
  const Eigen::EigenSolver<Eigen::MatrixXd> real(J, false);
  if (real.info() == Eigen::Success) return real.eigenvalues();
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> complex(J.cast<std::complex<double>>(), false);
  if (complex.info() != Eigen::Success)
    throw std::runtime_error("the eigenvalues of the one-step Jacobian (" +
                             std::to_string(J.rows()) + " unknowns) did not converge");
  return complex.eigenvalues();
}

/// Judged: the spectral radius within 1 + 1e-6. Modes that are neutral in exact arithmetic
/// (sideways translation of the periodic strip) come out at 1 + 5e-9 .. 1.5e-8 from the
/// differences; 1e-6 per step is e-folding after 10^6 steps, longer than any run here.
/// Recorded: the largest growth per step of a real (non-oscillating) mode and per second of an
/// oscillating one (ln|lambda| / dt).
inline StudyRun surface_spectrum(const std::string& path, const std::vector<std::string>& set,
                                 const StudyParameters&) {
  const Scene scene = load_scene(path, set);
  if (scene.dim != 2 || !scene.dt || scene.ppe_backend != PpeBackend::cholmod ||
      scene.time_scheme != TimeScheme::euler)
    throw SceneError(path + ": the spectrum study needs a 2D scene with a fixed time.dt, the "
                            "direct PPE solve (an iterative solve's residual is above the "
                            "differences) and the Euler step (the midpoint step carries state)");
  const auto start = std::chrono::steady_clock::now();
  Simulation<2> sim(scene);
  const double dt = *scene.dt;
  const int settle = 20; // steps from the lattice to rest under the settled pressure
  for (int n = 0; n < settle; ++n)
    sim.advance(dt);
  const ParticleStore<2> rest = sim.particles();
  RunSummary summary;
  Eigen::VectorXcd lambda;
  try {
    lambda = one_step_spectrum(sim, rest, dt, scene.dx);
  } catch (const std::runtime_error& e) { // no spectrum: a failed run, without a class
    summary.status = RunStatus::failed;
    summary.message = e.what();
  }

  double radius = lambda.size() ? 0.0 : std::nan(""), real_growth = radius, wave_growth = radius;
  for (const auto& l : lambda) {
    radius = std::max(radius, std::abs(l));
    if (std::abs(l.imag()) < 1e-12 * std::abs(l))
      real_growth = std::max(real_growth, l.real() - 1.0);
    else
      wave_growth = std::max(wave_growth, std::log(std::abs(l)) / dt);
  }
  summary.steps = settle + 2 * 4 * static_cast<long>(rest.count(ParticleType::fluid));
  summary.time = settle * dt;
  summary.particles = rest.size();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  StudyRun out = study_run(scene, summary);
  out.run.dt = dt;
  out.figures = {
      {"spectral_radius_excess", radius - 1.0, 1e-6},
      {"real_mode_growth_per_step", real_growth, std::nullopt},
      {"oscillating_mode_growth_per_s", wave_growth, std::nullopt},
  };
  return out;
}

} // namespace seep::verification
