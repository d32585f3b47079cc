// A grid-convergence study: one problem solved on nested grids (spacings h_0 / n_k), the
// reported quantities on each grid, and their three-grid GCI (grid_convergence.hpp).
#pragma once

#include "seep/reference/cvfe_solver.hpp"
#include "seep/reference/grid_convergence.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace seep::reference {

struct StudySettings {
  /// Decreasing spacings; h_0 / h_k must be integers (the grids are subdivisions of the
  /// base grid at h_0).
  std::vector<double> spacings;
  SolverSettings solver;
  /// The largest gradient is also reported outside disks of this radius around the points
  /// where a head piece meets a no-flow piece (the gradient is unbounded at those).
  double singular_exclusion_radius = 0.0;
};

/// The hydraulic gradient over the domain on one grid.
struct GradientSummary {
  double max = 0.0; // over all triangles (grows with refinement next to a singular point)
  Point max_at = Point::Zero();
  double max_outside = 0.0; // over triangles whose centroid is outside the exclusion disks
  Point max_outside_at = Point::Zero();
  /// Area fraction with |grad h| > i_c, when the material gives a specific gravity.
  std::optional<double> critical_area_fraction;
  /// Where that area lies: its part nearest to each singular point (m^2, in the order of
  /// condition_switch_points), and the largest distance of it from the nearest one.
  std::vector<double> critical_area_near;
  double critical_max_distance = 0.0;
};

struct GridResult {
  double spacing = 0.0;
  int subdivision = 1;
  int nodes = 0, triangles = 0;
  MeshQuality quality;
  int iterations = 0;
  int damped_steps = 0;
  double last_update = 0.0, head_scale = 1.0, residual = 0.0;
  std::vector<BoundaryFlux> outflow;
  double balance = 0.0, source_total = 0.0, flux_magnitude = 0.0;
  std::vector<double> query_head;
  std::vector<Eigen::Vector2d> query_gradient; // recovered nodal gradient
  GradientSummary gradient;
  double wall_s = 0.0;
};

/// One reported quantity on every grid and its GCI on each triplet of successive grids.
struct QuantityConvergence {
  std::string kind; // head | gradient | outflow | max_gradient_outside | critical_area_fraction
  std::string name; // query point or boundary name ("" for domain quantities)
  std::vector<double> values;        // per grid, coarse to fine
  std::vector<GciEstimate> triplets; // grids (k, k+1, k+2), coarse to fine; back(): finest
};

struct ConvergenceStudy {
  std::string problem_name;
  PorousMaterial material; // with the named coefficients
  double a = 0.0, b = 0.0, darcy_conductivity = 0.0;
  std::optional<double> critical_gradient;
  std::vector<QueryPoint> query_points;
  std::vector<Point> condition_switch_points;
  StudySettings settings;
  std::vector<GridResult> grids; // coarse to fine
  std::vector<QuantityConvergence> quantities;
  double wall_s = 0.0;
};

/// Solves on every grid (throws ConvergenceError if any grid does not converge) and estimates
/// the discretisation error when there are at least 3 grids.
ConvergenceStudy run_convergence_study(const SeepageProblem& problem,
                                       const StudySettings& settings);

/// The study as JSON: material, per grid the values and the iteration, per quantity the GCI.
nlohmann::ordered_json to_json(const ConvergenceStudy& study);

/// The finest triplet's estimate of a quantity, or nullptr.
const QuantityConvergence* find_quantity(const ConvergenceStudy& study, const std::string& kind,
                                         const std::string& name);

} // namespace seep::reference
