#pragma once
// Newton's method for R(u) = F_ext - F_int(u) = 0 on a residual/tangent interface: an optional
// predicted start, inexact linear solves (Eisenstat-Walker forcing), reuse of an elastic tangent,
// and a backtracking line search on ||R|| (docs/solver.md, "Newton"). The free-body problem
// implements the interface (solver/assembly.cc); a small model can implement it in a test.
#include "solver/linear_solver.h"
#include "solver/solve_result.h"
#include "solver/solver_parameters.h"

#include <deal.II/lac/petsc_vector.h>

namespace roche::solver {

class NewtonSystem {
public:
  using Vector = dealii::PETScWrappers::MPI::Vector;
  virtual ~NewtonSystem() = default;
  /// R(u) and ||R(u)|| with one return map per quadrature point; its trial states and
  /// consistent tangents are kept for assemble_tangent(). `all_elastic`: every point stayed in
  /// the elastic region. Collective.
  virtual double evaluate_residual(const Vector &u, bool &all_elastic) = 0;
  /// The consistent tangent at the displacement of the last evaluate_residual(). Collective.
  virtual void assemble_tangent() = 0;
  /// du from tangent du = R of the last evaluated residual; `tangent_changed`: the matrix was
  /// re-assembled since the last solve. Convergence at max(rtol ||R||, atol).
  virtual LinearSolveReport solve_tangent(bool tangent_changed, double rtol, double atol,
                                          bool lagged_preconditioner, Vector &du) = 0;
  /// Major symmetry of the tangent (associated flow or elastic).
  virtual bool symmetric_tangent() const = 0;
};

/// A predicted starting displacement (secant extrapolation), tried before the committed one.
struct NewtonPrediction {
  const NewtonSystem::Vector *guess = nullptr; ///< null: none
  double factor = 0;                           ///< load-change ratio it extrapolated with
};

class NewtonSolver {
public:
  using Vector = NewtonSystem::Vector;
  explicit NewtonSolver(const SolverParameters &parameters)
      : parameters_(parameters) {}

  /// Iterates from `u` (in: the committed displacement; out: the last iterate) towards
  /// ||R|| <= residual_tolerance ||F_ext|| (`load_norm`). Fills result's convergence, history,
  /// iteration counts, linear solver, predictor factor and times; never throws on divergence.
  void solve(NewtonSystem &system, Vector &u, const NewtonPrediction &prediction, double load_norm,
             Vector &du, SolveResult &result);

private:
  /// ||R|| at the start: at `u`, or at the prediction when that is accepted (then u := guess).
  double start(NewtonSystem &system, Vector &u, const NewtonPrediction &prediction,
               bool &all_elastic, SolveResult &result) const;
  /// Relative tolerance of the linear solve of iteration `it` (Eisenstat-Walker).
  double linear_tolerance(unsigned it, double r, double previous_r, bool all_elastic,
                          bool symmetric, double &forcing) const;
  /// u += alpha du with alpha from the backtracking line search; false if no step is
  /// acceptable. Updates r and all_elastic, entry's step length and nonmonotone flag.
  bool line_search(NewtonSystem &system, Vector &u, const Vector &du, double &r, bool &all_elastic,
                   bool previous_nonmonotone, NewtonIteration &entry) const;

  const SolverParameters &parameters_;
  /// The matrix held by the system: assembled at all (valid), with every point elastic. An
  /// elastic tangent is reused while every point stays elastic (an elastic body is assembled
  /// and factorised once per mesh).
  bool tangent_valid_ = false;
  bool tangent_elastic_ = false;
};

} // namespace roche::solver
