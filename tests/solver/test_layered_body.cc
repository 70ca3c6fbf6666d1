// Layered bodies in the free-body solver (docs/solver.md §5.6): the density field of a core of
// another density enters mass, centre of mass, body force and inertia relief.
//  1. Concentric two-density elastic sphere under its own gravity against the closed form
//     (derived below; the closed form is itself checked against a fine 1-D finite-difference
//     solve of the same radial equation).
//  2. A uniform density given as a field reproduces the scalar path to round-off.
//  3. An off-centre core: the solver's centre of mass is loads::centre_of_mass, and the load
//     after inertia relief carries no net force or torque.
#include "base/constants.h"
#include "loads/layered_density.h"
#include "loads/load_parameters.h"
#include "loads/point_mass_tide.h"
#include "mesh/analytic_shapes.h"
#include "mesh/mass_properties.h"
#include "solver/free_body_problem.h"
#include "solver_test_support.h"

#include <deal.II/base/utilities.h>
#include <deal.II/grid/tria.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <unistd.h>

namespace roche::solver {
namespace {

using constants::G;
using constants::pi;

// ---------------------------------------------------------------------------------------------
// Closed form: concentric core r < r_c at rho_c, shell r_c < r < R at rho_s, uniform elasticity
// (lambda, mu), small strain, traction-free surface, no prestress.
//
// Gravity (inward, magnitude): g = (4/3) pi G rho_c r in the core,
// g = (4/3) pi G [rho_c r_c^3 + rho_s (r^3 - r_c^3)] / r^2 in the shell. Equilibrium
// div sigma + rho b = 0 with b = -g e_r and u = u(r) e_r gives, with M = lambda + 2 mu,
//   M (u'' + 2 u'/r - 2 u/r^2) = rho(r) g(r).
// Since L[r^3] = 10 r and L[1] = -2/r^2 (L the operator in brackets), and L[r] = L[r^-2] = 0:
//   core:  rho_c g = K_c r            -> u = A1 r + p1 r^3,           p1 = K_c / (10 M),
//   shell: rho_s g = K_s r + C / r^2  -> u = A2 r + B2 / r^2 + p2 r^3 + k,
//          p2 = K_s / (10 M), k = -C / (2 M),
// K_c = (4/3) pi G rho_c^2, K_s = (4/3) pi G rho_s^2, C = (4/3) pi G rho_s (rho_c - rho_s) r_c^3.
// sigma_rr = M u' + 2 lambda u / r, sigma_tt = lambda u' + 2 (lambda + mu) u / r. A1, A2, B2
// from u and sigma_rr continuous at r_c and sigma_rr(R) = 0 (u(0) = 0: no 1/r^2 in the core).
// ---------------------------------------------------------------------------------------------
struct TwoDensitySphere {
  double R, rc, rho_c, rho_s, lambda, mu;
  double A1 = 0, A2 = 0, B2 = 0, p1 = 0, p2 = 0, k = 0;

