#include "solver/linear_solver.h"

#include "base/errors.h"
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

namespace {

// Right-preconditioned GMRES on the singular free-body tangent. PETSc removes an attached null
// space inside the Krylov iteration only under left preconditioning (KSP_RemoveNullSpace in
// petsc/private/kspimpl.h), so with GAMG alone rigid motions enter the Krylov space: GMRES then
// breaks down, or returns a huge rigid part that stalls Newton. The preconditioner is made to
// map into the complement of the rigid modes instead, y = P M^-1 x (P the Euclidean projector):
// both null spaces of the tangent are the rigid modes, so A P M^-1 is regular there.
struct ProjectedPreconditioner {
  PC inner = nullptr; // GAMG
  const RigidBodyModes *modes = nullptr;
};

PetscErrorCode projected_setup(PC pc) {
  ProjectedPreconditioner *p = nullptr;
  PetscErrorCode ierr = PCShellGetContext(pc, &p);
  Mat A, P;
  if (ierr == 0)
    ierr = PCGetOperators(pc, &A, &P);
  if (ierr == 0)
    ierr = PCSetOperators(p->inner, A, P);
  if (ierr == 0)
    ierr = PCSetUp(p->inner);
  return ierr;
}

PetscErrorCode projected_apply(PC pc, Vec x, Vec y) {
  ProjectedPreconditioner *p = nullptr;
  PetscErrorCode ierr = PCShellGetContext(pc, &p);
  if (ierr == 0)
    ierr = PCApply(p->inner, x, y);
  if (ierr != 0)
    return ierr;
  try {
    p->modes->project_out(y);
  } catch (const std::exception &) {
    return PETSC_ERR_LIB;
  }
  return 0;
}

PetscErrorCode projected_destroy(PC pc) {
  ProjectedPreconditioner *p = nullptr;
  PetscErrorCode ierr = PCShellGetContext(pc, &p);
  if (ierr == 0 && p) {
    ierr = PCDestroy(&p->inner);
    delete p;
  }
  return ierr;
}

} // namespace

LinearSolver::LinearSolver(MPI_Comm comm, const SolverParameters &parameters,
                           const RigidBodyModes &modes, PetscInt n_global, bool symmetric)
    : comm_(comm)
    , parameters_(parameters)
    , modes_(modes)
    , n_global_(n_global)
    , symmetric_(symmetric) {
  set_kind(parameters.linear_solver);
}

LinearSolver::~LinearSolver() {
  reset();
}

void LinearSolver::reset() {
  for (auto &[kind, ksp] : ksp_)
    KSPDestroy(&ksp);
  ksp_.clear();
  needs_setup_.clear();
  iterations_after_setup_.clear();
  last_iterations_.clear();
  if (direct_ksp_)
    KSPDestroy(&direct_ksp_);
  if (augmented_)
    MatDestroy(&augmented_);
  if (augmented_b_)
    VecDestroy(&augmented_b_);
  if (augmented_x_)
    VecDestroy(&augmented_x_);
  direct_ksp_ = nullptr;
  augmented_ = nullptr;
  augmented_b_ = augmented_x_ = nullptr;
  direct_needs_factorisation_ = true;
}

void LinearSolver::set_kind(LinearSolverKind kind) {
  if (kind == LinearSolverKind::automatic) {
    if (n_global_ <= static_cast<PetscInt>(parameters_.direct_solver_limit))
      kind_ = LinearSolverKind::mumps;
    else
      kind_ = symmetric_ ? LinearSolverKind::cg_gamg : LinearSolverKind::gmres_gamg;
  } else {
    kind_ = kind;
  }
  // CG needs a symmetric operator: a non-associated tangent gets GMRES with the same AMG.
  if (!symmetric_ && kind_ == LinearSolverKind::cg_gamg)
    kind_ = LinearSolverKind::gmres_gamg;
}

