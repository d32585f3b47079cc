#include "amg_vcycle.hpp"

#include "hypre_system.hpp"

// hypre's setup data (the levels' matrices), which its public interface does not give.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#include <_hypre_parcsr_ls.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cstdint>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace seep {
namespace {

// Gauss-Seidel runs within blocks and Jacobi between them. The blocks follow from the level's
// rows alone, not from the threads, so that the cycle, and every result, is the same for any
// number of threads: levels below kParallelRows one block on one thread, larger ones an even
// count of equal blocks of at most kBlockRows, so that two threads share a level evenly.
// (ceil(rows / 4096) blocks of 4096 gave a 9k-row level two full blocks and a short one: the
// second thread sat idle through most of its sweeps. Fewer, larger blocks keep more of the
// couplings Gauss-Seidel's.)
constexpr int kBlockRows = 8192;
constexpr int kParallelRows = 2048;

int sweep_blocks(int rows) {
  if (rows < kParallelRows) return 1;
  return 2 * ((rows + 2 * kBlockRows - 1) / (2 * kBlockRows));
}

// The first row of block b of a level's rows cut into `blocks`.
int block_start(int rows, int blocks, int b) {
  return static_cast<int>(static_cast<std::int64_t>(rows) * b / blocks);
}

// Sorts each row's entries by column (hypre's levels put the diagonal first).
void sort_rows(CsrMatrix& M) {
  std::vector<std::pair<int, double>> row;
  for (int r = 0; r < M.rows; ++r) {
    const auto first = static_cast<std::size_t>(M.start[r]);
    const auto last = static_cast<std::size_t>(M.start[r + 1]);
    row.clear();
    for (std::size_t q = first; q < last; ++q)
      row.emplace_back(M.col[q], M.value[q]);
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t q = first; q < last; ++q)
      std::tie(M.col[q], M.value[q]) = row[q - first];
  }
}

// 1 / a_ii of a level's rows, from each diagonal's place (split_rows).
void invert_diagonal(int rows, const double* value, const std::vector<int>& diagonal, double* inv) {
  for (int r = 0; r < rows; ++r)
    inv[r] = 1.0 / value[diagonal[static_cast<std::size_t>(r)]];
}

// Whether M is whole: its row starts rising from 0 to its entries, its columns within its width.
bool well_formed(const CsrMatrix& M) {
  return M.rows >= 0 && M.cols >= 0 && M.start.size() == static_cast<std::size_t>(M.rows) + 1 &&
         M.start.front() == 0 && std::is_sorted(M.start.begin(), M.start.end()) &&
         static_cast<std::size_t>(M.start.back()) == M.col.size() &&
         M.value.size() == M.col.size() &&
         std::all_of(M.col.begin(), M.col.end(), [&](int c) { return c >= 0 && c < M.cols; });
}

// A level copied out of hypre's setup (which is then destroyed, so a level is held twice only
// while it is copied).
CsrMatrix copy_level(hypre_ParCSRMatrix* M) {
  hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(M);
  if (hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(M)) != 0)
    throw std::logic_error("AMG level with off-process columns in a one-process run");
  CsrMatrix c;
  c.rows = hypre_CSRMatrixNumRows(d);
  c.cols = hypre_CSRMatrixNumCols(d);
  const HYPRE_Int* i = hypre_CSRMatrixI(d);
  const HYPRE_Int* j = hypre_CSRMatrixJ(d);
  const HYPRE_Complex* a = hypre_CSRMatrixData(d);
  c.start.assign(i, i + c.rows + 1);
  c.col.assign(j, j + i[c.rows]);
  c.value.assign(a, a + i[c.rows]);
  return c;
}

