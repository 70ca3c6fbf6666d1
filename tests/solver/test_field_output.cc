// Part of the np 2 suite (any process count works). The fields written to HDF5 hold the stress at
// the resolution the solver computed it: the elastic Phobos DEEVE (P2, curved boundary) at its
// present orbit under self-gravity, quadrupole tide and rotation has an exact polynomial solution
// (elastic_ellipsoid.h); probed like a viewer does (linear interpolation in the written
// tetrahedra), the linear representation matches it at interior points within a tolerance that
// the cell averages miss (the stress is quadratic and extremal at the centre, so the average of
// any cell around the centre lies below it). Both processes' cells must be in the file.
#include "base/constants.h"
#include "elastic_ellipsoid.h"
#include "field_file_probe.h"
#include "loads/ellipsoid_gravity.h"
#include "loads/point_mass_tide.h"
#include "materials/make_stress_update.h"
#include "solver/free_body_problem.h"
#include "solver_test_support.h"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

namespace roche::solver {
namespace {

const std::array<double, 3> axes{constants::phobos_deeve_a, constants::phobos_deeve_b,
                                 constants::phobos_deeve_c};

TEST(ElasticEllipsoid, SphereLimitIsTheGravitatingSphere) {
  constexpr double R = 10e3, rho = 1861, E = 1e8, nu = 0.25;
  const double B = -4.0 / 3.0 * M_PI * constants::G * rho;
  const test::ElasticEllipsoid exact({R, R, R}, {rho * B, rho * B, rho * B}, E, nu);
  EXPECT_LT(exact.residual(), 1e-12);
  const double scale = test::gravitating_sphere_stress(dealii::Point<3>(), R, rho, nu).norm();
  for (const dealii::Point<3> x : {dealii::Point<3>(), dealii::Point<3>(3e3, -2e3, 5e3),
                                   dealii::Point<3>(0, 0, R), dealii::Point<3>(6e3, 6e3, 0)})
    EXPECT_LT((exact.stress(x) - test::gravitating_sphere_stress(x, R, rho, nu)).norm(),
              1e-10 * scale)
        << "at " << x;
}

struct Probed {
  std::array<double, 4> error{}; ///< |sigma_file - sigma_exact| / |sigma_exact(0)| per point
  double fe_error = 0;           ///< the same for the FE stress at the quadrature points (L2)
  /// max |sigma_file - sigma_FE| / |sigma_exact(0)| at the quadrature points well inside
  /// (ellipsoidal radius < 0.5: straight cells)
  double representation_error = 0;
};

/// Solves the elastic DEEVE, writes its fields in `representation` and probes the file.
Probed probe_written_stress(FieldRepresentation representation,
                            const std::array<dealii::Point<3>, 4> &points) {
  dealii::Triangulation<3> mesh;
  test::make_ellipsoid(mesh, axes[0], axes[1], axes[2], 1);
  SolverParameters prm;
  prm.linear_tolerance = 1e-12;
  prm.residual_tolerance = 1e-11;
  prm.field_representation = representation;
  BodyLoads loads;
  loads.density = constants::phobos_density;
  auto gravity = std::make_shared<loads::EllipsoidGravity>(axes, loads.density);
  loads.self_gravity = gravity;
  loads.orbital_field = std::make_shared<loads::PointMassTide>(
      constants::mars_GM, constants::G * gravity->mass(), loads::TideModel::quadrupole);
  FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, test::elastic_law(1e8, 0.25), loads,
                          ellipsoid_projection(axes[0], axes[1], axes[2]));
  const auto result = problem.solve(2.766 * constants::mars_mean_radius, 1.0);
  EXPECT_TRUE(result.converged) << result.failure_reason;

  // The body force the solver applied, rho b_i = rho B_i x_i: B_i by least squares over the
  // quadrature points (the load is linear, so this is exact up to the equilibration).
  std::array<double, 3> num{}, den{};
  problem.for_each_quadrature_point([&](const QuadraturePointView &q) {
    for (unsigned i = 0; i < 3; ++i) {
      num[i] += q.JxW * q.density * q.body_force[i] * q.x[i];
      den[i] += q.JxW * q.x[i] * q.x[i];
    }
  });
  std::array<double, 3> rho_B{};
  for (unsigned i = 0; i < 3; ++i)
    rho_B[i] = dealii::Utilities::MPI::sum(num[i], MPI_COMM_WORLD) /
               dealii::Utilities::MPI::sum(den[i], MPI_COMM_WORLD);
  const test::ElasticEllipsoid exact(axes, rho_B, 1e8, 0.25);
  EXPECT_LT(exact.residual(), 1e-10);
  const double scale = exact.stress(dealii::Point<3>()).norm();

