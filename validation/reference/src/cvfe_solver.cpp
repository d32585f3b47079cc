#include "seep/reference/cvfe_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>

namespace seep::reference {

const char* to_string(NonlinearMethod method) {
  return method == NonlinearMethod::picard ? "picard" : "newton";
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct Element {
  std::array<int, 3> nodes;
  double area;
  std::array<Eigen::Vector2d, 3> shape_gradient; // grad of each hat function
};

std::vector<Element> elements_of(const TriangleMesh& mesh) {
  std::vector<Element> elements;
  elements.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    Element e;
    e.nodes = t;
    const double twice_area = orientation(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]);
    if (!(twice_area > 0.0)) throw std::logic_error("mesh has a degenerate or inverted triangle");
    e.area = 0.5 * twice_area;
    for (int k = 0; k < 3; ++k) {
      // Points from the opposite edge towards node k, length 1/height.
      const Eigen::Vector2d edge = mesh.nodes[t[(k + 2) % 3]] - mesh.nodes[t[(k + 1) % 3]];
      e.shape_gradient[k] = Eigen::Vector2d(-edge.y(), edge.x()) / twice_area;
    }
    elements.push_back(e);
  }
  return elements;
}

// Integral of the source over each node's part of each triangle (the quadrilateral node,
// edge midpoint, centroid, edge midpoint), as two triangles with the 3-point degree-2 rule.
Eigen::VectorXd control_volume_source(const TriangleMesh& mesh,
                                      const std::vector<Element>& elements,
                                      const ScalarField& source) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(static_cast<long>(mesh.nodes.size()));
  if (!source) return s;
  const auto triangle_integral = [&](const Point& a, const Point& b, const Point& c) {
    const double area = 0.5 * std::abs(orientation(a, b, c));
    return area / 3.0 *
           (source((4.0 * a + b + c) / 6.0) + source((a + 4.0 * b + c) / 6.0) +
            source((a + b + 4.0 * c) / 6.0));
  };
  for (const Element& e : elements) {
    const Point centroid =
        (mesh.nodes[e.nodes[0]] + mesh.nodes[e.nodes[1]] + mesh.nodes[e.nodes[2]]) / 3.0;
    for (int k = 0; k < 3; ++k) {
      const Point& p = mesh.nodes[e.nodes[k]];
      const Point next_mid = 0.5 * (p + mesh.nodes[e.nodes[(k + 1) % 3]]);
      const Point prev_mid = 0.5 * (p + mesh.nodes[e.nodes[(k + 2) % 3]]);
      s[e.nodes[k]] +=
          triangle_integral(p, next_mid, centroid) + triangle_integral(p, centroid, prev_mid);
    }
  }
  return s;
}