// A's rows, for hypre's setup, as its IJ interface stores them: the diagonal first, where
// BoomerAMG reads it, the others in A's order (so that the hierarchy is the one the IJ copy
// gave). A symmetric matrix's compressed columns are its compressed rows, so hypre reads A's
// own arrays: each row's diagonal is rotated to the front, and back when this is destroyed.
// (A copy cost 12 bytes an entry, 243 a particle in 2D, at the run's peak, inside the setup.)
class DiagonalFirst {
public:
  explicit DiagonalFirst(SparseMatrix& A) : A_(A), at_(static_cast<std::size_t>(A.rows()), -1) {
    if (!A.isCompressed() || A.rows() != A.cols())
      throw std::logic_error("AMG setup: a compressed square matrix");
    const int rows = static_cast<int>(A.rows());
    const int* start = A.outerIndexPtr();
    const int* col = A.innerIndexPtr();
#pragma omp parallel for schedule(static) if (rows >= kParallelRows)
    for (int r = 0; r < rows; ++r)
      for (int q = start[r]; q < start[r + 1]; ++q)
        if (col[q] == r) at_[r] = q;
    const auto missing = std::find(at_.begin(), at_.end(), -1);
    if (missing != at_.end()) // refused before anything moved
      throw std::runtime_error("AMG level " + std::to_string(rows) + ": no diagonal entry in row " +
                               std::to_string(missing - at_.begin()));
    turn(true);
  }
  DiagonalFirst(const DiagonalFirst&) = delete;
  DiagonalFirst& operator=(const DiagonalFirst&) = delete;
  ~DiagonalFirst() {
    turn(false);
  }

private:
  // Rotates each row's entries up to its diagonal by one place: the diagonal to the front, or
  // (back) from the front to where it was.
  void turn(bool front) {
    const int rows = static_cast<int>(A_.rows());
    const int* start = A_.outerIndexPtr();
    int* col = A_.innerIndexPtr();
    double* value = A_.valuePtr();
#pragma omp parallel for schedule(static) if (rows >= kParallelRows)
    for (int r = 0; r < rows; ++r) {
      const int first = start[r], diagonal = at_[r];
      if (front) {
        std::rotate(col + first, col + diagonal, col + diagonal + 1);
        std::rotate(value + first, value + diagonal, value + diagonal + 1);
      } else {
        std::rotate(col + first, col + first + 1, col + diagonal + 1);
        std::rotate(value + first, value + first + 1, value + diagonal + 1);
      }
    }
  }

  SparseMatrix& A_;
  std::vector<int> at_; // where each row's diagonal stands in A's order
};

// hypre's view of A, for the setup: a ParCSR matrix (one process, so all of it in the diagonal
// block) over A's arrays (its compressed columns, which are its rows), owning none of them.
class ParCsrView {
public:
  explicit ParCsrView(SparseMatrix& A) {
    const auto rows = static_cast<HYPRE_BigInt>(A.rows());
    HYPRE_BigInt starts[2] = {0, rows};
    m_ = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, rows, rows, starts, starts, 0,
                                  static_cast<HYPRE_Int>(A.nonZeros()), 0);
    hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(m_);
    hypre_CSRMatrixI(d) = A.outerIndexPtr();
    hypre_CSRMatrixJ(d) = A.innerIndexPtr();
    hypre_CSRMatrixData(d) = A.valuePtr();
    hypre_CSRMatrixOwnsData(d) = 0;
    hypre_CSRMatrixInitialize(hypre_ParCSRMatrixOffd(m_)); // its row starts: all 0
    hypre_ParCSRMatrixSetNumNonzeros(m_);
  }
  ParCsrView(const ParCsrView&) = delete;
  ParCsrView& operator=(const ParCsrView&) = delete;
  ~ParCsrView() {
    // The arrays are A's: detached before hypre frees what is its own.
    hypre_CSRMatrix* d = hypre_ParCSRMatrixDiag(m_);
    hypre_CSRMatrixI(d) = nullptr;
    hypre_CSRMatrixJ(d) = nullptr;
    hypre_CSRMatrixData(d) = nullptr;
    hypre_ParCSRMatrixDestroy(m_);
  }
  hypre_ParCSRMatrix* get() const { return m_; }

private:
  hypre_ParCSRMatrix* m_;
};