KSP LinearSolver::iterative_ksp(LinearSolverKind kind) {
  auto it = ksp_.find(kind);
  if (it != ksp_.end())
    return it->second;
  KSP ksp;
  check(KSPCreate(comm_, &ksp), "KSPCreate");
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  std::string prefix;
  switch (kind) {
  case LinearSolverKind::cg_gamg:
  case LinearSolverKind::gmres_gamg: {
    prefix = kind == LinearSolverKind::cg_gamg ? "roche_cg_gamg_" : "roche_gmres_gamg_";
    PC gamg = pc;
    if (kind == LinearSolverKind::gmres_gamg) {
      // GAMG inside a shell that projects its output (ProjectedPreconditioner above).
      auto *projected = new ProjectedPreconditioner;
      projected->modes = &modes_;
      check(PCCreate(comm_, &projected->inner), "PCCreate");
      check(PCSetType(pc, PCSHELL), "PCSetType");
      check(PCShellSetContext(pc, projected), "PCShellSetContext");
      check(PCShellSetSetUp(pc, projected_setup), "PCShellSetSetUp");
      check(PCShellSetApply(pc, projected_apply), "PCShellSetApply");
      check(PCShellSetDestroy(pc, projected_destroy), "PCShellSetDestroy");
      check(PCShellSetName(pc, "GAMG projected off the rigid modes"), "PCShellSetName");
      gamg = projected->inner;
    }
    check(PCSetType(gamg, PCGAMG), "PCSetType");
    check(PCGAMGSetType(gamg, PCGAMGAGG), "PCGAMGSetType");
    check(PCGAMGSetNSmooths(gamg, 1), "PCGAMGSetNSmooths");
    // Newton changes the values, not the pattern: keep the prolongators across iterations.
    check(PCGAMGSetReuseInterpolation(gamg, PETSC_TRUE), "PCGAMGSetReuseInterpolation");
    if (gamg != pc) {
      check(PCSetOptionsPrefix(gamg, prefix.c_str()), "PCSetOptionsPrefix");
      check(PCSetFromOptions(gamg), "PCSetFromOptions");
    }
    break;
  }
  case LinearSolverKind::cg_boomeramg: {
    prefix = "roche_cg_boomeramg_";
    check(PCSetType(pc, PCHYPRE), "PCSetType");
    check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
    // Systems AMG for elasticity: nodal coarsening over the 3 components of a node and
    // interpolation that reproduces the near-null space (the rigid modes).
    set_option("-" + prefix + "pc_hypre_boomeramg_nodal_coarsen", "6");
    set_option("-" + prefix + "pc_hypre_boomeramg_vec_interp_variant", "3");
    set_option("-" + prefix + "pc_hypre_boomeramg_strong_threshold", "0.5");
    break;
  }
  default:
    throw ComputationError("internal: not an iterative linear solver");
  }
  if (kind == LinearSolverKind::gmres_gamg) {
    check(KSPSetType(ksp, KSPGMRES), "KSPSetType");
    check(KSPGMRESSetRestart(ksp, 200), "KSPGMRESSetRestart");
    // Right preconditioning: the residual KSP monitors is the true one.
    check(KSPSetPCSide(ksp, PC_RIGHT), "KSPSetPCSide");
  } else {
    check(KSPSetType(ksp, KSPCG), "KSPSetType");
    check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  }
  check(KSPSetOptionsPrefix(ksp, prefix.c_str()), "KSPSetOptionsPrefix");
  check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
  ksp_[kind] = ksp;
  needs_setup_[kind] = true;
  return ksp;
}

LinearSolveReport LinearSolver::solve(Mat A, bool operator_changed, Vec b, Vec x, double rtol,
                                      double atol, bool allow_lagged_preconditioner) {
  lag_allowed_ = allow_lagged_preconditioner;
  if (operator_changed) {
    for (auto &[kind, flag] : needs_setup_)
      flag = true;
    direct_needs_factorisation_ = true;
  }
  if (kind_ == LinearSolverKind::mumps)
    return solve_direct(A, operator_changed, b, x);
  LinearSolveReport report = solve_iterative(kind_, A, operator_changed, b, x, rtol, atol);
  const bool direct_fallback =
      n_global_ <= 10 * static_cast<PetscInt>(parameters_.direct_solver_limit);
  if (!report.converged && kind_ == LinearSolverKind::cg_gamg && !direct_fallback &&
      parameters_.linear_solver == LinearSolverKind::automatic) {
    // CG needs a positive definite preconditioner; at nu near 0.5 on plastic states GAMG can
    // lose that ("indefinite preconditioner") although it still preconditions GMRES well.
    // Above the size of the MUMPS fallback, GMRES is the only way on. (Not below it: near a
    // collapse many CG solves fail, and a GMRES attempt first made the hollow-sphere limit
    // test 5x slower than going straight to MUMPS.)
    const std::string why = report.method + ": " + report.failure;
    needs_setup_[LinearSolverKind::gmres_gamg] = true; // its operator: this A, fresh AMG
    iterations_after_setup_[LinearSolverKind::gmres_gamg] = 0;
    LinearSolveReport retry =
        solve_iterative(LinearSolverKind::gmres_gamg, A, true, b, x, rtol, atol);
    retry.method = to_string(LinearSolverKind::gmres_gamg) + " (after " + why + ")";
    retry.iterations += report.iterations;
    retry.setup_time += report.setup_time;
    retry.solve_time += report.solve_time;
    report = retry;
  }
  if (!report.converged && parameters_.linear_solver == LinearSolverKind::automatic &&
      direct_fallback) {
    const std::string why = report.method + ": " + report.failure;
    LinearSolveReport direct = solve_direct(A, true, b, x);
    direct.method = "mumps (fallback after " + why + ")";
    direct.setup_time += report.setup_time;
    direct.solve_time += report.solve_time;
    return direct;
  }
  return report;
}

