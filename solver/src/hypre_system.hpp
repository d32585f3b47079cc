// hypre for the PPE solvers: MPI and hypre started once (one process, MPI_COMM_SELF), the
// BoomerAMG settings, and a symmetric matrix copied into hypre's ParCSR with its vectors.
#pragma once

#include "seep/ppe_solvers.hpp"

// The C interface of MPI only (hypre needs no C++ bindings, which would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <numeric>
#include <vector>

namespace seep {

/// Starts MPI (when no one has) and hypre, once; both stop at exit.
void start_hypre();

/// BoomerAMG's settings: one V-cycle per application (see hypre_system.cpp).
void configure_amg(HYPRE_Solver amg, const AmgSettings& settings);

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

} // namespace seep
