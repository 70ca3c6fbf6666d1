// Self-gravitating homogeneous compressible elastic sphere, free (no supports): the FE stresses
// converge to the closed form (docs/solver.md §5.1) at the rate of the element degree.
#include "solver/free_body_problem.h"
#include "solver_test_support.h"

#include <deal.II/base/utilities.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace roche::solver {
namespace {

struct SphereErrors {
  unsigned long n_dofs = 0;
  double h = 0;                  ///< (V / N_cells)^(1/3) [m]
  double stress_error = 0;       ///< ||sigma_h - sigma|| / ||sigma|| (L2 over the mapped mesh)
  double displacement_error = 0; ///< max_nodes |u_h - u| / max |u|
  double iterations = 0;
  double volume_error = 0; ///< of the mapped mesh
};

constexpr double R = 10e3, rho = 1861, E = 1e8, nu = 0.25;

SphereErrors solve_sphere(unsigned degree, unsigned refinements) {
  dealii::Triangulation<3> mesh;
  test::make_ball(mesh, R, refinements);
  SolverParameters prm;
  prm.element_degree = degree;
  prm.linear_solver = LinearSolverKind::cg_gamg;
  BodyLoads loads;
  loads.density = rho;
  loads.self_gravity = std::make_shared<test::SphereGravity>(rho);
  FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, test::elastic_law(E, nu), loads,
                          ellipsoid_projection(R, R, R));
  const SolveResult result = problem.solve(0, 1);
  EXPECT_TRUE(result.converged) << result.failure_reason;
  const test::FieldErrors field = test::relative_field_errors(
      problem,
      [](const dealii::Point<3> &x) { return test::gravitating_sphere_stress(x, R, rho, nu); },
      [](const dealii::Point<3> &x) {
        return test::gravitating_sphere_displacement(x, R, rho, E, nu);
      });
  SphereErrors errors;
  const auto info = problem.info();
  errors.n_dofs = info.n_dofs;
  errors.h = std::cbrt(info.volume / info.n_cells);
  errors.stress_error = field.stress;
  errors.displacement_error = field.displacement;
  errors.iterations = result.linear_iterations;
  errors.volume_error = info.volume / (4.0 / 3 * M_PI * R * R * R) - 1;
  return errors;
}

void check_rate(unsigned degree, unsigned first_level) {
  std::vector<SphereErrors> errors;
  for (unsigned level = first_level; level < first_level + 3; ++level)
    errors.push_back(solve_sphere(degree, level));
  std::cout << "P" << degree << " gravitating sphere: DOFs, h [m], L2 stress error, max nodal "
            << "displacement error, CG iterations, volume error, rate\n";
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double rate = i == 0 ? 0
                               : std::log(errors[i - 1].stress_error / errors[i].stress_error) /
                                     std::log(errors[i - 1].h / errors[i].h);
    std::cout << "  " << errors[i].n_dofs << "  " << errors[i].h << "  " << errors[i].stress_error
              << "  " << errors[i].displacement_error << "  " << errors[i].iterations << "  "
              << errors[i].volume_error << "  " << rate << "\n";
    if (i > 0) {
      EXPECT_GE(rate, 0.9 * degree) << "between meshes " << i - 1 << " and " << i;
    }
  }
  // Nodal displacements converge too (one order faster than the stresses; measured 1.0 % for
  // P1 and 0.10 % for P2 on the finest mesh).
  EXPECT_LT(errors.back().displacement_error, degree == 1 ? 0.015 : 0.0015);
}

TEST(GravitatingSphere, LinearTetrahedraConvergeAtRateOne) {
  check_rate(1, 1);
}

TEST(GravitatingSphere, QuadraticTetrahedraConvergeAtRateTwo) {
  check_rate(2, 0);
}

} // namespace
} // namespace roche::solver