// A vector of hypre's of n entries (the setup's right-hand side and solution, which it only sizes).
using ParVector =
    std::unique_ptr<std::remove_pointer_t<HYPRE_ParVector>, decltype(&HYPRE_ParVectorDestroy)>;
ParVector make_vector(int n) {
  HYPRE_BigInt starts[2] = {0, n};
  HYPRE_ParVector v;
  HYPRE_ParVectorCreate(MPI_COMM_SELF, n, starts, &v);
  HYPRE_ParVectorInitialize(v);
  return {v, &HYPRE_ParVectorDestroy};
}

CsrMatrix transpose(const CsrMatrix& P) {
  CsrMatrix R;
  R.rows = P.cols;
  R.cols = P.rows;
  R.start.assign(static_cast<std::size_t>(R.rows) + 1, 0);
  for (int c : P.col)
    ++R.start[c + 1];
  for (int r = 0; r < R.rows; ++r)
    R.start[r + 1] += R.start[r];
  R.col.resize(P.col.size());
  R.value.resize(P.value.size());
  std::vector<int> fill(R.start.begin(), R.start.end() - 1);
  for (int r = 0; r < P.rows; ++r) // rows in order: each row of R comes out sorted
    for (int q = P.start[r]; q < P.start[r + 1]; ++q) {
      const int at = fill[P.col[q]]++;
      R.col[at] = r;
      R.value[at] = P.value[q];
    }
  return R;
}

// y = M x (add: y += M x).
void multiply(const CsrView& M, const Eigen::VectorXd& x, Eigen::VectorXd& y, bool add) {
#pragma omp parallel for schedule(static) if (M.rows >= kParallelRows)
  for (int r = 0; r < M.rows; ++r) {
    double s = 0.0;
    for (int q = M.start[r]; q < M.start[r + 1]; ++q)
      s += M.value[q] * x[M.col[q]];
    y[r] = add ? y[r] + s : s;
  }
}
void multiply(const CsrMatrix& M, const Eigen::VectorXd& x, Eigen::VectorXd& y, bool add) {
  multiply(CsrView{M.rows, M.start.data(), M.col.data(), M.value.data(), nullptr}, x, y, add);
}

// Row i's terms at its turn in a block's sweep, read without a test per entry: the other
// blocks' x as it was before the sweep (old), this block's as it stands. r: b_i - sum_j a_ij x_j;
// sum: sum_j a_ij x_j, formed beside it (so that r, and the sweep, stay the same to the bit).
struct RowSums {
  double r, sum;
};
RowSums row_sums(const CsrView& A, int i, double b, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& old) {
  double r = b, sum = 0.0;
  auto add = [&](int q, double xq) {
    r -= A.value[q] * xq;
    sum += A.value[q] * xq;
  };
  for (int q = A.start[i]; q < A.lower[i]; ++q)
    add(q, old[A.col[q]]);
  for (int q = A.lower[i]; q < A.upper[i]; ++q)
    add(q, x[A.col[q]]);
  for (int q = A.upper[i]; q < A.start[i + 1]; ++q)
    add(q, old[A.col[q]]);
  return {r, sum};
}

