#include "seep/ppe_solvers.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

// The C interface of MPI only (hypre needs no C++ bindings, which would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <dlfcn.h>

#if defined(__SANITIZE_ADDRESS__)
#define SEEP_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SEEP_ADDRESS_SANITIZER 1
#endif
#endif
#ifdef SEEP_ADDRESS_SANITIZER
#include <sanitizer/lsan_interface.h>
#endif

#include <cmath>
#include <cstdlib>
#include <numeric>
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

// hypre is built with MPI: one process, MPI_COMM_SELF. MPI and hypre start once, on the first
// AMG solver, and stop at exit.
void start_hypre() {
  static const bool started = [] {
#ifdef SEEP_ADDRESS_SANITIZER
    // What MPI and hypre allocate to start is theirs to keep (Open MPI frees little of it, and
    // in plugins it unloads, so no suppression could name it): not a leak of ours.
    __lsan_disable();
#endif
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      MPI_Init(nullptr, nullptr);
      std::atexit([] {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
      });
#ifdef SEEP_ADDRESS_SANITIZER
      // The leak check runs before MPI_Finalize (atexit is last in, first out), for the same
      // reason: what it leaves behind is Open MPI's.
      std::atexit([] { __lsan_do_leak_check(); });
#endif
    }
    HYPRE_Init();
#ifdef SEEP_ADDRESS_SANITIZER
    __lsan_enable();
#endif
    return true;
  }();
  (void)started;
}

// Conjugate gradients preconditioned by one V-cycle of BoomerAMG (hypre), warm-started. The
// matrix changes every step, so the AMG hierarchy is set up every solve. Settings for 2D/3D
// Poisson-like M-matrices: HMIS coarsening, extended+i interpolation (at most 4 entries per
// row), one hybrid symmetric Gauss-Seidel sweep (symmetric, as CG needs), strong threshold 0.25.
class AmgCgSolver final : public PpeSolver {
public:
  AmgCgSolver(double tolerance, int max_iterations)
      : tolerance_(tolerance), max_iterations_(max_iterations) {
    start_hypre();
  }

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b,
                       Eigen::VectorXd& x) override {
    const auto n = static_cast<HYPRE_BigInt>(A.rows());
    if (n == 0) return {};
    // A is symmetric, so its compressed columns are its rows.
    HYPRE_IJMatrix ij;
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &ij);
    HYPRE_IJMatrixSetObjectType(ij, HYPRE_PARCSR);
    std::vector<HYPRE_Int> sizes(static_cast<std::size_t>(n));
    for (HYPRE_BigInt r = 0; r < n; ++r)
      sizes[r] = A.outerIndexPtr()[r + 1] - A.outerIndexPtr()[r];
    HYPRE_IJMatrixSetRowSizes(ij, sizes.data());
    HYPRE_IJMatrixInitialize(ij);
    std::vector<HYPRE_BigInt> rows(static_cast<std::size_t>(n)),
        cols(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    std::iota(rows.begin(), rows.end(), HYPRE_BigInt{0});
    HYPRE_IJMatrixSetValues(ij, static_cast<HYPRE_Int>(n), sizes.data(), rows.data(), cols.data(),
                            A.valuePtr());
    HYPRE_IJMatrixAssemble(ij);
    HYPRE_ParCSRMatrix par_a;
    HYPRE_IJMatrixGetObject(ij, reinterpret_cast<void**>(&par_a));

    auto make_vector = [&](const double* values, HYPRE_IJVector& v) {
      HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v);
      HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
      HYPRE_IJVectorInitialize(v);
      HYPRE_IJVectorSetValues(v, static_cast<HYPRE_Int>(n), rows.data(), values);
      HYPRE_IJVectorAssemble(v);
      HYPRE_ParVector par;
      HYPRE_IJVectorGetObject(v, reinterpret_cast<void**>(&par));
      return par;
    };
    const Eigen::VectorXd guess = x.size() == b.size() ? x : Eigen::VectorXd::Zero(b.size());
    HYPRE_IJVector ij_b, ij_x;
    HYPRE_ParVector par_b = make_vector(b.data(), ij_b);
    HYPRE_ParVector par_x = make_vector(guess.data(), ij_x);

    HYPRE_Solver amg, pcg;
    HYPRE_BoomerAMGCreate(&amg);
    HYPRE_BoomerAMGSetPrintLevel(amg, 0);
    HYPRE_BoomerAMGSetCoarsenType(amg, 10); // HMIS
    HYPRE_BoomerAMGSetInterpType(amg, 6);   // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
    HYPRE_BoomerAMGSetRelaxType(amg, 6); // hybrid symmetric Gauss-Seidel
    HYPRE_BoomerAMGSetNumSweeps(amg, 1);
    HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
    HYPRE_BoomerAMGSetTol(amg, 0.0);
    HYPRE_BoomerAMGSetMaxIter(amg, 1); // one V-cycle per CG iteration
    HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg);
    HYPRE_PCGSetTol(pcg, tolerance_);
    HYPRE_PCGSetMaxIter(pcg, max_iterations_);
    HYPRE_PCGSetTwoNorm(pcg, 1);
    HYPRE_PCGSetPrintLevel(pcg, 0);
    HYPRE_PCGSetPrecond(pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                        reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), amg);
    HYPRE_ParCSRPCGSetup(pcg, par_a, par_b, par_x);
    HYPRE_ParCSRPCGSolve(pcg, par_a, par_b, par_x);
    HYPRE_Int iterations = 0;
    HYPRE_PCGGetNumIterations(pcg, &iterations);
    x.resize(b.size());
    HYPRE_IJVectorGetValues(ij_x, static_cast<HYPRE_Int>(n), rows.data(), x.data());
    HYPRE_ParCSRPCGDestroy(pcg);
    HYPRE_BoomerAMGDestroy(amg);
    HYPRE_IJVectorDestroy(ij_x);
    HYPRE_IJVectorDestroy(ij_b);
    HYPRE_IJMatrixDestroy(ij);
    HYPRE_ClearAllErrors(); // PCG flags a missed tolerance; judged below on the true residual

    PpeSolveReport report{static_cast<int>(iterations), relative_residual(A, b, x)};
    if (!std::isfinite(report.residual) || report.residual > 10.0 * tolerance_)
      throw PpeError(describe_failure("amg_cg", A, report.iterations, report.residual, tolerance_));
    return report;
  }
  std::string name() const override { return "amg_cg"; }

private:
  double tolerance_;
  int max_iterations_;
};

} // namespace

const std::vector<std::string>& ppe_backend_names() {
  static const std::vector<std::string> names{"cholmod", "cg_jacobi", "cg_ichol", "amg_cg"};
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
  if (backend == "amg_cg") return std::make_unique<AmgCgSolver>(tolerance, max_iterations);
  throw std::invalid_argument("unknown PPE backend '" + backend + "'");
}

} // namespace seep
