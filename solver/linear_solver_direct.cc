// The direct fallback of LinearSolver: MUMPS on the tangent augmented by the six rigid-mode
// constraints (Lagrange multipliers), for small or hard systems where the Krylov solve fails
// (docs/solver.md). Split from linear_solver.cc, which holds the iterative path.
#include "solver/linear_solver.h"
#include "solver/petsc_utilities.h"

#include <petscpc.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace roche::solver {

using petsc::check;
using petsc::reason_string;
using petsc::set_option;

void LinearSolver::build_augmented(Mat A) {
  int rank, size;
  MPI_Comm_rank(comm_, &rank);
  MPI_Comm_size(comm_, &size);
  PetscInt rs, re;
  check(MatGetOwnershipRange(A, &rs, &re), "MatGetOwnershipRange");
  const PetscInt n_local = re - rs;
  const bool last = rank == size - 1;
  const PetscInt n_extra = RigidBodyModes::n_modes;
  const PetscInt aug_local = n_local + (last ? n_extra : 0);
  const PetscInt aug_global = n_global_ + n_extra;

  // Constraint rows: the mass-weighted rigid modes (else the orthonormal modes themselves).
  std::array<const PetscScalar *, 6> c{};
  for (unsigned k = 0; k < n_extra; ++k) {
    Vec ck = modes_.has_mass_weighted_constraints() ? modes_.mass_weighted_constraint(k)
                                                    : modes_.mode(k);
    check(VecGetArrayRead(ck, &c[k]), "VecGetArrayRead");
  }

  if (!augmented_) {
    // The augmented rows [last rank: n_global .. n_global + 5] belong to the last rank.
    PetscInt aug_first = 0;
    {
      PetscInt tmp = aug_local;
      MPI_Scan(&tmp, &aug_first, 1, MPIU_INT, MPI_SUM, comm_);
      aug_first -= aug_local;
    }
    std::vector<PetscInt> d_nnz(aug_local, 0), o_nnz(aug_local, 0);
    for (PetscInt i = rs; i < re; ++i) {
      PetscInt ncols;
      const PetscInt *cols;
      check(MatGetRow(A, i, &ncols, &cols, nullptr), "MatGetRow");
      for (PetscInt j = 0; j < ncols; ++j)
        (cols[j] >= aug_first && cols[j] < aug_first + aug_local ? d_nnz : o_nnz)[i - rs]++;
      check(MatRestoreRow(A, i, &ncols, &cols, nullptr), "MatRestoreRow");
      (last ? d_nnz : o_nnz)[i - rs] += n_extra;
    }
    if (last)
      for (PetscInt k = 0; k < n_extra; ++k) {
        d_nnz[n_local + k] = n_local + 1;
        o_nnz[n_local + k] = n_global_ - n_local;
      }
    check(MatCreate(comm_, &augmented_), "MatCreate");
    check(MatSetSizes(augmented_, aug_local, aug_local, aug_global, aug_global), "MatSetSizes");
    check(MatSetType(augmented_, MATAIJ), "MatSetType");
    check(MatSeqAIJSetPreallocation(augmented_, 0, d_nnz.data()), "MatSeqAIJSetPreallocation");
    check(MatMPIAIJSetPreallocation(augmented_, 0, d_nnz.data(), 0, o_nnz.data()),
          "MatMPIAIJSetPreallocation");
    check(MatSetOption(augmented_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");
    check(MatCreateVecs(augmented_, &augmented_x_, &augmented_b_), "MatCreateVecs");
  }

  for (PetscInt i = rs; i < re; ++i) {
    PetscInt ncols;
    const PetscInt *cols;
    const PetscScalar *vals;
    check(MatGetRow(A, i, &ncols, &cols, &vals), "MatGetRow");
    check(MatSetValues(augmented_, 1, &i, ncols, cols, vals, INSERT_VALUES), "MatSetValues");
    check(MatRestoreRow(A, i, &ncols, &cols, &vals), "MatRestoreRow");
    PetscInt extra_cols[6];
    PetscScalar extra_vals[6];
    for (PetscInt k = 0; k < n_extra; ++k) {
      extra_cols[k] = n_global_ + k;
      extra_vals[k] = c[k][i - rs];
    }
    check(MatSetValues(augmented_, 1, &i, n_extra, extra_cols, extra_vals, INSERT_VALUES),
          "MatSetValues");
  }
  std::vector<PetscInt> local_cols(n_local);
  for (PetscInt i = 0; i < n_local; ++i)
    local_cols[i] = rs + i;
  for (PetscInt k = 0; k < n_extra; ++k) {
    const PetscInt row = n_global_ + k;
    check(MatSetValues(augmented_, 1, &row, n_local, local_cols.data(), c[k], INSERT_VALUES),
          "MatSetValues");
    if (last) {
      const PetscScalar zero = 0; // explicit diagonal entry of the zero block
      check(MatSetValues(augmented_, 1, &row, 1, &row, &zero, INSERT_VALUES), "MatSetValues");
    }
  }
  for (unsigned k = 0; k < n_extra; ++k) {
    Vec ck = modes_.has_mass_weighted_constraints() ? modes_.mass_weighted_constraint(k)
                                                    : modes_.mode(k);
    check(VecRestoreArrayRead(ck, &c[k]), "VecRestoreArrayRead");
  }
  check(MatAssemblyBegin(augmented_, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(augmented_, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
}

LinearSolveReport LinearSolver::solve_direct(Mat A, bool operator_changed, Vec b, Vec x) {
  LinearSolveReport report;
  report.method = "mumps";
  const double t0 = MPI_Wtime();
  if (!augmented_ || operator_changed || direct_needs_factorisation_) {
    build_augmented(A);
    if (!direct_ksp_) {
      check(KSPCreate(comm_, &direct_ksp_), "KSPCreate");
      check(KSPSetType(direct_ksp_, KSPPREONLY), "KSPSetType");
      PC pc;
      check(KSPGetPC(direct_ksp_, &pc), "KSPGetPC");
      check(PCSetType(pc, PCLU), "PCSetType");
      check(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
      // Extra workspace: the six dense constraint rows fill in.
      set_option("-roche_direct_mat_mumps_icntl_14", "80");
      check(KSPSetOptionsPrefix(direct_ksp_, "roche_direct_"), "KSPSetOptionsPrefix");
      check(KSPSetFromOptions(direct_ksp_), "KSPSetFromOptions");
    }
    check(KSPSetOperators(direct_ksp_, augmented_, augmented_), "KSPSetOperators");
    check(KSPSetErrorIfNotConverged(direct_ksp_, PETSC_FALSE), "KSPSetErrorIfNotConverged");
    const PetscErrorCode ierr = KSPSetUp(direct_ksp_);
    if (ierr != 0) {
      report.failure = "MUMPS factorisation failed (PETSc code " + std::to_string(ierr) + ")";
      report.setup_time = MPI_Wtime() - t0;
      return report;
    }
    direct_needs_factorisation_ = false;
  }
  const double t1 = MPI_Wtime();
  report.setup_time = t1 - t0;

  // [b; 0] -> [x; multipliers]
  PetscInt rs, re;
  check(VecGetOwnershipRange(b, &rs, &re), "VecGetOwnershipRange");
  const PetscInt n_local = re - rs;
  {
    const PetscScalar *src;
    PetscScalar *dst;
    PetscInt aug_local;
    check(VecGetLocalSize(augmented_b_, &aug_local), "VecGetLocalSize");
    check(VecGetArrayRead(b, &src), "VecGetArrayRead");
    check(VecGetArray(augmented_b_, &dst), "VecGetArray");
    std::copy(src, src + n_local, dst);
    std::fill(dst + n_local, dst + aug_local, 0.0);
    check(VecRestoreArray(augmented_b_, &dst), "VecRestoreArray");
    check(VecRestoreArrayRead(b, &src), "VecRestoreArrayRead");
  }
  PetscErrorCode ierr = KSPSolve(direct_ksp_, augmented_b_, augmented_x_);
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  if (ierr == 0)
    check(KSPGetConvergedReason(direct_ksp_, &reason), "KSPGetConvergedReason");
  if (ierr != 0 || reason < 0) {
    report.failure = ierr != 0 ? "MUMPS solve failed (PETSc code " + std::to_string(ierr) + ")"
                               : "MUMPS: " + reason_string(reason);
    report.solve_time = MPI_Wtime() - t1;
    return report;
  }
  {
    const PetscScalar *src;
    PetscScalar *dst;
    PetscInt aug_local;
    check(VecGetLocalSize(augmented_x_, &aug_local), "VecGetLocalSize");
    check(VecGetArrayRead(augmented_x_, &src), "VecGetArrayRead");
    check(VecGetArray(x, &dst), "VecGetArray");
    std::copy(src, src + n_local, dst);
    double local_mult[6] = {0, 0, 0, 0, 0, 0};
    for (PetscInt k = 0; k < aug_local - n_local; ++k)
      local_mult[k] = src[n_local + k];
    check(VecRestoreArray(x, &dst), "VecRestoreArray");
    check(VecRestoreArrayRead(augmented_x_, &src), "VecRestoreArrayRead");
    MPI_Allreduce(local_mult, report.multipliers.data(), 6, MPI_DOUBLE, MPI_SUM, comm_);
  }
  // Residual of the original system (the constraints are satisfied exactly by construction).
  Vec r;
  check(VecDuplicate(b, &r), "VecDuplicate");
  check(MatMult(A, x, r), "MatMult");
  check(VecAYPX(r, -1.0, b), "VecAYPX");
  PetscReal rnorm;
  check(VecNorm(r, NORM_2, &rnorm), "VecNorm");
  check(VecDestroy(&r), "VecDestroy");
  report.residual = rnorm;
  report.iterations = 1;
  report.converged = std::isfinite(rnorm);
  if (!report.converged)
    report.failure = "MUMPS produced a non-finite solution";
  report.solve_time = MPI_Wtime() - t1;
  return report;
}

} // namespace roche::solver