// The post-smoother: one backward Gauss-Seidel sweep over each block, Jacobi between blocks
// (each reads the others' x as it was before the sweep). With y, also y = A x of the x it
// leaves (A symmetric), in about the same pass over A: the sweep, then CG's product of A with
// the preconditioned residual, were two. Row i's sum at its turn has the final x right of i
// within the block and the old x elsewhere; y_i is that sum with x_i's change, plus the
// changes of the rows still to come within the block (each adds a_ji dx_j = a_ij dx_j to the
// rows right of it: a row's entries right of its diagonal are its column's), plus, after the
// sweep, the other blocks' changes through the entries outside the block. (The pre-smoother
// is presmooth_from_zero.)
void backward_sweep(const CsrView& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                    Eigen::VectorXd& old, Eigen::VectorXd* y = nullptr) {
  const int blocks = sweep_blocks(A.rows);
  if (blocks > 1) old = x; // one block: no entry outside it, old is not read
#pragma omp parallel if (blocks > 1)
  {
#pragma omp for schedule(static)
    for (int k = 0; k < blocks; ++k) {
      const int lo = block_start(A.rows, blocks, k);
      for (int i = block_start(A.rows, blocks, k + 1) - 1; i >= lo; --i) {
        const RowSums sums = row_sums(A, i, b[i], x, old);
        const double change = sums.r * A.inv_diag[i];
        x[i] += change;
        if (!y) continue;
        (*y)[i] = sums.sum + A.value[A.diagonal[i]] * change;
        for (int q = A.diagonal[i] + 1; q < A.upper[i]; ++q)
          (*y)[A.col[q]] += A.value[q] * change;
      }
    }
    if (y) {
#pragma omp for schedule(static)
      for (int k = 0; k < blocks; ++k)
        for (int i = block_start(A.rows, blocks, k); i < block_start(A.rows, blocks, k + 1); ++i) {
          double s = 0.0;
          for (int q = A.start[i]; q < A.lower[i]; ++q)
            s += A.value[q] * (x[A.col[q]] - old[A.col[q]]);
          for (int q = A.upper[i]; q < A.start[i + 1]; ++q)
            s += A.value[q] * (x[A.col[q]] - old[A.col[q]]);
          (*y)[i] += s;
        }
    }
  }
}

// Where each row of a level (rows sorted by column) meets its smoothing block and its
// diagonal: lower[r] the first entry at or right of the block's first column, diagonal[r] the
// diagonal's, upper[r] the first right of the block. Whether every row is sorted by column
// without repeats (where not, the points mean nothing); throws where a row has no diagonal
// entry.
bool split_rows(int rows, const int* start, const int* col, std::vector<int>& lower,
                std::vector<int>& diagonal, std::vector<int>& upper) {
  lower.assign(static_cast<std::size_t>(rows), 0);
  diagonal.assign(static_cast<std::size_t>(rows), -1);
  upper.assign(static_cast<std::size_t>(rows), 0);
  const int blocks = sweep_blocks(rows);
  bool sorted = true;
#pragma omp parallel for schedule(static) reduction(&& : sorted) if (blocks > 1)
  for (int k = 0; k < blocks; ++k) {
    const int lo = block_start(rows, blocks, k), hi = block_start(rows, blocks, k + 1);
    for (int r = lo; r < hi; ++r) {
      int q = start[r];
      for (; q < start[r + 1] && col[q] < lo; ++q)
        sorted = sorted && (q == start[r] || col[q - 1] < col[q]);
      lower[r] = q;
      for (; q < start[r + 1] && col[q] < hi; ++q) {
        sorted = sorted && (q == start[r] || col[q - 1] < col[q]);
        if (col[q] == r) diagonal[r] = q;
      }
      upper[r] = q;
      for (; q < start[r + 1]; ++q)
        sorted = sorted && (q == start[r] || col[q - 1] < col[q]);
    }
  }
  const auto missing = std::find(diagonal.begin(), diagonal.end(), -1);
  if (missing != diagonal.end())
    throw std::runtime_error("AMG level " + std::to_string(rows) + ": no diagonal entry in row " +
                             std::to_string(missing - diagonal.begin()));
  return sorted;
}

// The pre-smoother, a forward sweep from x = 0, and the residual r = b - A x it leaves, in one
// pass over A (the sweep then the residual were two). From zero, the sweep meets zeros
// everywhere but left of the diagonal within the block, so it reads only those entries:
// s_i = b_i - sum_left a_ij x_j, x_i = s_i / a_ii, the sweep's x to the bit. The residual is
// then s_i minus the other entries' sum, with x's final values (the diagonal's included).
void presmooth_from_zero(const CsrView& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                         Eigen::VectorXd& r) {
  const int blocks = sweep_blocks(A.rows);
#pragma omp parallel if (blocks > 1)
  {
#pragma omp for schedule(static)
    for (int k = 0; k < blocks; ++k)
      for (int i = block_start(A.rows, blocks, k); i < block_start(A.rows, blocks, k + 1); ++i) {
        double s = b[i];
        for (int q = A.lower[i]; q < A.diagonal[i]; ++q)
          s -= A.value[q] * x[A.col[q]];
        r[i] = s;
        x[i] = s * A.inv_diag[i];
      }
#pragma omp for schedule(static)
    for (int k = 0; k < blocks; ++k)
      for (int i = block_start(A.rows, blocks, k); i < block_start(A.rows, blocks, k + 1); ++i) {
        double s = 0.0;
        for (int q = A.start[i]; q < A.lower[i]; ++q)
          s += A.value[q] * x[A.col[q]];
        for (int q = A.diagonal[i]; q < A.start[i + 1]; ++q)
          s += A.value[q] * x[A.col[q]];
        r[i] -= s;
      }
  }
}