  Probed p;
  double e2 = 0, v = 0;
  problem.for_each_quadrature_point([&](const QuadraturePointView &q) {
    e2 += q.JxW * dealii::Utilities::fixed_power<2>((q.stress - exact.stress(q.x)).norm());
    v += q.JxW;
  });
  p.fe_error = std::sqrt(dealii::Utilities::MPI::sum(e2, MPI_COMM_WORLD) /
                         dealii::Utilities::MPI::sum(v, MPI_COMM_WORLD)) /
               scale;

  const auto tag = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, static_cast<int>(getpid()));
  const auto directory =
      std::filesystem::temp_directory_path() / ("roche-field-output-" + std::to_string(tag));
  problem.write_fields(directory, "deeve", OutputFormat::hdf5);
  MPI_Barrier(MPI_COMM_WORLD);
  const test::FieldFileProbe file((directory / "deeve.h5").string(),
                                  test::FieldFileProbe::stress_fields());
  EXPECT_EQ(file.n_cells(), problem.info().n_cells); // every process wrote its cells
  for (unsigned k = 0; k < points.size(); ++k)
    p.error[k] = (file.stress(points[k]) - exact.stress(points[k])).norm() / scale;
  double representation = 0;
  problem.for_each_quadrature_point([&](const QuadraturePointView &q) {
    double r2 = 0;
    for (unsigned i = 0; i < 3; ++i)
      r2 += q.x[i] * q.x[i] / (axes[i] * axes[i]);
    if (r2 < 0.25)
      representation = std::max(representation, (file.stress(q.x) - q.stress).norm());
  });
  p.representation_error = dealii::Utilities::MPI::max(representation, MPI_COMM_WORLD) / scale;
  MPI_Barrier(MPI_COMM_WORLD);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::remove_all(directory);
  return p;
}

TEST(FieldOutput, WrittenStressOfTheElasticDeeveMatchesTheExactSolution) {
  const std::array<dealii::Point<3>, 4> points{
      dealii::Point<3>(), dealii::Point<3>(0.4 * axes[0], 0.1 * axes[1], 0),
      dealii::Point<3>(0.1 * axes[0], -0.4 * axes[1], 0.2 * axes[2]),
      dealii::Point<3>(0, 0.15 * axes[1], -0.45 * axes[2])};
  const Probed linear = probe_written_stress(FieldRepresentation::linear, points);
  const Probed average = probe_written_stress(FieldRepresentation::cell_average, points);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    std::cout << "elastic DEEVE at 2.766 R_M, FE stress L2 error " << linear.fe_error
              << " of |sigma(0)|; written stress against the FE stress at the interior "
                 "quadrature points: linear "
              << linear.representation_error << ", cell average " << average.representation_error
              << "; against the exact stress at the probes (centre first):\n";
    for (unsigned k = 0; k < points.size(); ++k)
      std::cout << "  (" << points[k] << ") m: linear " << linear.error[k] << ", cell average "
                << average.error[k] << "\n";
  }
  // The linear field is the FE stress itself (elastic P2, straight cells): equal up to the
  // single precision in which DataOut's patches hold the data (6e-8 relative).
  EXPECT_LT(linear.representation_error, 1e-6);
  EXPECT_GT(average.representation_error, 1e-2);
  // Against the exact solution the written field is as good as the FE stress; the centre is a
  // vertex of this mesh, where P2 stresses are least accurate, hence the tolerance.
  constexpr double tolerance = 6e-3;
  for (unsigned k = 0; k < points.size(); ++k) {
    EXPECT_LT(linear.error[k], tolerance) << "probe " << k;
    EXPECT_GT(average.error[k], tolerance) << "probe " << k;
  }
}

