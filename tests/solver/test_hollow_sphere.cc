// Thick hollow sphere a <= r <= b under internal pressure, free (the pressure is self-balanced):
// elastic = Lame; elastic-perfectly plastic Drucker-Prager (outer cone) collapses at the
// Mohr-Coulomb limit pressure (docs/solver.md §5.2); Newton converges quadratically near a
// plastic solution.
#include "materials/make_stress_update.h"
#include "solver/free_body_problem.h"
#include "solver/load_ramp.h"
#include "solver_test_support.h"

#include <deal.II/base/utilities.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

namespace roche::solver {
namespace {

constexpr double a = 1.0, b = 2.0;          // [m]
constexpr double E = 1e8, nu = 0.3;         // [Pa], [-]
constexpr double cohesion = 1e5;            // [Pa]
constexpr double phi = 30.0 * M_PI / 180.0; // [rad]
constexpr double rho = 1000;                // [kg m^-3], only weights the rigid modes

BodyLoads pressure_load(double p) {
  BodyLoads loads;
  loads.density = rho;
  SurfaceTraction inner;
  inner.boundary_id = 0;
  inner.traction = [p](const dealii::Point<3> &, const dealii::Tensor<1, 3> &n) {
    return -p * n; // n points out of the body, i.e. towards the cavity's centre
  };
  loads.tractions.push_back(inner);
  return loads;
}

std::shared_ptr<const materials::StressUpdate> drucker_prager_outer() {
  materials::MaterialParameters m;
  m.model = "drucker-prager";
  m.youngs_modulus = E;
  m.poisson_ratio = nu;
  m.cohesion = cohesion;
  m.friction_angle = phi;
  m.dilatancy_angle = phi;
  m.associated = true;
  m.matching = materials::ConeMatching::outer;
  return materials::make_stress_update(m);
}

TEST(HollowSphere, ElasticSolutionIsLame) {
  std::vector<double> errors, widths;
  for (unsigned level = 0; level < 2; ++level) {
    dealii::Triangulation<3> mesh;
    test::make_shell(mesh, a, b, level);
    const double p = 1e4;
    SolverParameters prm;
    FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, test::elastic_law(E, nu), pressure_load(p),
                            test::shell_projection(a, b));
    const SolveResult result = problem.solve(0, 1);
    ASSERT_TRUE(result.converged) << result.failure_reason;
    // A closed pressurised cavity exerts no net force or torque: nothing to remove.
    EXPECT_LT(result.load_balance.removed_force_fraction, 1e-12);
    EXPECT_LT(result.load_balance.removed_torque_fraction, 1e-12);
    double e2 = 0, s2 = 0;
    problem.for_each_quadrature_point([&](const QuadraturePointView &q) {
      const auto exact = test::lame_sphere_stress(q.x, a, b, p);
      e2 += dealii::Utilities::fixed_power<2>((q.stress - exact).norm()) * q.JxW;
      s2 += dealii::Utilities::fixed_power<2>(exact.norm()) * q.JxW;
    });
    const double error = std::sqrt(e2 / s2);
    std::cout << "Lame sphere, P2, " << problem.info().n_dofs << " DOFs (" << result.linear_solver
              << "): relative L2 stress error " << error << "\n";
    errors.push_back(error);
    widths.push_back(std::cbrt(problem.info().volume / problem.info().n_cells));
  }
  // P2: the L2 stress error falls as h^2 (measured 0.261, 0.0786, 0.0226 on levels 0, 1, 2:
  // rates 1.75 and 1.8; the coarsest mesh has one hexahedron across the wall).
  const double rate = std::log(errors[0] / errors[1]) / std::log(widths[0] / widths[1]);
  std::cout << "  rate " << rate << "\n";
  EXPECT_GE(rate, 1.6);
  EXPECT_LT(errors[1], 0.085);
}

TEST(HollowSphere, LimitPressureMatchesMohrCoulomb) {
  dealii::Triangulation<3> mesh;
  test::make_shell(mesh, a, b, 1); // level 0 (one hexahedron across) overestimates by 5 %
  const double p_limit = test::mohr_coulomb_sphere_limit_pressure(a, b, cohesion, phi);
  SolverParameters prm;
  prm.max_newton_iterations = 15;
  FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, drucker_prager_outer(), pressure_load(p_limit),
                          test::shell_projection(a, b));
  // Load control in fractions of the closed-form limit: 0.4, then 0.2, halved on failure.
  LoadRampSettings search;
  search.first_increment = 0.4;
  search.increment = 0.2;
  search.target = std::numeric_limits<double>::infinity();
  search.min_increment = 0.004;
  search.max_attempts = 40;
  std::cout << "hollow sphere, P2, " << problem.info().n_dofs << " DOFs, p_MC = " << p_limit
            << " Pa\n";
  const LoadRampResult ramp =
      ramp_load(problem, 0, search, [&](double load_factor, const SolveResult &r) {
        std::cout << "  p/p_MC = " << std::setw(8) << load_factor
                  << (r.converged ? "  ok " : "  failed") << "  Newton " << r.newton_iterations
                  << "  f_p " << r.plastic_volume_fraction << "  max |u| " << r.max_displacement
                  << "  linear iterations " << r.linear_iterations << "  " << r.failure_reason
                  << "\n";
      });
  const double factor = ramp.load_factor;
  std::cout << "  limit pressure: FE " << factor * p_limit << " Pa (bracket [" << factor << ", "
            << factor + 2 * ramp.increment << "] x p_MC), relative error " << factor - 1 << "\n";
  EXPECT_NEAR(factor, 1.0, 0.02);
}

TEST(HollowSphere, NewtonConvergesQuadraticallyOnPlasticState) {
  dealii::Triangulation<3> mesh;
  test::make_shell(mesh, a, b, 1);
  const double p_limit = test::mohr_coulomb_sphere_limit_pressure(a, b, cohesion, phi);
  SolverParameters prm;
  prm.residual_tolerance = 1e-13;
  prm.linear_solver = LinearSolverKind::mumps; // exact linear solves: only Newton's error shows
  FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, drucker_prager_outer(), pressure_load(p_limit),
                          test::shell_projection(a, b));
  ASSERT_TRUE(problem.solve(0, 0.6).converged);
  problem.commit();
  const SolveResult r = problem.solve(0, 0.75);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  EXPECT_GT(r.plastic_volume_fraction, 0.2);
  std::cout << "Newton on the plastic hollow sphere (p = 0.75 p_MC, f_p = "
            << r.plastic_volume_fraction << "): relative residuals\n";
  for (const auto &it : r.history)
    std::cout << "  " << it.iteration << "  " << it.relative_residual << "  (step "
              << it.step_length << ")\n";
  // Rate log(e_k+1 / e_k) / log(e_k / e_k-1) over the last iterations above round-off.
  const auto &h = r.history;
  double best_rate = 0;
  for (std::size_t k = 2; k < h.size(); ++k) {
    if (h[k].relative_residual < 1e-14)
      break;
    const double rate = std::log(h[k].relative_residual / h[k - 1].relative_residual) /
                        std::log(h[k - 1].relative_residual / h[k - 2].relative_residual);
    std::cout << "  rate at iteration " << k << ": " << rate << "\n";
    best_rate = std::max(best_rate, rate);
  }
  EXPECT_GE(best_rate, 1.8);
}

} // namespace
} // namespace roche::solver
