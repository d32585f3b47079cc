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
#include <limits>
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

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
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

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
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

// BoomerAMG's settings for 2D/3D Poisson-like M-matrices: HMIS coarsening, extended+i
// interpolation (at most 4 entries per row), one hybrid symmetric Gauss-Seidel sweep
// (symmetric, as CG needs), strong threshold 0.25; one V-cycle per application.
void configure_amg(HYPRE_Solver amg) {
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10); // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);   // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetRelaxType(amg, 6); // hybrid symmetric Gauss-Seidel
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
}

// A symmetric matrix as hypre's ParCSR (its compressed columns are its rows), with the vectors
// of its size; one process, MPI_COMM_SELF.
class HypreSystem {
public:
  explicit HypreSystem(const SparseMatrix& A)
      : n_(A.rows()), indices_(static_cast<std::size_t>(n_)) {
    std::iota(indices_.begin(), indices_.end(), HYPRE_BigInt{0});
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n_ - 1, 0, n_ - 1, &ij_);
    HYPRE_IJMatrixSetObjectType(ij_, HYPRE_PARCSR);
    std::vector<HYPRE_Int> sizes(static_cast<std::size_t>(n_));
    for (HYPRE_BigInt r = 0; r < n_; ++r)
      sizes[r] = A.outerIndexPtr()[r + 1] - A.outerIndexPtr()[r];
    HYPRE_IJMatrixSetRowSizes(ij_, sizes.data());
    HYPRE_IJMatrixInitialize(ij_);
    const std::vector<HYPRE_BigInt> cols(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    HYPRE_IJMatrixSetValues(ij_, static_cast<HYPRE_Int>(n_), sizes.data(), indices_.data(),
                            cols.data(), A.valuePtr());
    HYPRE_IJMatrixAssemble(ij_);
    HYPRE_IJMatrixGetObject(ij_, reinterpret_cast<void**>(&a_));
    b_ = make_vector(ij_b_);
    x_ = make_vector(ij_x_);
  }
  HypreSystem(const HypreSystem&) = delete;
  HypreSystem& operator=(const HypreSystem&) = delete;
  ~HypreSystem() {
    HYPRE_IJVectorDestroy(ij_x_);
    HYPRE_IJVectorDestroy(ij_b_);
    HYPRE_IJMatrixDestroy(ij_);
  }

  HYPRE_ParCSRMatrix matrix() const { return a_; }
  HYPRE_ParVector b() const { return b_; }
  HYPRE_ParVector x() const { return x_; }
  void set(HYPRE_IJVector v, const double* values) const {
    HYPRE_IJVectorSetValues(v, static_cast<HYPRE_Int>(n_), indices_.data(), values);
  }
  void set_b(const double* values) const { set(ij_b_, values); }
  void set_x(const double* values) const { set(ij_x_, values); }
  void get_x(double* values) const {
    HYPRE_IJVectorGetValues(ij_x_, static_cast<HYPRE_Int>(n_), indices_.data(), values);
  }

private:
  HYPRE_ParVector make_vector(HYPRE_IJVector& v) {
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n_ - 1, &v);
    HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(v);
    HYPRE_IJVectorAssemble(v);
    HYPRE_ParVector par;
    HYPRE_IJVectorGetObject(v, reinterpret_cast<void**>(&par));
    return par;
  }

  HYPRE_BigInt n_;
  std::vector<HYPRE_BigInt> indices_;
  HYPRE_IJMatrix ij_;
  HYPRE_ParCSRMatrix a_;
  HYPRE_IJVector ij_b_, ij_x_;
  HYPRE_ParVector b_, x_;
};

// Conjugate gradients (hypre's PCG) preconditioned by one V-cycle of BoomerAMG, warm-started,
// the hierarchy set up on every matrix: the reference for the reused hierarchy below.
class FreshAmgCgSolver final : public PpeSolver {
public:
  FreshAmgCgSolver(double tolerance, int max_iterations)
      : tolerance_(tolerance), max_iterations_(max_iterations) {
    start_hypre();
  }

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       PpeRows) override {
    if (A.rows() == 0) return {};
    const HypreSystem system(A);
    const Eigen::VectorXd guess = x.size() == b.size() ? x : Eigen::VectorXd::Zero(b.size());
    system.set_b(b.data());
    system.set_x(guess.data());
    HYPRE_Solver amg, pcg;
    HYPRE_BoomerAMGCreate(&amg);
    configure_amg(amg);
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
};