class SeepageSystem {
public:
  SeepageSystem(const SeepageProblem& problem, const TriangleMesh& mesh)
      : mesh_(mesh), law_(with_named_coefficients(problem.material)), elements_(elements_of(mesh)) {
    const long n = static_cast<long>(mesh.nodes.size());
    free_index_.assign(mesh.nodes.size(), -1);
    fixed_head_ = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
      const int s = mesh.node_segment[i];
      if (s >= 0 && mesh.segments[s].condition.type == BoundaryType::head) {
        fixed_head_[static_cast<long>(i)] = mesh.segments[s].condition.head(mesh.nodes[i]);
        if (!std::isfinite(fixed_head_[static_cast<long>(i)]))
          throw InputError("head piece '" + mesh.segments[s].condition.name +
                           "' gives a non-finite head");
        fixed_.push_back(static_cast<int>(i));
      } else {
        free_index_[i] = free_count_++;
      }
    }
    if (fixed_.empty())
      throw InputError("no head is prescribed on any boundary piece: the head is undetermined");
    source_ = control_volume_source(mesh, elements_, problem.source);
  }

  const ForchheimerLaw& law() const { return law_; }
  const std::vector<Element>& elements() const { return elements_; }
  const std::vector<int>& fixed_nodes() const { return fixed_; }
  const Eigen::VectorXd& source() const { return source_; }
  int free_count() const { return free_count_; }
  int free_index(int node) const { return free_index_[node]; }

  Eigen::VectorXd initial_head() const { return fixed_head_; }

  double head_scale() const {
    double lo = fixed_head_[fixed_[0]], hi = lo;
    for (int i : fixed_) {
      lo = std::min(lo, fixed_head_[i]);
      hi = std::max(hi, fixed_head_[i]);
    }
    if (hi - lo > 0.0) return hi - lo;
    return std::max(std::abs(hi), 1.0);
  }

  Eigen::Vector2d gradient(const Element& e, const Eigen::VectorXd& h) const {
    return h[e.nodes[0]] * e.shape_gradient[0] + h[e.nodes[1]] * e.shape_gradient[1] +
           h[e.nodes[2]] * e.shape_gradient[2];
  }

  enum class Linearisation { darcy, picard, newton };

  /// Residual (outflow through the control volume's inner faces minus its source) at every
  /// node; with a matrix, also the linearisation on the free nodes. darcy uses K(0).
  Eigen::VectorXd residual(const Eigen::VectorXd& h, Linearisation lin,
                           SparseMatrix* matrix = nullptr) const {
    Eigen::VectorXd r = -source_;
    std::vector<Eigen::Triplet<double>> entries;
    if (matrix) entries.reserve(elements_.size() * 9);
    for (const Element& e : elements_) {
      const Eigen::Vector2d g = gradient(e, h);
      const double s = lin == Linearisation::darcy ? 0.0 : g.norm();
      const double k = law_.conductivity(s);
      for (int a = 0; a < 3; ++a)
        r[e.nodes[a]] += e.area * k * g.dot(e.shape_gradient[a]);
      if (!matrix) continue;
      Eigen::Matrix2d m = k * Eigen::Matrix2d::Identity();
      if (lin == Linearisation::newton && s > 0.0) {
        const Eigen::Vector2d unit = g / s;
        m += (law_.differential_conductivity(s) - k) * unit * unit.transpose();
      }
      for (int a = 0; a < 3; ++a) {
        const int row = free_index_[e.nodes[a]];
        if (row < 0) continue;
        const Eigen::Vector2d ma = m * e.shape_gradient[a];
        for (int b = 0; b < 3; ++b) {
          const int col = free_index_[e.nodes[b]];
          if (col >= 0) entries.emplace_back(row, col, e.area * ma.dot(e.shape_gradient[b]));
        }
      }
    }
    if (matrix) {
      matrix->resize(free_count_, free_count_);
      matrix->setFromTriplets(entries.begin(), entries.end());
    }
    return r;
  }

  Eigen::VectorXd free_part(const Eigen::VectorXd& all) const {
    Eigen::VectorXd f(free_count_);
    for (std::size_t i = 0; i < free_index_.size(); ++i)
      if (free_index_[i] >= 0) f[free_index_[i]] = all[static_cast<long>(i)];
    return f;
  }

  void add_free(Eigen::VectorXd& h, const Eigen::VectorXd& delta, double factor) const {
    for (std::size_t i = 0; i < free_index_.size(); ++i)
      if (free_index_[i] >= 0) h[static_cast<long>(i)] += factor * delta[free_index_[i]];
  }

private:
  const TriangleMesh& mesh_;
  ForchheimerLaw law_;
  std::vector<Element> elements_;
  std::vector<int> free_index_;
  std::vector<int> fixed_;
  int free_count_ = 0;
  Eigen::VectorXd fixed_head_;
  Eigen::VectorXd source_;
};

} // namespace