// A symmetric level as Eigen's compressed columns (its rows are its columns).
SparseMatrix to_sparse(const CsrMatrix& A) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(A.value.size());
  for (int r = 0; r < A.rows; ++r)
    for (int q = A.start[r]; q < A.start[r + 1]; ++q)
      entries.emplace_back(A.col[q], r, A.value[q]);
  SparseMatrix M(A.rows, A.cols);
  M.setFromTriplets(entries.begin(), entries.end());
  return M;
}

} // namespace

AmgVCycle::AmgVCycle(SparseMatrix& A, const AmgSettings& settings) {
  start_hypre();
  static_assert(std::is_same_v<HYPRE_Int, int> && std::is_same_v<HYPRE_Complex, double>,
                "the levels' arrays are hypre's own types");
  // Level 0 is the solve's own matrix, not kept (unless it is the only level): 0 rows here.
  A_.push_back(CsrMatrix{0, 0, {0}, {}, {}});
  {
    const DiagonalFirst turned(A);
    {
      const ParCsrView finest(A);
      const ParVector b = make_vector(static_cast<int>(A.rows())),
                      x = make_vector(static_cast<int>(A.rows()));
      HYPRE_Solver solver;
      HYPRE_BoomerAMGCreate(&solver);
      // Destroyed however the copy below ends.
      const std::unique_ptr<std::remove_pointer_t<HYPRE_Solver>, decltype(&HYPRE_BoomerAMGDestroy)>
          amg(solver, &HYPRE_BoomerAMGDestroy);
      configure_amg(amg.get(), settings);
      HYPRE_BoomerAMGSetup(amg.get(), reinterpret_cast<HYPRE_ParCSRMatrix>(finest.get()), b.get(),
                           x.get());
      auto* data = reinterpret_cast<hypre_ParAMGData*>(amg.get());
      const int levels = hypre_ParAMGDataNumLevels(data);
      hypre_ParCSRMatrix** As = hypre_ParAMGDataAArray(data);
      hypre_ParCSRMatrix** Ps = hypre_ParAMGDataPArray(data);
      // Each of hypre's levels is destroyed once copied (its destroy skips what is gone).
      auto take = [](hypre_ParCSRMatrix*& M) {
        CsrMatrix c = copy_level(M);
        hypre_ParCSRMatrixDestroy(M);
        M = nullptr;
        return c;
      };
      for (int l = 0; l + 1 < levels; ++l) {
        P_.push_back(take(Ps[l]));
        A_.push_back(take(As[l + 1]));
      }
    }
  }
  if (A_.size() == 1) { // no coarse level: A solved exactly
    CsrMatrix& M = A_.front();
    M.rows = M.cols = static_cast<int>(A.rows());
    M.start.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.rows() + 1);
    M.col.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    M.value.assign(A.valuePtr(), A.valuePtr() + A.nonZeros());
  }
  prepare();
  std::vector<int> own(static_cast<std::size_t>(A.rows()));
  std::iota(own.begin(), own.end(), 0);
  set_finest(A, std::move(own));
}

