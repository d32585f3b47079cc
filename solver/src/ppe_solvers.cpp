#include "seep/ppe_solvers.hpp"

#include "amg_vcycle.hpp"
#include "hypre_system.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <sstream>

namespace seep {
namespace {

double relative_residual(const SparseMatrix& A, const Eigen::VectorXd& b,
                         const Eigen::VectorXd& x) {
  const double nb = b.norm();
  // A symmetric: its compressed columns read as rows, multiplied in parallel (A * x scatters
  // column by column on one thread).
  const double nr = (A.transpose() * x - b).norm();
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

  PpeSolveReport solve(SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       PpeRows) override {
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

  PpeSolveReport solve(SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       PpeRows) override {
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

// Conjugate gradients (hypre's PCG) preconditioned by one V-cycle of BoomerAMG, warm-started,
// the hierarchy set up on every matrix: the reference for the reused hierarchy below.
class FreshAmgCgSolver final : public PpeSolver {
public:
  FreshAmgCgSolver(double tolerance, int max_iterations, AmgSettings amg)
      : tolerance_(tolerance), max_iterations_(max_iterations), amg_(amg) {
    start_hypre();
  }

  PpeSolveReport solve(SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       PpeRows) override {
    if (A.rows() == 0) return {};
    const HypreSystem system(A);
    const Eigen::VectorXd guess = x.size() == b.size() ? x : Eigen::VectorXd::Zero(b.size());
    system.set_b(b.data());
    system.set_x(guess.data());
    HYPRE_Solver amg, pcg;
    HYPRE_BoomerAMGCreate(&amg);
    configure_amg(amg, amg_);
    HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg);
    HYPRE_PCGSetTol(pcg, tolerance_);
    HYPRE_PCGSetMaxIter(pcg, max_iterations_);
    HYPRE_PCGSetTwoNorm(pcg, 1);
    HYPRE_PCGSetPrintLevel(pcg, 0);
    HYPRE_PCGSetPrecond(pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                        reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), amg);
    HYPRE_ParCSRPCGSetup(pcg, system.matrix(), system.b(), system.x());
    HYPRE_ParCSRPCGSolve(pcg, system.matrix(), system.b(), system.x());
    HYPRE_Int iterations = 0;
    HYPRE_PCGGetNumIterations(pcg, &iterations);
    x.resize(b.size());
    system.get_x(x.data());
    HYPRE_ParCSRPCGDestroy(pcg);
    HYPRE_BoomerAMGDestroy(amg);
    HYPRE_ClearAllErrors(); // PCG flags a missed tolerance; judged below on the true residual

    PpeSolveReport report{static_cast<int>(iterations), relative_residual(A, b, x)};
    if (!std::isfinite(report.residual) || report.residual > 10.0 * tolerance_)
      throw PpeError(describe_failure(name(), A, report.iterations, report.residual, tolerance_));
    return report;
  }
  std::string name() const override { return "amg_cg_fresh"; }

private:
  double tolerance_;
  int max_iterations_;
  AmgSettings amg_;
};

// A BoomerAMG hierarchy set up on one step's matrix A_s, applied as one V-cycle (amg_vcycle.hpp,
// on both threads) to a later matrix A: its finest level smooths A itself, and the coarse
// levels correct the rows that belong to the same particles as A_s's (rows matched by
// particle; a row with no match, a particle that has just become an unknown, is smoothed only).
// The cycle is symmetric positive definite for any A: a valid CG preconditioner.
class AmgHierarchy {
public:
  AmgHierarchy(SparseMatrix& A, PpeRows rows, const AmgSettings& amg)
      : cycle_(A, amg), layout_(rows.layout), size_(A.rows()) {
    index_rows(rows.particle);
  }

  /// A checkpoint's: the levels of another and the particles of its setup rows.
  AmgHierarchy(std::vector<CsrMatrix> operators, std::vector<CsrMatrix> interpolations,
               std::span<const std::int32_t> setup_particles, std::uint64_t layout)
      : cycle_(std::move(operators), std::move(interpolations)), layout_(layout),
        size_(cycle_.setup_rows()) {
    if (setup_particles.size() != static_cast<std::size_t>(size_))
      throw std::invalid_argument("AMG hierarchy: " + std::to_string(setup_particles.size()) +
                                  " setup particles for " + std::to_string(size_) + " rows");
    index_rows(setup_particles);
  }

  /// The levels and the particles of the setup's rows (for checkpoints: the same hierarchy).
  const AmgVCycle& cycle() const { return cycle_; }
  std::vector<std::int32_t> setup_particles() const {
    std::vector<std::int32_t> particles(static_cast<std::size_t>(size_), -1);
    for (std::size_t i = 0; i < row_of_particle_.size(); ++i)
      if (row_of_particle_[i] >= 0)
        particles[static_cast<std::size_t>(row_of_particle_[i])] = static_cast<std::int32_t>(i);
    return particles;
  }
  std::uint64_t layout() const { return layout_; }

  /// Matches the rows of A (the particles `rows`) to the hierarchy's and makes A its finest
  /// level; the share matched. No row is matched across particle numberings.
  double match(const SparseMatrix& A, PpeRows rows) {
    const auto n = static_cast<std::size_t>(A.rows());
    std::vector<int> setup_row(n, -1);
    std::size_t matched = 0;
    for (std::size_t u = 0; u < n; ++u) {
      if (rows.layout == layout_ && u < rows.particle.size()) {
        const auto i = static_cast<std::size_t>(rows.particle[u]);
        if (i < row_of_particle_.size()) setup_row[u] = row_of_particle_[i];
      }
      matched += setup_row[u] >= 0;
    }
    cycle_.set_finest(A, std::move(setup_row));
    return n > 0 ? static_cast<double>(matched) / static_cast<double>(n) : 1.0;
  }

  /// z = M^-1 r for the matrix last matched, and A z with Az.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z, Eigen::VectorXd* Az = nullptr) {
    cycle_.apply(r, z, Az);
  }

private:
  // row_of_particle_ from the particle of each setup row.
  void index_rows(std::span<const std::int32_t> particle) {
    for (std::size_t u = 0; u < particle.size(); ++u) {
      const auto i = static_cast<std::size_t>(particle[u]);
      if (i >= row_of_particle_.size()) row_of_particle_.resize(i + 1, -1);
      row_of_particle_[i] = static_cast<int>(u);
    }
  }

  AmgVCycle cycle_;
  std::uint64_t layout_;
  Eigen::Index size_;
  std::vector<int> row_of_particle_; // the setup row of each particle, -1 for none
};

// Preconditioned conjugate gradients as Eigen's conjugate_gradient runs them (the same
// iterates, stopping test and count), but with A p carried by a recurrence: each V-cycle
// returns A z with z (its post-smoother forms it as it sweeps), so A p = A z + beta A p_old
// costs no product of its own: a pass over A an iteration fewer. x holds the guess on entry.
struct CgOutcome {
  int iterations = 0;
  bool converged = false;
};
CgOutcome amg_preconditioned_cg(const SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                AmgHierarchy& M, double tolerance, int max_iterations) {
  const double rhs2 = b.squaredNorm();
  if (rhs2 == 0.0) {
    x.setZero();
    return {0, true};
  }
  // A symmetric: its compressed columns read as rows, multiplied in parallel.
  Eigen::VectorXd r = b - A.transpose() * x;
  const double threshold =
      std::max(tolerance * tolerance * rhs2, std::numeric_limits<double>::min());
  double r2 = r.squaredNorm();
  if (r2 < threshold) return {0, true};
  Eigen::VectorXd z, Az, p, Ap;
  M.apply(r, p, &Ap);
  double rz = r.dot(p);
  int i = 0;
  while (i < max_iterations) {
    const double alpha = rz / p.dot(Ap);
    x += alpha * p;
    r -= alpha * Ap;
    r2 = r.squaredNorm();
    if (r2 < threshold) break;
    M.apply(r, z, &Az);
    const double rz_old = rz;
    rz = r.dot(z);
    const double beta = rz / rz_old;
    p = z + beta * p;
    Ap = Az + beta * Ap;
    ++i;
  }
  return {i, std::sqrt(r2 / rhs2) <= tolerance};
}

// Conjugate gradients preconditioned by one V-cycle on a BoomerAMG hierarchy that is kept across
// steps (the matrix changes slowly as the particles move) and set up again when it no longer
// pays: once the iterations beyond those of the solve right after the last setup, summed over
// the solves since, exceed kSetupIterations; and when the particle numbering changed or under
// 90% of the rows match. A setup (single-threaded in Debian's hypre) costs 10-15 iterations of
// the threaded cycle at 40k unknowns; 5, 9 and 15 gave the same solve time in the dam break
// within the runs' spread (docs/performance.md).
class AmgCgSolver final : public PpeSolver {
public:
  AmgCgSolver(double tolerance, int max_iterations, AmgSettings amg)
      : tolerance_(tolerance), max_iterations_(max_iterations), amg_(amg) {
    start_hypre();
  }