/// Cell averages and ranges of the written fields of a plastic body (the thick sphere of the
/// MPI test at 0.6 of its limit pressure, straight cells).
struct Written {
  std::map<std::string, std::vector<double>> vertex_mean; ///< per cell, in file order
  std::map<std::string, std::pair<double, double>> range;
  double plastic_fraction = 0;
};

Written write_plastic_sphere(FieldRepresentation representation,
                             const std::vector<std::string> &names) {
  constexpr double a = 1, b = 2, C = 1e5, phi = 30 * M_PI / 180;
  dealii::Triangulation<3> mesh;
  test::make_shell(mesh, a, b, 1);
  materials::MaterialParameters m;
  m.youngs_modulus = 1e8;
  m.poisson_ratio = 0.3;
  m.cohesion = C;
  m.friction_angle = m.dilatancy_angle = phi;
  const double p = test::mohr_coulomb_sphere_limit_pressure(a, b, C, phi);
  BodyLoads loads;
  loads.density = 1000;
  loads.tractions.push_back(
      {0, [p](const dealii::Point<3> &, const dealii::Tensor<1, 3> &n) { return -p * n; }});
  SolverParameters prm;
  prm.curved_boundary = false; // straight cells: the vertex mean of a linear field is its average
  prm.field_representation = representation;
  FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, materials::make_stress_update(m), loads,
                          test::shell_projection(a, b));
  const auto result = problem.solve(0, 0.6);
  EXPECT_TRUE(result.converged) << result.failure_reason;
  const auto tag = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, static_cast<int>(getpid()));
  const auto directory =
      std::filesystem::temp_directory_path() / ("roche-field-output-" + std::to_string(tag));
  problem.write_fields(directory, "sphere", OutputFormat::hdf5);
  MPI_Barrier(MPI_COMM_WORLD);
  const test::FieldFileProbe file((directory / "sphere.h5").string(), names);
  Written w;
  w.plastic_fraction = result.plastic_volume_fraction;
  for (const auto &name : names) {
    const auto &f = file.field(name);
    auto &mean = w.vertex_mean[name];
    for (std::size_t c = 0; c < file.cells().size(); c += 4) {
      double sum = 0;
      for (unsigned k = 0; k < 4; ++k)
        sum += f[file.cells()[c + k]];
      mean.push_back(sum / 4);
    }
    w.range[name] = {*std::min_element(f.begin(), f.end()), *std::max_element(f.begin(), f.end())};
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::remove_all(directory);
  return w;
}

// Where the body is partly plastic the point data jump inside a cell; the linear fields keep the
// cell averages (so nothing the averages showed is lost) and the bounded fields their bounds.
TEST(FieldOutput, LinearFieldsKeepCellAveragesAndBoundsOfAPlasticBody) {
  const std::vector<std::string> names{"stress_xx", "sqrt_J2", "utilisation",
                                       "accumulated_plastic_strain"};
  const Written linear = write_plastic_sphere(FieldRepresentation::linear, names);
  const Written average = write_plastic_sphere(FieldRepresentation::cell_average, names);
  ASSERT_GT(linear.plastic_fraction, 0.05); // a plastic zone with an elastic-plastic boundary
  for (const auto &name : names) {
    const auto &l = linear.vertex_mean.at(name), &c = average.vertex_mean.at(name);
    ASSERT_EQ(l.size(), c.size());
    double diff = 0, scale = 0;
    for (std::size_t i = 0; i < l.size(); ++i) {
      diff = std::max(diff, std::abs(l[i] - c[i]));
      scale = std::max(scale, std::abs(c[i]));
    }
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << "plastic thick sphere (f_p " << linear.plastic_fraction << "), " << name
                << ": linear range [" << linear.range.at(name).first << ", "
                << linear.range.at(name).second << "], cell-average range ["
                << average.range.at(name).first << ", " << average.range.at(name).second
                << "], max |vertex mean - cell average| " << diff / scale << " of max\n";
    EXPECT_LT(diff, 1e-6 * scale) << name; // single-precision patches
  }
  EXPECT_GE(linear.range.at("utilisation").first, 0.0);
  EXPECT_LE(linear.range.at("utilisation").second, 1.0);
  EXPECT_GE(linear.range.at("accumulated_plastic_strain").first, 0.0);
  EXPECT_GE(linear.range.at("sqrt_J2").first, 0.0);
}

} // namespace
} // namespace roche::solver