SeepageSolution solve_seepage(const SeepageProblem& problem, const TriangleMesh& mesh,
                              const SolverSettings& settings) {
  using Lin = SeepageSystem::Linearisation;
  const SeepageSystem system(problem, mesh);
  SeepageSolution out;
  out.head = system.initial_head();
  out.head_scale = system.head_scale();
  const double update_tol = settings.tolerance * out.head_scale;

  // The matrix pattern is the same for every linearisation: analyse it once.
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholesky;
  bool analysed = false;
  const auto solve = [&](const SparseMatrix& a, const Eigen::VectorXd& rhs) {
    if (!analysed) {
      cholesky.analyzePattern(a);
      analysed = true;
    }
    cholesky.factorize(a);
    if (cholesky.info() != Eigen::Success)
      throw std::runtime_error("CHOLMOD: the linearised seepage matrix is not positive definite");
    Eigen::VectorXd x = cholesky.solve(rhs);
    if (cholesky.info() != Eigen::Success || !x.allFinite())
      throw std::runtime_error("CHOLMOD: solve failed");
    return x;
  };

  bool converged = system.free_count() == 0;
  SparseMatrix a;
  for (int it = 0; !converged && it < settings.max_iterations; ++it) {
    // The first solve is the Darcy problem (K = K(0)): a start with the right boundary values
    // and no guess about the gradients.
    const Lin lin = it == 0                                      ? Lin::darcy
                    : settings.method == NonlinearMethod::newton ? Lin::newton
                                                                 : Lin::picard;
    const Eigen::VectorXd r = system.free_part(system.residual(out.head, lin, &a));
    const Eigen::VectorXd delta = solve(a, -r);
    const double update = delta.lpNorm<Eigen::Infinity>();
    double step = 1.0;
    if (lin == Lin::newton && update > update_tol) {
      // Backtracking on the residual norm; the Jacobian of this convex energy is SPD, so the
      // full step is taken near the solution.
      const double r0 = r.norm();
      Eigen::VectorXd trial = out.head;
      for (; step >= 1.0 / 1024; step *= 0.5) {
        trial = out.head;
        system.add_free(trial, delta, step);
        const double r1 = system.free_part(system.residual(trial, Lin::picard)).norm();
        if (r1 <= (1.0 - 1e-4 * step) * r0) break;
      }
      if (step < 1.0 / 1024) step = 1.0 / 1024; // a small step still makes progress
      if (step < 1.0) ++out.damped_steps;
    }
    system.add_free(out.head, delta, step);
    ++out.iterations;
    out.updates.push_back(step * update);
    // Picard converges linearly (rate rho ~ 0.4 on the mound): its remaining error is about
    // rho/(1 - rho) ~ 0.7 times the last update, so the same test serves both methods.
    converged = lin != Lin::darcy && step == 1.0 && update <= update_tol;
  }
  if (!converged) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "%s iteration did not converge in %d iterations: last head update %.3e m, "
                  "tolerance %.3e m",
                  to_string(settings.method), settings.max_iterations,
                  out.updates.empty() ? 0.0 : out.updates.back(), update_tol);
    throw ConvergenceError(msg);
  }

  // The converged balance: at a head node the residual is the flux through its boundary part.
  const Eigen::VectorXd r = system.residual(out.head, Lin::picard);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (system.free_index(static_cast<int>(i)) >= 0)
      out.residual = std::max(out.residual, std::abs(r[static_cast<long>(i)]));
  std::map<std::string, std::size_t> slot;
  for (const BoundarySegment& s : mesh.segments)
    if (s.condition.type == BoundaryType::head && !slot.count(s.condition.name)) {
      slot[s.condition.name] = out.outflow.size();
      out.outflow.push_back({s.condition.name, 0.0});
    }
  double total_outflow = 0.0;
  for (int i : system.fixed_nodes()) {
    const double q = -r[i];
    out.outflow[slot[mesh.segments[mesh.node_segment[i]].condition.name]].outflow += q;
    total_outflow += q;
    out.flux_magnitude += std::abs(q);
  }
  out.source_total = system.source().sum();
  out.balance = total_outflow - out.source_total;

  const auto& elements = system.elements();
  out.node_gradient.assign(mesh.nodes.size(), Eigen::Vector2d::Zero());
  std::vector<double> node_area(mesh.nodes.size(), 0.0);
  for (const auto& e : elements) {
    const Eigen::Vector2d g = system.gradient(e, out.head);
    out.element_gradient.push_back(g);
    out.element_velocity.push_back(-system.law().conductivity(g.norm()) * g);
    out.element_area.push_back(e.area);
    for (int k : e.nodes) {
      out.node_gradient[k] += e.area * g;
      node_area[k] += e.area;
    }
  }
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    out.node_gradient[i] /= node_area[i];
  return out;
}

} // namespace seep::reference
