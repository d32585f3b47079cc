// Linear solver backends for the pressure Poisson equation A p = b (A symmetric positive
// definite): SuiteSparse CHOLMOD (direct) and conjugate gradients with Jacobi, incomplete-
// Cholesky (Eigen) or algebraic-multigrid (hypre BoomerAMG) preconditioning, warm-started from
// the caller's x.
#pragma once

#include "seep/scene_choices.hpp" // PpeBackend

#include <Eigen/SparseCore>

#include <cstdint>
#include <memory>
#include <span>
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
  bool setup = true;     // the preconditioner (or factorisation) was set up for this matrix
};

/// The particle of each row of A, so that a backend can carry work done on one step's matrix
/// (the AMG hierarchy) over to the same particles' rows in the next. `layout` names the
/// particle numbering (ParticleStore::layout): rows are matched only within one. Empty: no
/// carry-over.
struct PpeRows {
  std::span<const std::int32_t> particle;
  std::uint64_t layout = 0;
};

/// A sparse matrix in compressed rows, its entries in the order stored (an AMG hierarchy's
/// levels, as checkpoints carry them).
struct CsrMatrix {
  int rows = 0, cols = 0;
  std::vector<int> start; // rows + 1
  std::vector<int> col;
  std::vector<double> value;
};

/// What a backend carries from one solve to the next, for checkpoints (amg_cg: its hierarchy's
/// levels, the particles of the rows it was set up on, and the iterations that decide the next
/// setup): restored on the same particles, the next solve is the one the uninterrupted run makes.
/// Empty (no rows) for the backends that carry nothing.
struct PpeCarriedState {
  // The levels' operators A_l (A_0 empty unless it is the only level: the finest level is
  // each solve's own matrix) and interpolations P_l, as set up.
  std::vector<CsrMatrix> amg_operators, amg_interpolations;
  std::vector<std::int32_t> setup_particles;
  bool same_layout = false;  // set up on the particle numbering of the capture
  int fresh_iterations = 0;  // iterations of the solve right after the setup
  int excess_iterations = 0; // iterations beyond that one's, summed over the solves since
};

class PpeSolver {
public:
  virtual ~PpeSolver() = default;
  /// Solves A x = b (A compressed); x holds the initial guess on entry. Throws PpeError when
  /// the relative residual misses the tolerance. A is the same on return, but a backend may
  /// reorder the entries within its rows meanwhile (amg_cg hands A's arrays to hypre's setup in
  /// the order hypre reads, instead of a copy of them).
  virtual PpeSolveReport solve(SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                               PpeRows rows) = 0;
  /// A system on its own (nothing carried over from or to another).
  PpeSolveReport solve(SparseMatrix& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    return solve(A, b, x, PpeRows{});
  }
  virtual std::string name() const = 0;
  /// The carried state, `layout` the particle numbering now (ParticleStore::layout).
  virtual PpeCarriedState carried_state(std::uint64_t /*layout*/) const { return {}; }
  virtual void restore(const PpeCarriedState& /*state*/, std::uint64_t /*layout*/) {}
};

/// BoomerAMG's coarsening for amg_cg and amg_cg_fresh: aggressive_levels, the finest levels
/// coarsened aggressively (HMIS applied twice, multipass interpolation), the rest by HMIS with
/// extended+i interpolation. One aggressive level lowers a 3D matrix's operator complexity from
/// 1.5 to 1.04 at a similar iteration count (docs/performance.md); in 2D it doubles the count.
struct AmgSettings {
  int aggressive_levels = 0;
};

/// backend: cholmod | cg_jacobi | cg_ichol | amg_cg (hypre BoomerAMG-preconditioned CG, the
/// hierarchy kept across steps while it serves) | amg_cg_fresh (the hierarchy set up on every
/// matrix).
/// tolerance: relative residual.
std::unique_ptr<PpeSolver> make_ppe_solver(PpeBackend backend, double tolerance, int max_iterations,
                                           AmgSettings amg = {});

} // namespace seep