AmgVCycle::AmgVCycle(std::vector<CsrMatrix> operators, std::vector<CsrMatrix> interpolations)
    : A_(std::move(operators)), P_(std::move(interpolations)) {
  auto refuse = [](const std::string& what) {
    throw std::invalid_argument("AMG hierarchy: " + what);
  };
  if (A_.empty() || P_.size() + 1 != A_.size())
    refuse(std::to_string(A_.size()) + " operators for " + std::to_string(P_.size()) +
           " interpolations");
  for (std::size_t l = 0; l < A_.size(); ++l) {
    if (!well_formed(A_[l])) refuse("operator " + std::to_string(l) + " is not whole");
    if (A_[l].rows != A_[l].cols) refuse("operator " + std::to_string(l) + " is not square");
    const bool kept = P_.empty() || l > 0; // A_0 is kept only as the only level
    if ((A_[l].rows > 0) != kept)
      refuse("operator " + std::to_string(l) + " has " + std::to_string(A_[l].rows) + " rows");
  }
  for (std::size_t l = 0; l < P_.size(); ++l) {
    const int rows = l == 0 ? P_[0].rows : A_[l].rows;
    if (!well_formed(P_[l]) || P_[l].rows != rows || P_[l].cols != A_[l + 1].rows)
      refuse("interpolation " + std::to_string(l) + " does not fit its levels");
  }
  prepare();
}

void AmgVCycle::prepare() {
  R_.clear();
  for (const CsrMatrix& P : P_)
    R_.push_back(transpose(P));
  inv_diag_.clear();
  split_.clear();
  for (std::size_t l = 0; l < A_.size(); ++l) {
    CsrMatrix& M = A_[l];
    sort_rows(M);
    RowSplit& split = split_.emplace_back();
    if (!split_rows(M.rows, M.start.data(), M.col.data(), split.lower, split.diagonal,
                    split.upper)) // a checkpoint's level, damaged
      throw std::invalid_argument("AMG hierarchy: operator " + std::to_string(l) +
                                  " repeats a column in a row");
    std::vector<double>& inv = inv_diag_.emplace_back(static_cast<std::size_t>(M.rows));
    invert_diagonal(M.rows, M.value.data(), split.diagonal, inv.data());
    for (int r = 0; r < M.rows; ++r)
      if (!(inv[r] != 0.0))
        throw std::runtime_error("AMG level " + std::to_string(M.rows) + ": zero diagonal in row " +
                                 std::to_string(r));
  }
  // The coarsest level is a handful of rows (hypre coarsens to 9), but a sparse factorisation
  // stays cheap whatever it is.
  coarsest_.compute(to_sparse(A_.back()));
  if (coarsest_.info() != Eigen::Success)
    throw std::runtime_error("AMG coarsest level (" + std::to_string(A_.back().rows) +
                             " rows): factorisation failed");
  b_.clear();
  x_.clear();
  r_.clear();
  old_.clear();
  for (std::size_t l = 0; l < A_.size(); ++l) {
    const int rows = l == 0 ? setup_rows() : A_[l].rows;
    b_.emplace_back(Eigen::VectorXd::Zero(rows));
    x_.emplace_back(Eigen::VectorXd::Zero(rows));
    r_.emplace_back(Eigen::VectorXd::Zero(rows));
    old_.emplace_back(Eigen::VectorXd::Zero(rows));
  }
}

void AmgVCycle::set_finest(const SparseMatrix& A, std::vector<int> setup_row) {
  const int setup = setup_rows();
  if (!A.isCompressed() || A.rows() != A.cols() ||
      setup_row.size() != static_cast<std::size_t>(A.rows()) ||
      std::any_of(setup_row.begin(), setup_row.end(), [&](int s) { return s >= setup; }))
    throw std::logic_error("AMG finest level: a compressed square matrix, a setup row per row");
  const auto rows = static_cast<int>(A.rows());
  if (!split_rows(rows, A.outerIndexPtr(), A.innerIndexPtr(), finest_split_.lower,
                  finest_split_.diagonal, finest_split_.upper))
    throw std::logic_error("AMG finest level: rows sorted by column, without repeats");
  finest_ = &A;
  setup_row_ = std::move(setup_row);
  const Eigen::Index n = A.rows();
  finest_inv_diag_.resize(n);
  invert_diagonal(rows, A.valuePtr(), finest_split_.diagonal, finest_inv_diag_.data());
  finest_b_.setZero(n);
  finest_x_.setZero(n);
  finest_r_.setZero(n);
  finest_old_.setZero(n);
}

