// What the orbit stepper relies on: a failed solve is a reported result (no exception, no NaN),
// rollback() restores the committed state, commit() keeps the plastic history, checkpoints
// round-trip; and the Solver section parses and rejects impossible values.
#include "base/errors.h"
#include "materials/make_stress_update.h"
#include "solver/free_body_problem.h"
#include "solver/solver_parameters.h"
#include "solver_test_support.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace roche::solver {
namespace {

constexpr double a = 1, b = 2, C = 1e5, phi = 30 * M_PI / 180;

/// The shell's Drucker-Prager material (cohesion C, associated, friction angle phi).
std::shared_ptr<const materials::StressUpdate> shell_material() {
  materials::MaterialParameters m;
  m.youngs_modulus = 1e8;
  m.poisson_ratio = 0.3;
  m.cohesion = C;
  m.friction_angle = m.dilatancy_angle = phi;
  return materials::make_stress_update(m);
}

/// The hollow sphere under the Mohr-Coulomb limit pressure on its inner face.
std::unique_ptr<FreeBodyProblem>
coarse_shell(const SolverParameters &prm = {},
             std::shared_ptr<const materials::StressUpdate> material = shell_material()) {
  dealii::Triangulation<3> mesh;
  test::make_shell(mesh, a, b, 0);
  const double p = test::mohr_coulomb_sphere_limit_pressure(a, b, C, phi);
  BodyLoads loads;
  loads.density = 1000;
  loads.tractions.push_back(
      {0, [p](const dealii::Point<3> &, const dealii::Tensor<1, 3> &n) { return -p * n; }});
  return std::make_unique<FreeBodyProblem>(MPI_COMM_WORLD, mesh, prm, std::move(material), loads,
                                           test::shell_projection(a, b));
}

double sum_of_accumulated_plastic_strain(const FreeBodyProblem &problem) {
  double s = 0;
  problem.for_each_quadrature_point(
      [&](const QuadraturePointView &q) { s += q.state.accumulated_plastic_strain * q.JxW; });
  return s;
}

TEST(SolverInterface, FailureIsReportedAndRollbackRestoresTheCommittedState) {
  auto problem = coarse_shell();
  const SolveResult first = problem->solve(0, 0.7);
  ASSERT_TRUE(first.converged) << first.failure_reason;
  EXPECT_GT(first.plastic_volume_fraction, 0);
  problem->commit();
  const double committed_plastic = sum_of_accumulated_plastic_strain(*problem);
  EXPECT_GT(committed_plastic, 0);

  // Far beyond the limit pressure: no equilibrium exists.
  const SolveResult failed = problem->solve(0, 2.0);
  EXPECT_FALSE(failed.converged);
  EXPECT_FALSE(failed.failure_reason.empty());
  for (const auto &it : failed.history)
    EXPECT_TRUE(std::isfinite(it.residual));
  EXPECT_THROW(problem->commit(), ComputationError);
  problem->rollback();
  EXPECT_DOUBLE_EQ(sum_of_accumulated_plastic_strain(*problem), committed_plastic);

  // From the committed state the next small step converges, and starts from it (few iterations).
  const SolveResult next = problem->solve(0, 0.75);
  ASSERT_TRUE(next.converged) << next.failure_reason;
  EXPECT_GT(next.max_plastic_strain_increment, 0);
  EXPECT_GT(next.displacement_increment_norm, 0);
  EXPECT_LT(next.displacement_increment_norm, next.displacement_norm);
  const SolveResult step = problem->solve_at(0, 0.75);
  EXPECT_TRUE(step.converged);
  EXPECT_NEAR(step.plastic_volume_fraction, next.plastic_volume_fraction, 1e-12);
}

/// A material that counts its return-map evaluations.
class CountingStressUpdate final : public materials::StressUpdate {
public:
  explicit CountingStressUpdate(std::shared_ptr<const materials::StressUpdate> inner)
      : inner_(std::move(inner)) {}
  materials::StressUpdateResult update(const materials::Strain &strain,
                                       const materials::MaterialPointState &old) const override {
    ++calls;
    return inner_->update(strain, old);
  }
  bool symmetric_tangent() const override { return inner_->symmetric_tangent(); }
  materials::Tangent elastic_tangent() const override { return inner_->elastic_tangent(); }
  std::string describe() const override { return inner_->describe(); }
  mutable unsigned long calls = 0;

private:
  std::shared_ptr<const materials::StressUpdate> inner_;
};

// One return map per quadrature point per residual evaluation, none in the tangent assembly:
// with full Newton steps (no line search, no predictor) a plastic solve evaluates the residual
// once at the start and once per Newton iteration, and assembles a new (plastic) tangent in
// every iteration; the tangent reuses the return map of the residual at the same displacement.
TEST(SolverInterface, OneReturnMapPerPointPerNewtonIteration) {
  SolverParameters prm;
  prm.line_search = false;
  prm.secant_predictor = false;
  auto material = std::make_shared<CountingStressUpdate>(shell_material());
  auto shell = coarse_shell(prm, material);
  FreeBodyProblem &problem = *shell;
  material->calls = 0;
  const SolveResult r = problem.solve(0, 0.7);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  ASSERT_GT(r.plastic_volume_fraction, 0);
  unsigned assembled = 0;
  for (const auto &it : r.history)
    assembled += it.iteration < r.newton_iterations && !it.tangent_reused ? 1 : 0;
  ASSERT_GT(r.newton_iterations, 1u);
  EXPECT_GT(assembled, 1u); // plastic tangents were assembled (a second pass would show)
  unsigned long local_points = 0;
  problem.for_each_quadrature_point([&](const QuadraturePointView &) { ++local_points; });
  EXPECT_EQ(material->calls, local_points * (1 + r.newton_iterations));
}

TEST(SolverInterface, CheckpointRoundTrips) {
  const auto file = std::filesystem::temp_directory_path() / "roche_solver_checkpoint_test.bin";
  auto problem = coarse_shell();
  ASSERT_TRUE(problem->solve(0, 0.8).converged);
  problem->commit();
  const CheckpointStamp stamp{"run-1", "key", 7};
  problem->save_checkpoint(file, stamp);
  auto restored = coarse_shell();
  // Another run's or another moment's file is refused with one line naming it.
  for (const CheckpointStamp &other :
       {CheckpointStamp{"run-2", "key", 7}, CheckpointStamp{"run-1", "key", 8}}) {
    try {
      restored->load_checkpoint(file, other);
      ADD_FAILURE() << "a foreign checkpoint was accepted";
    } catch (const roche::InputError &e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
  restored->load_checkpoint(file, stamp);
  EXPECT_DOUBLE_EQ(sum_of_accumulated_plastic_strain(*restored),
                   sum_of_accumulated_plastic_strain(*problem));
  const SolveResult r1 = problem->solve(0, 0.85), r2 = restored->solve(0, 0.85);
  ASSERT_TRUE(r1.converged && r2.converged);
  EXPECT_NEAR(r1.max_displacement, r2.max_displacement, 1e-12 * r1.max_displacement);
  std::filesystem::remove(file);
}

TEST(SolverParameters, ParsesAndValidates) {
  dealii::ParameterHandler prm;
  SolverParameters::declare_parameters(prm);
  prm.parse_input_from_string("subsection Solver\n"
                              "  set Element degree = 1\n"
                              "  set Linear solver = gmres-gamg\n"
                              "  set Output format = both\n"
                              "  set Field representation = cell average\n"
                              "end\n");
  SolverParameters p;
  p.parse_parameters(prm);
  EXPECT_EQ(p.element_degree, 1u);
  EXPECT_EQ(p.linear_solver, LinearSolverKind::gmres_gamg);
  EXPECT_EQ(p.output_format, OutputFormat::both);
  EXPECT_EQ(p.field_representation, FieldRepresentation::cell_average);
  EXPECT_EQ(SolverParameters().field_representation, FieldRepresentation::linear);
  EXPECT_THROW(parse_linear_solver("ilu"), InputError);
  EXPECT_THROW(parse_field_representation("quadratic"), InputError);
  SolverParameters bad;
  bad.residual_tolerance = 0;
  EXPECT_THROW(bad.validate(), InputError);
}

} // namespace
} // namespace roche::solver