LinearSolveReport LinearSolver::solve_iterative(LinearSolverKind kind, Mat A,
                                                bool /*operator_changed*/, Vec b, Vec x,
                                                double rtol, double atol) {
  LinearSolveReport report;
  report.method = to_string(kind);
  KSP ksp = iterative_ksp(kind);
  const double t0 = MPI_Wtime();
  bool lagged = false;
  if (needs_setup_[kind]) {
    check(KSPSetOperators(ksp, A, A), "KSPSetOperators");
    needs_setup_[kind] = false;
    // A Newton tangent close to the last one: keep its AMG hierarchy (the Krylov solve uses
    // the new operator) while the iteration count stays within 1.5x of that after the setup.
    lagged = lag_allowed_ && iterations_after_setup_[kind] > 0 &&
             last_iterations_[kind] <= 1.5 * iterations_after_setup_[kind];
    check(KSPSetReusePreconditioner(ksp, lagged ? PETSC_TRUE : PETSC_FALSE),
          "KSPSetReusePreconditioner");
    if (!lagged)
      iterations_after_setup_[kind] = 0;
  }
  check(KSPSetTolerances(ksp, rtol, atol, 1e10, parameters_.max_linear_iterations),
        "KSPSetTolerances");
  check(KSPSetInitialGuessNonzero(ksp, PETSC_FALSE), "KSPSetInitialGuessNonzero");
  check(KSPSetErrorIfNotConverged(ksp, PETSC_FALSE), "KSPSetErrorIfNotConverged");
  PetscErrorCode ierr = KSPSetUp(ksp);
  const double t1 = MPI_Wtime();
  report.setup_time = t1 - t0;
  if (ierr != 0) {
    report.failure = "preconditioner setup failed (PETSc code " + std::to_string(ierr) + ")";
    needs_setup_[kind] = true;
    return report;
  }
  ierr = KSPSolve(ksp, b, x);
  report.solve_time = MPI_Wtime() - t1;
  if (ierr != 0) {
    report.failure = "KSPSolve failed (PETSc code " + std::to_string(ierr) + ")";
    return report;
  }
  // PETSc removes the attached null space inside the Krylov iteration only with left
  // preconditioning (KSP_RemoveNullSpace in petsc/private/kspimpl.h): right-preconditioned
  // GMRES returned x with an arbitrary rigid-body part (8e9 m measured on the 4 km DEEVE,
  // where round-off then stalls Newton at a relative residual of 1e-5). It carries no strain.
  modes_.project_out(x);
  KSPConvergedReason reason;
  check(KSPGetConvergedReason(ksp, &reason), "KSPGetConvergedReason");
  PetscInt its;
  check(KSPGetIterationNumber(ksp, &its), "KSPGetIterationNumber");
  PetscReal rnorm;
  check(KSPGetResidualNorm(ksp, &rnorm), "KSPGetResidualNorm");
  report.iterations = static_cast<unsigned>(its);
  report.residual = rnorm;
  report.converged = reason > 0;
  report.preconditioner_reused = lagged;
  last_iterations_[kind] = report.iterations;
  if (iterations_after_setup_[kind] == 0)
    iterations_after_setup_[kind] = std::max(1u, report.iterations);
  if (!report.converged && lagged) {
    // Retry once with a fresh preconditioner before reporting a failure.
    iterations_after_setup_[kind] = 0;
    needs_setup_[kind] = true;
    const bool saved = lag_allowed_;
    lag_allowed_ = false;
    LinearSolveReport retry = solve_iterative(kind, A, true, b, x, rtol, atol);
    lag_allowed_ = saved;
    retry.iterations += report.iterations;
    retry.setup_time += report.setup_time;
    retry.solve_time += report.solve_time;
    return retry;
  }
  if (!report.converged)
    report.failure = reason_string(reason) + " after " + std::to_string(its) + " iterations";
  return report;
}

} // namespace roche::solver