// A BoomerAMG hierarchy set up on one step's matrix A_s, applied as one V-cycle to the rows of
// a later matrix that belong to the same particles (rows matched by particle; a row with no
// match, a particle that has just become an unknown, gets Jacobi, 1 / A_uu). The operator
// z = E^T M_s^-1 E r + D^-1 (I - E^T E) r, E the injection onto A_s's rows, is symmetric
// positive definite whenever the V-cycle M_s^-1 is: a valid CG preconditioner for any A.
class AmgHierarchy {
public:
  AmgHierarchy(const SparseMatrix& A, PpeRows rows)
      : system_(A), layout_(rows.layout), size_(A.rows()) {
    HYPRE_BoomerAMGCreate(&amg_);
    configure_amg(amg_);
    HYPRE_BoomerAMGSetup(amg_, system_.matrix(), system_.b(), system_.x());
    for (std::size_t u = 0; u < rows.particle.size(); ++u) {
      const auto i = static_cast<std::size_t>(rows.particle[u]);
      if (i >= row_of_particle_.size()) row_of_particle_.resize(i + 1, -1);
      row_of_particle_[i] = static_cast<int>(u);
    }
    r_s_.setZero(size_);
    z_s_.setZero(size_);
    setup_row_.resize(static_cast<std::size_t>(size_));
    std::iota(setup_row_.begin(), setup_row_.end(), 0); // its own matrix: every row matches
    inv_diag_ = A.diagonal().cwiseInverse();
  }
  AmgHierarchy(const AmgHierarchy&) = delete;
  AmgHierarchy& operator=(const AmgHierarchy&) = delete;
  ~AmgHierarchy() { HYPRE_BoomerAMGDestroy(amg_); }

  /// The matrix it was set up on (hypre's copy, read back row by row) and its rows' particles.
  SparseMatrix setup_matrix() const {
    std::vector<Eigen::Triplet<double>> entries;
    for (HYPRE_BigInt r = 0; r < size_; ++r) {
      HYPRE_Int count = 0;
      HYPRE_BigInt* cols = nullptr;
      HYPRE_Complex* values = nullptr;
      HYPRE_ParCSRMatrixGetRow(system_.matrix(), r, &count, &cols, &values);
      for (HYPRE_Int q = 0; q < count; ++q)
        entries.emplace_back(static_cast<int>(cols[q]), static_cast<int>(r), values[q]);
      HYPRE_ParCSRMatrixRestoreRow(system_.matrix(), r, &count, &cols, &values);
    }
    SparseMatrix A(size_, size_);
    A.setFromTriplets(entries.begin(), entries.end());
    return A;
  }
  std::vector<std::int32_t> setup_particles() const {
    std::vector<std::int32_t> particles(static_cast<std::size_t>(size_), -1);
    for (std::size_t i = 0; i < row_of_particle_.size(); ++i)
      if (row_of_particle_[i] >= 0)
        particles[static_cast<std::size_t>(row_of_particle_[i])] = static_cast<std::int32_t>(i);
    return particles;
  }
  std::uint64_t layout() const { return layout_; }

  /// Matches the rows of A (the particles `rows`) to the hierarchy's; the share matched. No
  /// row is matched across particle numberings.
  double match(const SparseMatrix& A, PpeRows rows) {
    const auto n = static_cast<std::size_t>(A.rows());
    setup_row_.assign(n, -1);
    inv_diag_ = A.diagonal().cwiseInverse();
    std::size_t matched = 0;
    for (std::size_t u = 0; u < n; ++u) {
      if (rows.layout == layout_ && u < rows.particle.size()) {
        const auto i = static_cast<std::size_t>(rows.particle[u]);
        if (i < row_of_particle_.size()) setup_row_[u] = row_of_particle_[i];
      }
      matched += setup_row_[u] >= 0;
    }
    return n > 0 ? static_cast<double>(matched) / static_cast<double>(n) : 1.0;
  }

  /// z = M^-1 r on the rows last matched.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    r_s_.setZero();
    for (Eigen::Index u = 0; u < r.size(); ++u)
      if (setup_row_[u] >= 0) r_s_[setup_row_[u]] = r[u];
    system_.set_b(r_s_.data());
    HYPRE_ParVectorSetConstantValues(system_.x(), 0.0);
    HYPRE_BoomerAMGSolve(amg_, system_.matrix(), system_.b(), system_.x());
    system_.get_x(z_s_.data());
    z.resize(r.size());
    for (Eigen::Index u = 0; u < r.size(); ++u)
      z[u] = setup_row_[u] >= 0 ? z_s_[setup_row_[u]] : inv_diag_[u] * r[u];
  }

private:
  HypreSystem system_;
  std::uint64_t layout_;
  Eigen::Index size_;
  HYPRE_Solver amg_;
  std::vector<int> row_of_particle_; // the setup row of each particle, -1 for none
  std::vector<int> setup_row_;       // the setup row of each row last matched, -1 for none
  Eigen::VectorXd inv_diag_, r_s_, z_s_;
};

