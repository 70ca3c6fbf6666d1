#pragma once
// The `Solver` section of a case file: discretisation, Newton and linear-solver settings of the
// free-body finite-element problem (docs/solver.md).
#include <deal.II/base/parameter_handler.h>

#include <string>

namespace roche::solver {

enum class LinearSolverKind {
  automatic,    ///< chosen by problem size and tangent symmetry (reported)
  cg_gamg,      ///< CG + PETSc GAMG, rigid-body near-null space (symmetric tangent only)
  gmres_gamg,   ///< GMRES + GAMG (non-symmetric tangent: non-associated flow)
  cg_boomeramg, ///< CG + hypre BoomerAMG (nodal coarsening, rigid-body interpolation vectors)
  mumps         ///< sparse direct LU with six Lagrange constraints on the rigid modes
};
LinearSolverKind parse_linear_solver(const std::string &name);
std::string to_string(LinearSolverKind kind);

enum class OutputFormat { none, hdf5, vtu, both };
OutputFormat parse_output_format(const std::string &name);
std::string to_string(OutputFormat format);

/// How the quadrature-point fields (stress, strain, utilisation, ...) are written: per cell
/// linear (the L2 projection onto discontinuous P1, docs/solver.md#output) or cell averages.
enum class FieldRepresentation { linear, cell_average };
FieldRepresentation parse_field_representation(const std::string &name);
std::string to_string(FieldRepresentation representation);

struct SolverParameters {
  unsigned element_degree = 2; ///< FE_SimplexP degree, 1 or 2
  /// With degree 2 and an analytic shape (sphere, ellipsoid): quadratic (isoparametric)
  /// geometry, boundary nodes on the exact surface.
  bool curved_boundary = true;

  double residual_tolerance = 1e-8;  ///< Newton: ||R|| <= tol ||F_ext||
  double increment_tolerance = 1e-9; ///< Newton: ||du|| <= tol ||u|| (with a stagnated residual)
  unsigned max_newton_iterations = 25;
  bool line_search = true;
  unsigned max_line_search_steps = 6; ///< halvings of the Newton step
  /// Start each load step from the secant extrapolation of the last two committed solutions
  /// (kept only when it lowers the starting residual), else from the committed solution.
  bool secant_predictor = true;
  /// Inexact Newton (Eisenstat-Walker): linear tolerance from the Newton residual's progress,
  /// between `linear_tolerance` and `maximum_forcing`.
  bool adaptive_linear_tolerance = true;
  double maximum_forcing = 1e-2;

  LinearSolverKind linear_solver = LinearSolverKind::automatic;
  double linear_tolerance = 1e-10; ///< relative residual of each linear solve
  unsigned max_linear_iterations = 2000;
  /// `automatic` uses MUMPS below this many DOFs (and as the fallback when AMG fails).
  unsigned direct_solver_limit = 2000;

  /// Evaluate self-gravity at the nodes and interpolate it to the quadrature points with the
  /// element basis, instead of at every quadrature point (P2: ~6x fewer evaluations).
  bool self_gravity_at_nodes = false;

  OutputFormat output_format = OutputFormat::hdf5;
  FieldRepresentation field_representation = FieldRepresentation::linear;

  /// Depth of the surface skin below which yield counts for the onset measures [m]
  /// (SolveResult::max_utilisation_below_skin). Set from Orbit/Onset skin depth (km) by the
  /// application, not read from the Solver section.
  double onset_skin_depth = 0;

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Reads the Solver section; throws InputError naming the parameter on impossible values.
  void parse_parameters(dealii::ParameterHandler &prm);
  /// Checks the values (also after programmatic construction).
  void validate() const;
  std::string describe() const;
};

} // namespace roche::solver
