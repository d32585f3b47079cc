#include "seep/ppe_solvers.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <dlfcn.h>

#include <cmath>
#include <sstream>

namespace seep {
namespace {

double relative_residual(const SparseMatrix& A, const Eigen::VectorXd& b,
                         const Eigen::VectorXd& x) {
  const double nb = b.norm();
  const double nr = (A * x - b).norm();
  return nb > 0 ? nr / nb : nr;
}

std::string describe_failure(const std::string& backend, const SparseMatrix& A, int iterations,
                             double residual, double tolerance) {
  std::ostringstream s;
  s << "PPE solve (" << backend << ", n = " << A.rows() << ") missed its tolerance: residual "
    << residual << " > " << tolerance << " after " << iterations << " iterations";
  return s.str();
}

// CHOLMOD calls BLAS. OpenBLAS (Debian's fast BLAS) runs its own thread pool, whose threads
// spin beside OpenMP's: on 2 cores they slowed the particle loops of the step up to 10x
// (neighbor search 15.6 ms against 1.1 ms at 10k particles) while the supernodal solve gained
// nothing from them (40k: 299 ms against 309 ms). One BLAS thread, when the BLAS is OpenBLAS.
void use_one_blas_thread() {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}

class CholmodSolver final : public PpeSolver {
public:
  explicit CholmodSolver(double tolerance) : tolerance_(tolerance) { use_one_blas_thread(); }

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b,
                       Eigen::VectorXd& x) override {
    // The pattern changes as particles move, so analyse every step.
    llt_.compute(A);
    if (llt_.info() != Eigen::Success)
      throw PpeError("PPE solve (cholmod, n = " + std::to_string(A.rows()) +
                     "): factorisation failed (matrix not positive definite)");
    x = llt_.solve(b);
    PpeSolveReport report{0, relative_residual(A, b, x)};
    if (!std::isfinite(report.residual) || report.residual > tolerance_)
      throw PpeError(describe_failure("cholmod", A, 0, report.residual, tolerance_));
    return report;
  }
  std::string name() const override { return "cholmod"; }

private:
  double tolerance_;
  Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower> llt_;
};

template <class Preconditioner> class CgSolver final : public PpeSolver {
public:
  CgSolver(std::string name, double tolerance, int max_iterations)
      : name_(std::move(name)), tolerance_(tolerance) {
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(max_iterations);
  }

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b,
                       Eigen::VectorXd& x) override {
    cg_.compute(A);
    if (cg_.info() != Eigen::Success)
      throw PpeError("PPE solve (" + name_ + ", n = " + std::to_string(A.rows()) +
                     "): preconditioner setup failed");
    Eigen::VectorXd guess = x.size() == b.size() ? x : Eigen::VectorXd::Zero(b.size());
    x = cg_.solveWithGuess(b, guess);
    PpeSolveReport report{static_cast<int>(cg_.iterations()), relative_residual(A, b, x)};
    if (cg_.info() != Eigen::Success)
      throw PpeError(describe_failure(name_, A, report.iterations, report.residual, tolerance_));
    // Eigen's estimate is the preconditioned recurrence; judge the true residual, with a
    // small allowance for the difference between the two.
    if (!std::isfinite(report.residual) || report.residual > 10.0 * tolerance_)
      throw PpeError(describe_failure(name_, A, report.iterations, report.residual, tolerance_));
    return report;
  }
  std::string name() const override { return name_; }

private:
  std::string name_;
  double tolerance_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

} // namespace

const std::vector<std::string>& ppe_backend_names() {
  static const std::vector<std::string> names{"cholmod", "cg_jacobi", "cg_ichol"};
  return names;
}

std::unique_ptr<PpeSolver> make_ppe_solver(const std::string& backend, double tolerance,
                                           int max_iterations) {
  if (backend == "cholmod") return std::make_unique<CholmodSolver>(tolerance);
  if (backend == "cg_jacobi")
    return std::make_unique<CgSolver<Eigen::DiagonalPreconditioner<double>>>(backend, tolerance,
                                                                             max_iterations);
  if (backend == "cg_ichol")
    // Natural (particle) ordering: the lattice order is already local, and AMD cost 2x here.
    return std::make_unique<
        CgSolver<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>>(
        backend, tolerance, max_iterations);
  throw std::invalid_argument("unknown PPE backend '" + backend + "'");
}

} // namespace seep