  TwoDensitySphere(double R_, double rc_, double rho_c_, double rho_s_, double E, double nu)
      : R(R_)
      , rc(rc_)
      , rho_c(rho_c_)
      , rho_s(rho_s_)
      , lambda(E * nu / ((1 + nu) * (1 - 2 * nu)))
      , mu(E / (2 * (1 + nu))) {
    const double M = lambda + 2 * mu, c = 4.0 / 3.0 * pi * G;
    p1 = c * rho_c * rho_c / (10 * M);
    p2 = c * rho_s * rho_s / (10 * M);
    k = -c * rho_s * (rho_c - rho_s) * rc * rc * rc / (2 * M);
    // Unknowns (A1, A2, B2): rows u(rc) continuity, sigma_rr(rc) continuity, sigma_rr(R) = 0.
    // sigma_rr of each term: r -> 3 lambda + 2 mu; r^-2 -> -4 mu / r^3; r^3 -> (3M + 2 lambda)
    // r^2; 1 -> 2 lambda / r.
    const double s_lin = 3 * lambda + 2 * mu, s_cub = 3 * M + 2 * lambda;
    Eigen::Matrix3d a;
    Eigen::Vector3d b;
    // Third unknown scaled, B2 / r_c^3, so that the columns are of like size (unscaled, the
    // pivots span 16 orders of magnitude and a rank-revealing LU drops B2).
    const double rc3 = rc * rc * rc;
    a << rc, -rc, -rc, s_lin, -s_lin, 4 * mu, 0, s_lin, -4 * mu * rc3 / (R * R * R);
    b << p2 * rc * rc * rc + k - p1 * rc * rc * rc,
        s_cub * (p2 - p1) * rc * rc + 2 * lambda * k / rc, -s_cub * p2 * R * R - 2 * lambda * k / R;
    const Eigen::Vector3d x = a.partialPivLu().solve(b);
    A1 = x[0];
    A2 = x[1];
    B2 = x[2] * rc3;
  }
  double density(double r) const { return r < rc ? rho_c : rho_s; }
  double gravity(double r) const { // magnitude, inward
    const double c = 4.0 / 3.0 * pi * G;
    return r < rc ? c * rho_c * r
                  : c * (rho_c * rc * rc * rc + rho_s * (r * r * r - rc * rc * rc)) / (r * r);
  }
  double u(double r) const {
    return r < rc ? A1 * r + p1 * r * r * r : A2 * r + B2 / (r * r) + p2 * r * r * r + k;
  }
  double du(double r) const {
    return r < rc ? A1 + 3 * p1 * r * r : A2 - 2 * B2 / (r * r * r) + 3 * p2 * r * r;
  }
  double sigma_rr(double r) const { return (lambda + 2 * mu) * du(r) + 2 * lambda * u(r) / r; }
  double sigma_tt(double r) const { return lambda * du(r) + 2 * (lambda + mu) * u(r) / r; }
  dealii::SymmetricTensor<2, 3> stress(const dealii::Point<3> &x) const {
    const double r = std::max(x.norm(), 1e-9 * R);
    const double srr = r > 1e-9 * R ? sigma_rr(r) : sigma_rr(1e-9 * R);
    const double stt = sigma_tt(r);
    dealii::SymmetricTensor<2, 3> s;
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j)
        s[i][j] = (i == j ? stt : 0.0) + (srr - stt) * x[i] * x[j] / (r * r);
    return s;
  }
};

/// Independent check of the closed form: second-order finite differences of
/// M (u'' + 2u'/r - 2u/r^2) = rho g on r_i = i h (a node at r_c, where the right-hand side
/// takes the mean of its two one-sided values), u_0 = 0, sigma_rr(R) = 0 by a ghost node.
std::vector<double> finite_difference_solution(const TwoDensitySphere &s, unsigned n) {
  const double h = s.R / n, M = s.lambda + 2 * s.mu;
  // Tridiagonal rows i = 1..n: lower, diagonal, upper, rhs (unknowns u_1..u_n).
  std::vector<double> lo(n + 1), di(n + 1), up(n + 1), rhs(n + 1), u(n + 1, 0.0);
  for (unsigned i = 1; i <= n; ++i) {
    const double r = i * h;
    lo[i] = 1 / (h * h) - 1 / (r * h);
    di[i] = -2 / (h * h) - 2 / (r * r);
    up[i] = 1 / (h * h) + 1 / (r * h);
    const bool at_interface = std::abs(r - s.rc) < 1e-6 * h;
    const double f =
        at_interface ? 0.5 * (s.rho_c + s.rho_s) * s.gravity(r) : s.density(r) * s.gravity(r);
    rhs[i] = f / M;
  }
  // Ghost node: u_{n+1} = u_{n-1} - 4 h lambda u_n / (M R).
  lo[n] += up[n];
  di[n] += up[n] * (-4 * h * s.lambda / (M * s.R));
  up[n] = 0;
  // Thomas algorithm.
  for (unsigned i = 2; i <= n; ++i) {
    const double w = lo[i] / di[i - 1];
    di[i] -= w * up[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  u[n] = rhs[n] / di[n];
  for (unsigned i = n - 1; i >= 1; --i)
    u[i] = (rhs[i] - up[i] * u[i + 1]) / di[i];
  return u;
}

constexpr double R = 10e3, rc = 6e3, rho_c = 3500, rho_s = 1500, E = 1e8, nu = 0.25;

TEST(LayeredSphere, ClosedFormMatchesFiniteDifferences) {
  const TwoDensitySphere s(R, rc, rho_c, rho_s, E, nu);
  EXPECT_NEAR(s.sigma_rr(R), 0, 1e-12 * std::abs(s.sigma_rr(1)));
  double previous = 0;
  for (unsigned n : {1000u, 10000u}) { // r_c = 0.6 R is a node of both grids
    const auto u = finite_difference_solution(s, n);
    double error = 0, scale = 0;
    for (unsigned i = 1; i <= n; ++i) {
      error = std::max(error, std::abs(u[i] - s.u(i * R / n)));
      scale = std::max(scale, std::abs(s.u(i * R / n)));
    }
    std::cout << "two-density sphere: 1-D finite differences, " << n
              << " intervals: max |u_fd - u| / max |u| = " << error / scale << "\n";
    // Second order: measured 1.3e-6 at n = 1000 and 1.3e-8 at n = 10000.
    EXPECT_LT(error / scale, n == 1000 ? 1e-5 : 1e-7);
    if (previous > 0) {
      EXPECT_GT(previous / (error / scale), 50); // ~100 for second order
    }
    previous = error / scale;
  }
}

/// Exact gravity of the concentric two-density sphere.
class TwoDensityGravity : public loads::SelfGravity {
public:
  explicit TwoDensityGravity(const TwoDensitySphere &s)
      : s_(s) {}
  std::vector<loads::Vec3> acceleration(const std::vector<loads::Vec3> &points) const override {
    std::vector<loads::Vec3> g(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double r = points[i].norm();
      g[i] = r > 0 ? loads::Vec3(-s_.gravity(r) / r * points[i]) : loads::Vec3::Zero();
    }
    return g;
  }
  std::vector<double> potential(const std::vector<loads::Vec3> &points) const override {
    return std::vector<double>(points.size(), 0.0);
  }
  double mass() const override { return 0; }
  std::string describe() const override { return "two-density sphere (test)"; }

private:
  TwoDensitySphere s_;
};

struct LayeredErrors {
  double h = 0, stress_error = 0, displacement_error = 0, mass_error = 0;
  unsigned long n_dofs = 0;
};

LayeredErrors solve_layered_sphere(unsigned refinements) {
  const TwoDensitySphere s(R, rc, rho_c, rho_s, E, nu);
  dealii::Triangulation<3> mesh;
  test::make_ball(mesh, R, refinements);
  SolverParameters prm;
  prm.element_degree = 2;
  prm.linear_solver = LinearSolverKind::cg_gamg;
  BodyLoads loads;
  loads.density = rho_s;
  const loads::LayeredDensity density(
      rho_s,
      {{std::make_shared<loads::EllipsoidRegion>(std::array<double, 3>{rc, rc, rc}), rho_c}});
  loads.density_field = [density](const dealii::Point<3> &x) {
    return density(loads::Vec3(x[0], x[1], x[2]));
  };
  loads.self_gravity = std::make_shared<TwoDensityGravity>(s);
  FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, test::elastic_law(E, nu), loads,
                          ellipsoid_projection(R, R, R));
  const SolveResult result = problem.solve(0, 1);
  EXPECT_TRUE(result.converged) << result.failure_reason;
  const test::FieldErrors field = test::relative_field_errors(
      problem, [&](const dealii::Point<3> &x) { return s.stress(x); },
      [&](const dealii::Point<3> &x) {
        const double r = x.norm();
        return r > 0 ? dealii::Tensor<1, 3>(s.u(r) / r * x) : dealii::Tensor<1, 3>();
      });
  LayeredErrors errors;
  const auto info = problem.info();
  errors.n_dofs = info.n_dofs;
  errors.h = std::cbrt(info.volume / info.n_cells);
  errors.stress_error = field.stress;
  errors.displacement_error = field.displacement;
  const loads::LayeredDensity exact_density(
      rho_s,
      {{std::make_shared<loads::EllipsoidRegion>(std::array<double, 3>{rc, rc, rc}), rho_c}});
  errors.mass_error = info.mass / exact_density.mass(4.0 / 3.0 * pi * R * R * R) - 1;
  return errors;
}

TEST(LayeredSphere, QuadraticTetrahedraConvergeToTheClosedForm) {
  std::vector<LayeredErrors> errors;
  for (unsigned level = 0; level < 3; ++level)
    errors.push_back(solve_layered_sphere(level));
  std::cout << "P2 two-density sphere (core 0.6 R, not conforming): DOFs, h [m], L2 stress "
               "error, max nodal displacement error, mass error, stress rate, displacement rate\n";
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double hr = i == 0 ? 1 : std::log(errors[i - 1].h / errors[i].h);
    const double rate_s =
        i == 0 ? 0 : std::log(errors[i - 1].stress_error / errors[i].stress_error) / hr;
    const double rate_u =
        i == 0 ? 0 : std::log(errors[i - 1].displacement_error / errors[i].displacement_error) / hr;
    std::cout << "  " << errors[i].n_dofs << "  " << errors[i].h << "  " << errors[i].stress_error
              << "  " << errors[i].displacement_error << "  " << errors[i].mass_error << "  "
              << rate_s << "  " << rate_u << "\n";
  }
  // Measured (docs/solver.md §6.6): L2 stress error 0.070, 0.0177, 0.00595 (rates 2.0, 1.57);
  // max nodal displacement error 0.065, 0.0152, 0.0046 (rates 2.1, 1.7). The homogeneous
  // sphere on the same meshes gives rate 2.0 and 0.0041. The core boundary cuts elements: the
  // exact u is C^1 with a jump of u'' at r_c (u in H^(5/2 - eps)), so in the O(h) volume of the
  // cut elements the P2 stress error is O(h) pointwise, O(h^1.5) in L2; the quadrature of the
  // density jump in those elements adds an error of the same kind. Asserted with margin: rate
  // >= 1.3 on the finest pair (expected -> 1.5), finest errors below 0.008 and 0.007.
  const double rate = std::log(errors[1].stress_error / errors[2].stress_error) /
                      std::log(errors[1].h / errors[2].h);
  EXPECT_GE(rate, 1.3);
  EXPECT_LT(errors.back().stress_error, 0.008);
  EXPECT_LT(errors.back().displacement_error, 0.007);
}

TEST(LayeredBody, PointInRegionTestsAgree) {
  // A triangulated sphere (winding number) against the closed-form ellipsoid test, at points
  // of a 21^3 grid farther than the facet chord error (< 0.3 % of r at 5 subdivisions) from the
  // surface, centred off the origin; and a layered density picks the innermost region.
  const double r = 3e3;
  const loads::Vec3 c(1e3, -2e3, 0.5e3);
  auto surface = mesh::ellipsoid_surface({r, r, r}, 5);
  for (auto &v : surface.vertices)
    v += c;
  const loads::SurfaceRegion polyhedron(surface);
  const loads::EllipsoidRegion ellipsoid({r, r, r}, c);
  EXPECT_NEAR(polyhedron.volume() / ellipsoid.volume(), 1, 0.01);
  unsigned checked = 0, inside = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int k = 0; k <= 20; ++k) {
        const loads::Vec3 x = c + loads::Vec3(i - 10, j - 10, k - 10) * (0.15 * r); // +-1.5 r
        if (std::abs((x - c).norm() / r - 1) < 0.01)
          continue;
        ++checked;
        inside += ellipsoid.contains(x);
        ASSERT_EQ(polyhedron.contains(x), ellipsoid.contains(x)) << x.transpose();
      }
  EXPECT_GT(inside, 100u);
  EXPECT_GT(checked - inside, 100u);
  const loads::LayeredDensity density(
      1000,
      {{std::make_shared<loads::EllipsoidRegion>(std::array<double, 3>{2 * r, 2 * r, 2 * r}), 2000},
       {std::make_shared<loads::SurfaceRegion>(surface), 3000}});
  EXPECT_EQ(density(c), 3000);
  EXPECT_EQ(density(loads::Vec3(0, 0, 5.5e3)), 2000);
  EXPECT_EQ(density(loads::Vec3(0, 0, 7e3)), 1000);
  EXPECT_NEAR(density.mass(1.0), 1000 + 1000 * 8 * ellipsoid.volume() + 1000 * polyhedron.volume(),
              1e-6 * density.mass(1.0));
}

