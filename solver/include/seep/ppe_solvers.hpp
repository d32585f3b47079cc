// Linear solver backends for the pressure Poisson equation A p = b (A symmetric positive
// definite): SuiteSparse CHOLMOD (direct) and Eigen's conjugate gradients with Jacobi or
// incomplete-Cholesky preconditioning, warm-started from the caller's x.
#pragma once

#include <Eigen/SparseCore>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace seep {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// A solve that fails or misses its tolerance: never a silent result.
class PpeError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct PpeSolveReport {
  int iterations = 0;    // 0 for the direct backend
  double residual = 0.0; // ||A x - b|| / ||b||
};

class PpeSolver {
public:
  virtual ~PpeSolver() = default;
  /// Solves A x = b; x holds the initial guess on entry. Throws PpeError when the relative
  /// residual misses the tolerance.
  virtual PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b,
                               Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
};

/// backend: cholmod | cg_jacobi | cg_ichol | amg_cg (hypre BoomerAMG-preconditioned CG).
/// tolerance: relative residual.
std::unique_ptr<PpeSolver> make_ppe_solver(const std::string& backend, double tolerance,
                                           int max_iterations);

/// The names make_ppe_solver accepts.
const std::vector<std::string>& ppe_backend_names();

} // namespace seep