// The hierarchy as an Eigen preconditioner (Eigen's CG calls compute, then solve per
// iteration); the hierarchy itself is the solver's, set before the solve.
class AmgPreconditioner {
public:
  using StorageIndex = int;
  AmgPreconditioner() = default;
  template <class M> AmgPreconditioner& analyzePattern(const M&) { return *this; }
  template <class M> AmgPreconditioner& factorize(const M&) { return *this; }
  template <class M> AmgPreconditioner& compute(const M&) { return *this; }
  Eigen::ComputationInfo info() const { return hierarchy_ ? Eigen::Success : Eigen::InvalidInput; }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const {
    Eigen::VectorXd z;
    hierarchy_->apply(r, z);
    return z;
  }
  void use(AmgHierarchy* hierarchy) { hierarchy_ = hierarchy; }

private:
  AmgHierarchy* hierarchy_ = nullptr;
};

// Conjugate gradients preconditioned by one BoomerAMG V-cycle whose hierarchy is kept across
// steps (the matrix changes slowly as the particles move) and set up again when it no longer
// pays: once the iterations beyond those of the solve right after the last setup, summed over
// the solves since, exceed what a setup costs (about 5 iterations' time: 138 ms against 28 ms
// an iteration at 160k unknowns; docs/performance.md), so that neither the setups nor the
// extra iterations cost more than the other; and when the particle numbering changed or under
// 90% of the rows match. The setup, single-threaded in Debian's hypre, was most of the solve.
class AmgCgSolver final : public PpeSolver {
public:
  AmgCgSolver(double tolerance, int max_iterations) : tolerance_(tolerance) {
    start_hypre();
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(max_iterations);
  }

  PpeSolveReport solve(const SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                       PpeRows rows) override {
    if (A.rows() == 0) return {};
    const bool reused = hierarchy_ && !rows.particle.empty() &&
                        excess_iterations_ <= kSetupIterations && hierarchy_->match(A, rows) >= 0.9;
    if (!reused) {
      hierarchy_.reset(); // the old hierarchy freed before the new one is built
      hierarchy_ = std::make_unique<AmgHierarchy>(A, rows);
    }
    cg_.preconditioner().use(hierarchy_.get());
    cg_.compute(A);
    const Eigen::VectorXd guess = x.size() == b.size() ? x : Eigen::VectorXd::Zero(b.size());
    x = cg_.solveWithGuess(b, guess);
    PpeSolveReport report{static_cast<int>(cg_.iterations()), relative_residual(A, b, x), !reused};
    if (!reused) {
      fresh_iterations_ = report.iterations;
      excess_iterations_ = 0;
    }
    excess_iterations_ += std::max(report.iterations - fresh_iterations_, 0);
    if (cg_.info() != Eigen::Success || !std::isfinite(report.residual) ||
        report.residual > 10.0 * tolerance_)
      throw PpeError(describe_failure(name(), A, report.iterations, report.residual, tolerance_));
    return report;
  }
  std::string name() const override { return "amg_cg"; }
  PpeCarriedState carried_state(std::uint64_t layout) const override {
    if (!hierarchy_) return {};
    return {hierarchy_->setup_matrix(), hierarchy_->setup_particles(),
            hierarchy_->layout() == layout, fresh_iterations_, excess_iterations_};
  }
  void restore(const PpeCarriedState& state, std::uint64_t layout) override {
    hierarchy_.reset();
    if (state.setup_particles.empty()) return;
    // Set up again on the same matrix: hypre's setup is deterministic, so the same hierarchy.
    // Another numbering than the capture's never matches a later one.
    const std::uint64_t other = std::numeric_limits<std::uint64_t>::max();
    hierarchy_ = std::make_unique<AmgHierarchy>(
        state.setup_matrix, PpeRows{state.setup_particles, state.same_layout ? layout : other});
    fresh_iterations_ = state.fresh_iterations;
    excess_iterations_ = state.excess_iterations;
  }

private:
  double tolerance_;
  // Lower | Upper: Eigen multiplies the symmetric A row by row, in parallel.
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, AmgPreconditioner> cg_;
  std::unique_ptr<AmgHierarchy> hierarchy_;
  static constexpr int kSetupIterations = 5;
  int fresh_iterations_ = 1, excess_iterations_ = 0; // set up again past kSetupIterations
};

} // namespace

std::unique_ptr<PpeSolver> make_ppe_solver(PpeBackend backend, double tolerance,
                                           int max_iterations) {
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
    return std::make_unique<AmgCgSolver>(tolerance, max_iterations);
  case PpeBackend::amg_cg_fresh:
    return std::make_unique<FreshAmgCgSolver>(tolerance, max_iterations);
  }
  throw std::invalid_argument("unknown PPE backend " + std::to_string(static_cast<int>(backend)));
}

} // namespace seep
