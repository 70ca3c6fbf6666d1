#include "solver/solver_parameters.h"

#include "base/errors.h"

#include <cmath>
#include <sstream>

namespace roche::solver {

LinearSolverKind parse_linear_solver(const std::string &name) {
  if (name == "auto")
    return LinearSolverKind::automatic;
  if (name == "cg-gamg")
    return LinearSolverKind::cg_gamg;
  if (name == "gmres-gamg")
    return LinearSolverKind::gmres_gamg;
  if (name == "cg-boomeramg")
    return LinearSolverKind::cg_boomeramg;
  if (name == "mumps")
    return LinearSolverKind::mumps;
  throw InputError("Solver/Linear solver must be one of auto|cg-gamg|gmres-gamg|cg-boomeramg|"
                   "mumps, not '" +
                   name + "'");
}

std::string to_string(LinearSolverKind kind) {
  switch (kind) {
  case LinearSolverKind::automatic:
    return "auto";
  case LinearSolverKind::cg_gamg:
    return "cg-gamg";
  case LinearSolverKind::gmres_gamg:
    return "gmres-gamg";
  case LinearSolverKind::cg_boomeramg:
    return "cg-boomeramg";
  case LinearSolverKind::mumps:
    return "mumps";
  }
  return "?";
}

OutputFormat parse_output_format(const std::string &name) {
  if (name == "none")
    return OutputFormat::none;
  if (name == "hdf5")
    return OutputFormat::hdf5;
  if (name == "vtu")
    return OutputFormat::vtu;
  if (name == "both")
    return OutputFormat::both;
  throw InputError("Solver/Output format must be one of none|hdf5|vtu|both, not '" + name + "'");
}

std::string to_string(OutputFormat format) {
  switch (format) {
  case OutputFormat::none:
    return "none";
  case OutputFormat::hdf5:
    return "hdf5";
  case OutputFormat::vtu:
    return "vtu";
  case OutputFormat::both:
    return "both";
  }
  return "?";
}

FieldRepresentation parse_field_representation(const std::string &name) {
  if (name == "linear")
    return FieldRepresentation::linear;
  if (name == "cell average")
    return FieldRepresentation::cell_average;
  throw InputError("Solver/Field representation must be one of linear|cell average, not '" + name +
                   "'");
}

std::string to_string(FieldRepresentation representation) {
  return representation == FieldRepresentation::linear ? "linear" : "cell average";
}

void SolverParameters::declare_parameters(dealii::ParameterHandler &prm) {
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Solver");
  prm.declare_entry("Element degree", "2", Integer(1, 2),
                    "Polynomial degree of the tetrahedral elements (FE_SimplexP): 2 (default) "
                    "or 1. Linear tetrahedra are fast but lock under isochoric plastic flow.");
  prm.declare_entry("Curved boundary", "true", Bool(),
                    "Degree 2 on an analytic shape (sphere, ellipsoid): place the boundary "
                    "nodes on the exact surface (quadratic isoparametric geometry).");
  prm.declare_entry("Residual tolerance", "1e-8", Double(0),
                    "Newton converges when the residual norm falls below this fraction of the "
                    "norm of the external load vector [-].");
  prm.declare_entry("Increment tolerance", "1e-9", Double(0),
                    "Newton also accepts a step whose displacement increment is below this "
                    "fraction of the displacement, when the residual has stagnated within 100x "
                    "the residual tolerance (round-off floor) [-].");
  prm.declare_entry("Maximum Newton iterations", "25", Integer(1, 1000),
                    "Newton iterations per load step before the step is reported as failed "
                    "(the orbit stepper then halves its step).");
  prm.declare_entry("Line search", "true", Bool(),
                    "Backtracking line search on the residual norm (halve the Newton step "
                    "until the residual decreases).");
  prm.declare_entry("Maximum line search steps", "6", Integer(0, 30),
                    "Halvings of the Newton step tried by the line search before the step is "
                    "reported as failed.");
  prm.declare_entry("Predictor", "secant", Selection("secant|none"),
                    "Starting guess of each load step: secant (extrapolate the last two "
                    "committed displacements along the change of the load vector; kept only "
                    "when it lowers the starting residual) or none (the committed "
                    "displacement).");
  prm.declare_entry("Adaptive linear tolerance", "true", Bool(),
                    "Inexact Newton (Eisenstat-Walker forcing): solve each linear system only "
                    "as accurately as the Newton residual's progress warrants - relative "
                    "tolerance 0.5 (r_k/r_k-1)^2, between 'Linear tolerance' and 'Maximum "
                    "forcing term' - and never below a tenth of the Newton target.");
  prm.declare_entry("Maximum forcing term", "1e-2", Double(0, 1),
                    "Loosest relative tolerance of a linear solve under the adaptive linear "
                    "tolerance [-].");
  prm.declare_entry("Linear solver", "auto",
                    Selection("auto|cg-gamg|gmres-gamg|cg-boomeramg|mumps"),
                    "Linear solver of each Newton step: auto (MUMPS below the direct-solver "
                    "limit, else CG+GAMG for a symmetric tangent and GMRES+GAMG for a "
                    "non-symmetric one), cg-gamg, gmres-gamg, cg-boomeramg, or mumps (direct, "
                    "rigid modes removed by six Lagrange constraints).");
  prm.declare_entry("Linear tolerance", "1e-10", Double(0, 1),
                    "Relative residual reduction of each iterative linear solve [-].");
  prm.declare_entry("Maximum linear iterations", "2000", Integer(1),
                    "Iterations of the Krylov solver before it is declared failed (auto then "
                    "falls back to MUMPS when the problem is small enough).");
  prm.declare_entry("Direct solver limit (DOFs)", "2000", Integer(0),
                    "auto uses the direct solver (MUMPS) up to this many degrees of freedom.");
  prm.declare_entry(
      "Self-gravity at nodes", "false", Bool(),
      "Evaluate self-gravity once at the mesh nodes and interpolate it to the "
      "quadrature points with the element basis (P2: ~6x fewer evaluations of the "
      "exact polyhedral field; max stress change 0.2 % on Phobos at 2 km, docs/solver.md), "
      "instead of at every quadrature point.");
  prm.declare_entry("Output format", "hdf5", Selection("none|hdf5|vtu|both"),
                    "Field output per solve: HDF5 + XDMF (ParaView), VTU, both, or none.");
  prm.declare_entry("Field representation", "linear", Selection("linear|cell average"),
                    "How the quadrature-point fields (stress, I1, sqrt(J2), utilisation, "
                    "plastic strain, body force) are written: linear (per cell, the L2 "
                    "projection onto discontinuous linear functions; for elastic P2 on straight "
                    "cells the FE stress itself) or cell average (one value per cell).");
  prm.leave_subsection();
}

void SolverParameters::parse_parameters(dealii::ParameterHandler &prm) {
  prm.enter_subsection("Solver");
  element_degree = prm.get_integer("Element degree");
  curved_boundary = prm.get_bool("Curved boundary");
  residual_tolerance = prm.get_double("Residual tolerance");
  increment_tolerance = prm.get_double("Increment tolerance");
  max_newton_iterations = prm.get_integer("Maximum Newton iterations");
  line_search = prm.get_bool("Line search");
  max_line_search_steps = prm.get_integer("Maximum line search steps");
  secant_predictor = prm.get("Predictor") == "secant";
  adaptive_linear_tolerance = prm.get_bool("Adaptive linear tolerance");
  maximum_forcing = prm.get_double("Maximum forcing term");
  linear_solver = parse_linear_solver(prm.get("Linear solver"));
  linear_tolerance = prm.get_double("Linear tolerance");
  max_linear_iterations = prm.get_integer("Maximum linear iterations");
  direct_solver_limit = prm.get_integer("Direct solver limit (DOFs)");
  self_gravity_at_nodes = prm.get_bool("Self-gravity at nodes");
  output_format = parse_output_format(prm.get("Output format"));
  field_representation = parse_field_representation(prm.get("Field representation"));
  prm.leave_subsection();
  validate();
}

void SolverParameters::validate() const {
  if (element_degree != 1 && element_degree != 2)
    throw InputError("Solver/Element degree must be 1 or 2");
  if (!(residual_tolerance > 0 && residual_tolerance < 1))
    throw InputError("Solver/Residual tolerance must lie in (0, 1)");
  if (!(increment_tolerance > 0 && increment_tolerance < 1))
    throw InputError("Solver/Increment tolerance must lie in (0, 1)");
  if (max_newton_iterations < 1)
    throw InputError("Solver/Maximum Newton iterations must be >= 1");
  if (!(linear_tolerance > 0 && linear_tolerance < 1))
    throw InputError("Solver/Linear tolerance must lie in (0, 1)");
  if (!(maximum_forcing > 0 && maximum_forcing < 1))
    throw InputError("Solver/Maximum forcing term must lie in (0, 1)");
  if (max_linear_iterations < 1)
    throw InputError("Solver/Maximum linear iterations must be >= 1");
}

std::string SolverParameters::describe() const {
  std::ostringstream s;
  s << "P" << element_degree << " tetrahedra" << (curved_boundary ? " (curved boundary)" : "")
    << ", Newton tol " << residual_tolerance << " (max " << max_newton_iterations << ", "
    << (line_search ? "line search" : "no line search") << "), linear " << to_string(linear_solver)
    << " tol " << linear_tolerance;
  if (adaptive_linear_tolerance)
    s << " (adaptive, forcing <= " << maximum_forcing << ")";
  if (secant_predictor)
    s << ", secant predictor";
  return s.str();
}

} // namespace roche::solver