void AmgVCycle::apply(const Eigen::VectorXd& r, Eigen::VectorXd& z, Eigen::VectorXd* Az) {
  if (A_.size() == 1) {
    // No coarse level: the setup's matrix solved exactly on the matched rows, Jacobi on the
    // others.
    inject(r, b_[0]);
    cycle(0);
    z.resize(r.size());
    for (Eigen::Index u = 0; u < r.size(); ++u)
      z[u] = setup_row_[u] >= 0 ? x_[0][setup_row_[u]] : finest_inv_diag_[u] * r[u];
    if (Az) {
      Az->resize(r.size());
      multiply(finest_view(), z, *Az, false);
    }
    return;
  }
  finest_b_ = r;
  finest_cycle(Az);
  z = finest_x_;
}

void AmgVCycle::inject(const Eigen::VectorXd& v, Eigen::VectorXd& onto) const {
  onto.setZero();
  for (Eigen::Index u = 0; u < v.size(); ++u)
    if (setup_row_[u] >= 0) onto[setup_row_[u]] = v[u];
}

CsrView AmgVCycle::smoothed(int rows, const int* start, const int* col, const double* value,
                            const double* inv_diag, const RowSplit& split) {
  return {rows,
          start,
          col,
          value,
          inv_diag,
          split.lower.data(),
          split.diagonal.data(),
          split.upper.data()};
}

CsrView AmgVCycle::finest_view() const {
  const SparseMatrix& A = *finest_;
  return smoothed(static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(),
                  finest_inv_diag_.data(), finest_split_);
}

void AmgVCycle::finest_cycle(Eigen::VectorXd* Ax) {
  // Level 0 on the matrix of set_finest, in its own rows; the setup's rows reached through
  // setup_row_ (the residual injected onto them, the correction read back from them).
  const CsrView M = finest_view();
  Eigen::VectorXd &b = finest_b_, &x = finest_x_, &res = finest_r_;
  presmooth_from_zero(M, b, x, res);
  Eigen::VectorXd& injected = r_[0]; // the setup's rows
  inject(res, injected);
  multiply(R_[0], injected, b_[1], false);
  cycle(1);
  const CsrMatrix& P = P_[0];
#pragma omp parallel for schedule(static) if (M.rows >= kParallelRows)
  for (int u = 0; u < M.rows; ++u) {
    const int s = setup_row_[u];
    if (s < 0) continue;
    double c = 0.0;
    for (int q = P.start[s]; q < P.start[s + 1]; ++q)
      c += P.value[q] * x_[1][P.col[q]];
    x[u] += c;
  }
  if (Ax) Ax->resize(M.rows);
  backward_sweep(M, b, x, finest_old_, Ax);
}

void AmgVCycle::cycle(std::size_t l) {
  const CsrMatrix& A = A_[l];
  Eigen::VectorXd &b = b_[l], &x = x_[l];
  if (l + 1 == A_.size()) {
    x = coarsest_.solve(b);
    return;
  }
  // V(1,1): one forward sweep before the coarse correction, one backward after; the backward
  // sweep is the forward one's adjoint, so the cycle is symmetric. (Sweeping both ways at both
  // ends, as hypre's relax type 6 does, took 30% fewer iterations and 17% more CG time here.)
  const CsrView M = smoothed(A.rows, A.start.data(), A.col.data(), A.value.data(),
                             inv_diag_[l].data(), split_[l]);
  Eigen::VectorXd& res = r_[l];
  presmooth_from_zero(M, b, x, res);
  multiply(R_[l], res, b_[l + 1], false);
  cycle(l + 1);
  multiply(P_[l], x_[l + 1], x, true);
  backward_sweep(M, b, x, old_[l]);
}

} // namespace seep
