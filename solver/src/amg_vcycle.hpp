// One algebraic-multigrid V-cycle, run by OpenMP threads on a hierarchy that BoomerAMG set up.
// Debian's hypre is built without threads: its V-cycle ran on one core of two and was most of
// the PPE solve once the setup was kept across steps. The levels (A_l, P_l) are copied out of
// hypre's setup; the cycle smooths with block-hybrid Gauss-Seidel (Gauss-Seidel within fixed
// blocks of rows, Jacobi between them, as hypre's hybrid smoothers are across threads), and the
// coarsest level is solved exactly.
#pragma once

#include "seep/ppe_solvers.hpp"

#include <Eigen/SparseCholesky>

#include <cstdint>
#include <vector>

namespace seep {

/// A square level as the cycle reads it: compressed rows and 1 / a_ii, owned elsewhere; for a
/// level the cycle smooths (rows sorted by column), where each row's entries meet its smoothing
/// block and its diagonal: lower, the first entry at or right of the block's first column;
/// diagonal; upper, the first right of the block.
struct CsrView {
  int rows = 0;
  const int* start = nullptr;
  const int* col = nullptr;
  const double* value = nullptr;
  const double* inv_diag = nullptr;
  const int* lower = nullptr;
  const int* diagonal = nullptr;
  const int* upper = nullptr;
};

class AmgVCycle {
public:
  /// Sets BoomerAMG up on A (symmetric positive definite, compressed) and copies its coarse
  /// levels; A is the finest level until set_finest names another. hypre reads A's own arrays,
  /// each row's entries reordered for it while it sets up and restored before this returns.
  explicit AmgVCycle(SparseMatrix& A, const AmgSettings& settings = {});
  /// The hierarchy of another's operators() and interpolations() (a checkpoint's), the same
  /// cycle; set_finest before the first apply. Throws std::invalid_argument if the levels do
  /// not fit together.
  AmgVCycle(std::vector<CsrMatrix> operators, std::vector<CsrMatrix> interpolations);

  /// The matrix the finest level smooths and takes residuals of from now on: A (compressed,
  /// symmetric; it must outlive the applies), whose row u is the setup's row setup_row[u], -1
  /// for a row the setup did not have (smoothed, not corrected from the coarse levels). The
  /// cycle stays symmetric positive definite: its smoother is Gauss-Seidel on A, and the coarse
  /// correction E^T P A_c^-1 P^T E (E the injection onto the setup's rows) is semi-definite.
  void set_finest(const SparseMatrix& A, std::vector<int> setup_row);

  /// z = M^-1 r, one V(1,1)-cycle from z = 0: symmetric positive definite, as a CG
  /// preconditioner must be (the post-smoother is the pre-smoother's adjoint, the coarsest
  /// solve exact). With Az, also A z for the finest matrix, formed by the post-smoother as it
  /// sweeps (CG's product with z, without a pass of its own over A).
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z, Eigen::VectorXd* Az = nullptr);

  int levels() const { return static_cast<int>(A_.size()); }
  /// Rows of the matrix it was set up on.
  int setup_rows() const { return A_.size() == 1 ? A_.front().rows : P_.front().rows; }
  /// The levels' operators A_l, A_0 empty (the finest level is the matrix of set_finest, not
  /// kept) unless it is the only level, and the interpolations P_l from level l + 1 to l.
  const std::vector<CsrMatrix>& operators() const { return A_; }
  const std::vector<CsrMatrix>& interpolations() const { return P_; }

private:
  /// Where the rows of a smoothed level meet their blocks and diagonals (CsrView).
  struct RowSplit {
    std::vector<int> lower, diagonal, upper;
  };

  void prepare(); // R_l, 1 / a_ii, the coarsest factorisation and the vectors, from A_ and P_
  void cycle(std::size_t level);
  void finest_cycle(Eigen::VectorXd* Ax); // Ax: A x of the cycle's x as well
  // The view of a level the cycle smooths: its rows, 1 / a_ii and split points.
  static CsrView smoothed(int rows, const int* start, const int* col, const double* value,
                          const double* inv_diag, const RowSplit& split);
  CsrView finest_view() const;
  // v, in the finest matrix's rows, onto the setup's rows (E v; 0 where no row matched).
  void inject(const Eigen::VectorXd& v, Eigen::VectorXd& onto) const;

  std::vector<CsrMatrix> A_, P_, R_;          // R_l = P_l^T; A_l's rows sorted by column
  std::vector<std::vector<double>> inv_diag_; // 1 / a_ii of A_l
  std::vector<RowSplit> split_;               // of A_l
  std::vector<Eigen::VectorXd> b_, x_, r_, old_;
  const SparseMatrix* finest_ = nullptr; // the matrix of set_finest
  std::vector<int> setup_row_;
  RowSplit finest_split_;
  Eigen::VectorXd finest_inv_diag_, finest_b_, finest_x_, finest_r_, finest_old_;
  Eigen::SimplicialLDLT<SparseMatrix> coarsest_;
};

} // namespace seep