  PpeSolveReport solve(SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       PpeRows rows) override {
    if (A.rows() == 0) return {};
    const bool reused = hierarchy_ && !rows.particle.empty() &&
                        excess_iterations_ <= kSetupIterations && hierarchy_->match(A, rows) >= 0.9;
    if (!reused) {
      hierarchy_.reset(); // the old hierarchy freed before the new one is built
      hierarchy_ = std::make_unique<AmgHierarchy>(A, rows, amg_);
    }
    if (x.size() != b.size()) x.setZero(b.size());
    const CgOutcome cg = amg_preconditioned_cg(A, b, x, *hierarchy_, tolerance_, max_iterations_);
    PpeSolveReport report{cg.iterations, relative_residual(A, b, x), !reused};
    if (!reused) {
      fresh_iterations_ = report.iterations;
      excess_iterations_ = 0;
    }
    excess_iterations_ += std::max(report.iterations - fresh_iterations_, 0);
    if (!cg.converged || !std::isfinite(report.residual) || report.residual > 10.0 * tolerance_)
      throw PpeError(describe_failure(name(), A, report.iterations, report.residual, tolerance_));
    return report;
  }
  std::string name() const override { return "amg_cg"; }
  PpeCarriedState carried_state(std::uint64_t layout) const override {
    if (!hierarchy_) return {};
    return {hierarchy_->cycle().operators(),
            hierarchy_->cycle().interpolations(),
            hierarchy_->setup_particles(),
            hierarchy_->layout() == layout,
            fresh_iterations_,
            excess_iterations_};
  }
  void restore(const PpeCarriedState& state, std::uint64_t layout) override {
    hierarchy_.reset();
    if (state.setup_particles.empty()) return;
    // Another numbering than the capture's never matches a later one.
    const std::uint64_t other = std::numeric_limits<std::uint64_t>::max();
    hierarchy_ =
        std::make_unique<AmgHierarchy>(state.amg_operators, state.amg_interpolations,
                                       state.setup_particles, state.same_layout ? layout : other);
    fresh_iterations_ = state.fresh_iterations;
    excess_iterations_ = state.excess_iterations;
  }

private:
  double tolerance_;
  int max_iterations_;
  AmgSettings amg_;
  std::unique_ptr<AmgHierarchy> hierarchy_;
  static constexpr int kSetupIterations = 9;
  int fresh_iterations_ = 1, excess_iterations_ = 0; // set up again past kSetupIterations
};

} // namespace

std::unique_ptr<PpeSolver> make_ppe_solver(PpeBackend backend, double tolerance, int max_iterations,
                                           AmgSettings amg) {
  switch (backend) {
  case PpeBackend::cholmod:
    return std::make_unique<CholmodSolver>(tolerance);
  case PpeBackend::cg_jacobi:
    return std::make_unique<CgSolver<Eigen::DiagonalPreconditioner<double>>>(
        name_of(backend), tolerance, max_iterations);
  case PpeBackend::cg_ichol:
    // Natural (particle) ordering: the lattice order is already local, and AMD cost 2x here.
    return std::make_unique<
        CgSolver<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>>(
        name_of(backend), tolerance, max_iterations);
  case PpeBackend::amg_cg:
    return std::make_unique<AmgCgSolver>(tolerance, max_iterations, amg);
  case PpeBackend::amg_cg_fresh:
    return std::make_unique<FreshAmgCgSolver>(tolerance, max_iterations, amg);
  }
  throw std::invalid_argument("unknown PPE backend " + std::to_string(static_cast<int>(backend)));
}

} // namespace seep