TEST(LayeredBody, UniformFieldReproducesTheScalarDensity) {
  dealii::Triangulation<3> mesh;
  test::make_ellipsoid(mesh, 12e3, 10e3, 8e3, 1);
  SolverParameters prm;
  prm.element_degree = 2;
  prm.linear_solver = LinearSolverKind::cg_gamg;
  const double rho = 1861, mass = rho * 4.0 / 3.0 * pi * 12e3 * 10e3 * 8e3;
  auto run = [&](bool field, std::vector<dealii::SymmetricTensor<2, 3>> &stress) {
    BodyLoads loads;
    loads.density = rho;
    if (field)
      loads.density_field = [rho](const dealii::Point<3> &) { return rho; };
    loads.mass = mass;
    loads.self_gravity = std::make_shared<test::SphereGravity>(rho);
    loads.orbital_field = std::make_shared<loads::PointMassTide>(4.28e13, G * mass);
    FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, test::elastic_law(E, nu), loads,
                            ellipsoid_projection(12e3, 10e3, 8e3));
    const SolveResult r = problem.solve(8e6, 1);
    EXPECT_TRUE(r.converged) << r.failure_reason;
    problem.for_each_quadrature_point(
        [&](const QuadraturePointView &p) { stress.push_back(p.stress); });
    return problem.info();
  };
  std::vector<dealii::SymmetricTensor<2, 3>> scalar, field;
  const ProblemInfo a = run(false, scalar), b = run(true, field);
  ASSERT_EQ(scalar.size(), field.size());
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < scalar.size(); ++i) {
    diff = std::max(diff, (scalar[i] - field[i]).norm());
    scale = std::max(scale, scalar[i].norm());
  }
  std::cout << "uniform density as a field: mass difference " << b.mass / a.mass - 1
            << ", centre of mass difference " << (b.centre_of_mass - a.centre_of_mass).norm()
            << " m, max stress difference / max stress " << diff / scale << "\n";
  EXPECT_NEAR(b.mass / a.mass - 1, 0, 1e-14);
  EXPECT_LT((b.centre_of_mass - a.centre_of_mass).norm(), 1e-9); // metres, on a 12 km body
  // Round-off in the load (density x scale instead of mass / volume, moments weighted by rho)
  // through the same iterative solve: measured 2.9e-14 (mass identical, centre 4e-12 m).
  EXPECT_LT(diff / scale, 1e-11);
}

