#pragma once
// Linear solves of the Newton steps of a free body, through the PETSc C API on the matrix and
// vectors deal.II assembled (deal.II 9.4 wraps neither GAMG nor null spaces). Krylov + AMG with
// the rigid modes as null space and near-null space, or MUMPS on the system augmented by six
// Lagrange constraints (mass-weighted mean displacement and rotation = 0). docs/solver.md.
#include "solver/rigid_body_modes.h"
#include "solver/solver_parameters.h"

#include <petscksp.h>

#include <array>
#include <map>
#include <string>

namespace roche::solver {

struct LinearSolveReport {
  bool converged = false;
  unsigned iterations = 0;
  double residual = 0;   ///< final (unpreconditioned) residual norm
  std::string method;    ///< what solved it, e.g. "cg-gamg" or "mumps (fallback: ...)"
  std::string failure;   ///< why it failed (empty on success)
  double setup_time = 0; ///< preconditioner / factorisation [s]
  double solve_time = 0; ///< iterations / triangular solves [s]
  std::array<double, 6> multipliers{}; ///< MUMPS: Lagrange multipliers (spurious reactions)
  bool preconditioner_reused = false;  ///< the AMG hierarchy of an earlier operator was kept
};

class LinearSolver {
public:
  /// `n_global` DoFs; `symmetric`: the tangent has major symmetry (CG allowed).
  LinearSolver(MPI_Comm comm, const SolverParameters &parameters, const RigidBodyModes &modes,
               PetscInt n_global, bool symmetric);
  ~LinearSolver();
  LinearSolver(const LinearSolver &) = delete;
  LinearSolver &operator=(const LinearSolver &) = delete;

  /// The concrete method `automatic` resolves to for this problem.
  LinearSolverKind chosen_kind() const { return kind_; }
  /// Force a method (tests, benchmarks).
  void set_kind(LinearSolverKind kind);

  /// Solve A x = b for x (x's initial value is ignored). `operator_changed`: A's values
  /// changed since the last call (else the preconditioner / factorisation is reused).
  /// Convergence: ||b - A x|| <= max(rtol ||b||, atol). Never throws on divergence: the
  /// report says what happened. With `automatic`, a failed Krylov solve falls back to MUMPS
  /// when the problem is at most 10x the direct-solver limit.
  /// `allow_lagged_preconditioner`: A is a later Newton tangent of the same load step; the AMG
  /// hierarchy of the previous tangent may be kept (while it stays effective).
  LinearSolveReport solve(Mat A, bool operator_changed, Vec b, Vec x, double rtol, double atol,
                          bool allow_lagged_preconditioner = false);

  /// Forget every preconditioner, AMG hierarchy (its reused interpolation, the lag counts) and
  /// factorisation: the next solve is the first of a new LinearSolver. A run does this at each
  /// checkpoint, so that the solves after it are those of a process resumed from it, bit for
  /// bit (docs/run.md#checkpoints).
  void reset();

private:
  LinearSolveReport solve_iterative(LinearSolverKind kind, Mat A, bool operator_changed, Vec b,
                                    Vec x, double rtol, double atol);
  LinearSolveReport solve_direct(Mat A, bool operator_changed, Vec b, Vec x);
  KSP iterative_ksp(LinearSolverKind kind);
  void build_augmented(Mat A);

  MPI_Comm comm_;
  SolverParameters parameters_;
  const RigidBodyModes &modes_;
  PetscInt n_global_;
  bool symmetric_;
  LinearSolverKind kind_;
  std::map<LinearSolverKind, KSP> ksp_;
  std::map<LinearSolverKind, bool> needs_setup_;
  std::map<LinearSolverKind, unsigned> iterations_after_setup_, last_iterations_;
  bool lag_allowed_ = false;
  // Direct solver on the augmented system [A C^T; C 0].
  KSP direct_ksp_ = nullptr;
  Mat augmented_ = nullptr;
  Vec augmented_b_ = nullptr, augmented_x_ = nullptr;
  bool direct_needs_factorisation_ = true;
};

} // namespace roche::solver
