#pragma once
// Internal: the data of FreeBodyProblem, shared by its translation units (setup and Newton in
// free_body_problem.cc, field output in free_body_output.cc). Not part of the public API.
#include "solver/free_body_problem.h"
#include "solver/linear_solver.h"
#include "solver/rigid_body_modes.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <vector>

namespace roche::solver {

/// Everything a quadrature point carries.
struct QuadraturePointData {
  dealii::Point<3> x;                ///< mapped position [m]
  double JxW = 0;                    ///< [m^3]
  double density = 0;                ///< [kg m^-3], BodyLoads' density (field) here, mass-corrected
  dealii::Tensor<1, 3> self_gravity; ///< cached once per mesh [m s^-2]
  dealii::Tensor<1, 3> body_force;   ///< equilibrated total b of the current load [m s^-2]
  materials::MaterialPointState committed;
  materials::MaterialPointState trial;
  // What the fields were at the last commit (rollback restores them without a re-assembly).
  dealii::SymmetricTensor<2, 3> committed_strain, committed_stress;
  double committed_utilisation = 0;
  materials::ReturnRegion committed_region = materials::ReturnRegion::elastic;
  dealii::SymmetricTensor<2, 3> strain;
  dealii::SymmetricTensor<2, 3> stress;
  double utilisation = 0;
  double yield_value = 0;
  materials::ReturnRegion region = materials::ReturnRegion::elastic;
};

struct FreeBodyProblem::Impl {
  Impl(MPI_Comm comm, const SolverParameters &parameters,
       std::shared_ptr<const materials::StressUpdate> material, BodyLoads loads,
       SurfaceProjection projection);

  MPI_Comm comm;
  SolverParameters parameters;
  std::shared_ptr<const materials::StressUpdate> material;
  BodyLoads loads;
  SurfaceProjection projection;
  dealii::ConditionalOStream pcout;
  mutable dealii::TimerOutput timer;

  std::unique_ptr<dealii::parallel::fullydistributed::Triangulation<3>> own_triangulation;
  const dealii::Triangulation<3> *triangulation = nullptr;
  std::unique_ptr<dealii::FESystem<3>> fe;
  std::unique_ptr<dealii::DoFHandler<3>> dof_handler;
  std::unique_ptr<dealii::Mapping<3>> mapping;
  bool curved = false;
  /// Mapped position of every locally relevant DoF's node, component by component (the Euler
  /// vector of the quadratic mapping; full length, entries outside the relevant set unused).
  dealii::Vector<double> node_positions;
  std::unique_ptr<dealii::Quadrature<3>> quadrature;
  std::unique_ptr<dealii::Quadrature<2>> face_quadrature;
  dealii::IndexSet owned_dofs, relevant_dofs;
  dealii::AffineConstraints<double> constraints; ///< empty: a free body has none

  dealii::PETScWrappers::MPI::SparseMatrix matrix;
  dealii::PETScWrappers::MPI::Vector solution;           ///< trial displacement (owned)
  dealii::PETScWrappers::MPI::Vector committed_solution; ///< last committed (owned)
  dealii::PETScWrappers::MPI::Vector external_load;      ///< F_ext of the current solve
  dealii::PETScWrappers::MPI::Vector residual;           ///< F_ext - F_int
  dealii::PETScWrappers::MPI::Vector increment;
  dealii::PETScWrappers::MPI::Vector ghosted; ///< scratch with ghosts, for cell access
  // Secant predictor: the solution and load of the two last commits.
  dealii::PETScWrappers::MPI::Vector previous_solution; ///< committed before the last commit
  dealii::PETScWrappers::MPI::Vector committed_load, previous_load;
  /// Committed states known to the predictor (it needs 2). The unloaded start (u = 0 under
  /// F = 0) counts as the first, so the second ramp increment is already extrapolated.
  unsigned n_commits = 1;

  std::unique_ptr<RigidBodyModes> modes;
  std::unique_ptr<LinearSolver> linear_solver;

  std::vector<QuadraturePointData> points;
  /// First index into `points` of each locally owned active cell, by active_cell_index().
  std::vector<unsigned> cell_offset;
  unsigned n_q = 0;

  bool matrix_valid = false;
  bool matrix_elastic = false; ///< assembled with every point in the elastic region
  bool last_converged = false;
  bool has_trial = false;
  std::array<double, 6> last_multipliers{};
  SolveResult last_solve;

  ProblemInfo info;

  // Setup
  void setup_mesh(const dealii::Triangulation<3> &mesh);
  void setup_dofs();
  void setup_quadrature_points();
  void setup_rigid_modes();

  /// b at every quadrature point for (d, factor), equilibrated; assembles external_load.
  LoadBalance assemble_external_load(double distance, double load_factor);
  /// residual = F_ext - F_int(u) with trial stress updates at every point; ||residual||.
  /// `all_elastic` tells whether every point stayed in the elastic region.
  double assemble_residual(const dealii::PETScWrappers::MPI::Vector &u, bool &all_elastic);
  /// Consistent tangent at u (trial states recomputed).
  void assemble_matrix(const dealii::PETScWrappers::MPI::Vector &u, bool &all_elastic);
  /// The secant starting guess for the current external load, or false when there is none
  /// (fewer than two commits, load change not along the last one).
  bool secant_prediction(dealii::PETScWrappers::MPI::Vector &guess, double &factor) const;
  /// Field statistics of the trial state into `result`.
  void compute_statistics(SolveResult &result);
};

} // namespace roche::solver