TEST(LayeredBody, OffCentreCoreCentreOfMassAndEquilibration) {
  // Sphere R = 10 km at 1500 kg/m^3 with a spherical core of radius 3 km at 3500 kg/m^3 centred
  // at (3, 1, -1) km, given as a core file (the off-centre kind of Loads/Core shape).
  const double Rb = 10e3;
  mesh::BodyShape shape;
  shape.surface = mesh::ellipsoid_surface({Rb, Rb, Rb}, 5);
  shape.ellipsoid_semiaxes = std::array<double, 3>{Rb, Rb, Rb};
  shape.mass_properties.volume = 4.0 / 3.0 * pi * Rb * Rb * Rb;
  const loads::Vec3 offset(3e3, 1e3, -1e3);
  auto core = mesh::ellipsoid_surface({3e3, 3e3, 3e3}, 4);
  const auto file = std::filesystem::temp_directory_path() /
                    ("roche-offcentre-core-" + std::to_string(::getpid()) + ".obj");
  {
    std::ofstream out(file);
    out.precision(17);
    for (const auto &v : core.vertices)
      out << "v " << (v[0] + offset[0]) / 1e3 << " " << (v[1] + offset[1]) / 1e3 << " "
          << (v[2] + offset[2]) / 1e3 << "\n";
    for (const auto &t : core.triangles)
      out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  loads::BodyParameters body;
  body.density = 1500;
  loads::LoadParameters lp;
  lp.core = loads::LoadParameters::CoreKind::file;
  lp.core_file = file;
  lp.core_file_unit = 1e3;
  lp.core_density = 3500;
  const auto density = loads::make_density_field(shape, body, lp);
  const auto gravity =
      std::shared_ptr<const loads::SelfGravity>(loads::make_self_gravity(shape, body, lp));
  const loads::Vec3 centre = loads::centre_of_mass(shape, body, lp);
  const double mass = loads::body_mass(shape, body, lp);
  std::filesystem::remove(file);
  ASSERT_TRUE(density);

  std::shared_ptr<const loads::OrbitalField> tide = std::shared_ptr<const loads::OrbitalField>(
      loads::make_orbital_field(loads::PrimaryParameters{}, mass, lp));
  BodyLoads loads;
  loads.density = body.density;
  loads.density_field = [density](const dealii::Point<3> &x) {
    return (*density)(loads::Vec3(x[0], x[1], x[2]));
  };
  loads.self_gravity = gravity;
  loads.orbital_field = std::make_shared<loads::OffsetOrbitalField>(tide, centre);
  dealii::Triangulation<3> tria;
  test::make_ball(tria, Rb, 2);
  SolverParameters prm;
  prm.element_degree = 2;
  prm.linear_solver = LinearSolverKind::cg_gamg;
  FreeBodyProblem problem(MPI_COMM_WORLD, tria, prm, test::elastic_law(E, nu), loads,
                          ellipsoid_projection(Rb, Rb, Rb));
  const auto info = problem.info();
  const loads::Vec3 xc(info.centre_of_mass[0], info.centre_of_mass[1], info.centre_of_mass[2]);
  const double volume_exact = 4.0 / 3.0 * pi * Rb * Rb * Rb;
  std::cout << "off-centre core: centre of mass exact (" << centre.transpose() << ") m, solver ("
            << xc.transpose() << ") m, |difference| / |offset| "
            << (xc - centre).norm() / centre.norm() << "; mass error " << info.mass / mass - 1
            << " (mesh volume error " << info.volume / volume_exact - 1 << ")\n";
  // The core boundary cuts elements: each cut cell's quadrature takes its points' densities,
  // an O(h) error per cut cell that partly cancels over the surface. Measured 0.26 % of the
  // offset (0.3 m of 114 m) and -2.0e-4 of the mass (mesh volume error -1.2e-4) on this mesh
  // (P2, 44 283 DOFs, h = 730 m); asserted < 1 % and < 1e-3.
  EXPECT_LT((xc - centre).norm(), 0.01 * centre.norm());
  EXPECT_LT(std::abs(info.mass / mass - 1), 1e-3);

  const SolveResult r = problem.solve(2.2 * 3389.5e3, 1);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  const auto &b = r.load_balance;
  std::cout << "off-centre core: removed force fraction " << b.removed_force_fraction
            << ", torque fraction " << b.removed_torque_fraction << "; after inertia relief "
            << b.residual_force / b.force_scale << ", " << b.residual_torque / b.torque_scale
            << "\n";
  // Measured: 4.8e-5 of the force and 2.2e-3 of the torque removed; left 4e-15 and 3e-16.
  EXPECT_GT(b.removed_torque_fraction, 1e-4); // the load did have net content to remove
  EXPECT_LT(b.residual_force, 1e-12 * b.force_scale);
  EXPECT_LT(b.residual_torque, 1e-12 * b.torque_scale);
}

} // namespace
} // namespace roche::solver
