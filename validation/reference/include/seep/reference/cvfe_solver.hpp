// Steady Forchheimer seepage on a triangle mesh by vertex-centred finite volumes (P1
// control-volume finite elements): one control volume per node, bounded by the median dual
// (edge midpoints to triangle centroids); the head is linear on each triangle, so the Darcy
// velocity v = -K(|grad h|) grad h is constant there and the flux through each control-volume
// face is exact for it. With K constant per triangle this balance equals the P1 Galerkin
// stiffness: symmetric positive definite, exact for linear head fields.
#pragma once

#include "seep/reference/triangulation.hpp"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace seep::reference {

enum class NonlinearMethod {
  picard, // K from the last iterate (Kacanov): converges for any monotone law, linearly
  newton  // the exact Jacobian (also SPD here), with a backtracking line search
};

struct SolverSettings {
  NonlinearMethod method = NonlinearMethod::newton;
  /// Converged when the largest head update is below tolerance * head scale (the range of the
  /// prescribed heads), with a full (undamped) step.
  double tolerance = 1e-10;
  int max_iterations = 100;
};

/// The nonlinear iteration did not reach its tolerance: never a result.
class ConvergenceError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Flux through one named head boundary, m^2/s per metre of width, positive out of the domain.
struct BoundaryFlux {
  std::string name;
  double outflow = 0.0;
};

struct SeepageSolution {
  Eigen::VectorXd head; // per node (m)
  std::vector<Eigen::Vector2d> element_gradient;
  std::vector<Eigen::Vector2d> element_velocity; // Darcy velocity (m/s)
  std::vector<double> element_area;
  /// Per node: the area-weighted mean of the gradients of its triangles.
  std::vector<Eigen::Vector2d> node_gradient;
  std::vector<BoundaryFlux> outflow; // named head boundaries, in order of first appearance
  double source_total = 0.0;         // integral of the source (m^2/s)
  double balance = 0.0;              // sum of outflows - source_total: conservation
  double flux_magnitude = 0.0; // sum of |flux| over the head nodes: what balance is small against
  int iterations = 0;          // linear solves, the Darcy start included
  std::vector<double> updates; // largest head update of each iteration (m)
  double head_scale = 1.0;     // what the tolerance is relative to (m)
  double residual = 0.0;       // largest control-volume imbalance at the end (m^2/s)
  int damped_steps = 0;        // Newton steps shortened by the line search
};

/// Solves the problem on the mesh. Throws ConvergenceError if the iteration does not converge,
/// InputError if no head is prescribed anywhere (the head would be undetermined).
SeepageSolution solve_seepage(const SeepageProblem& problem, const TriangleMesh& mesh,
                              const SolverSettings& settings);

const char* to_string(NonlinearMethod method);

} // namespace seep::reference
