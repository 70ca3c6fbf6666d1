#include "solver_test_support.h"

#include "base/constants.h"
#include "materials/elastic_moduli.h"
#include "materials/linear_elasticity.h"

#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace roche::solver::test {

namespace {

template <typename Project>
void project_boundary_vertices(dealii::Triangulation<3> &tria, const Project &project) {
  std::set<unsigned> done;
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        for (const unsigned v : cell->face(f)->vertex_indices())
          if (done.insert(cell->face(f)->vertex_index(v)).second)
            cell->face(f)->vertex(v) = project(cell->face(f)->vertex(v));
}

void to_simplices(dealii::Triangulation<3> &hex, dealii::Triangulation<3> &tria) {
  tria.clear();
  dealii::GridGenerator::convert_hypercube_to_simplex_mesh(hex, tria);
  tria.set_all_manifold_ids(dealii::numbers::flat_manifold_id);
}

} // namespace

void make_ball(dealii::Triangulation<3> &tria, double R, unsigned refinements) {
  dealii::Triangulation<3> hex;
  dealii::GridGenerator::hyper_ball(hex, dealii::Point<3>(), R);
  hex.refine_global(refinements);
  to_simplices(hex, tria);
  project_boundary_vertices(tria, [R](const dealii::Point<3> &p) { return p * (R / p.norm()); });
}

void make_ellipsoid(dealii::Triangulation<3> &tria, double a, double b, double c,
                    unsigned refinements) {
  make_ball(tria, 1.0, refinements);
  dealii::GridTools::transform(
      [a, b, c](const dealii::Point<3> &p) {
        return dealii::Point<3>(a * p[0], b * p[1], c * p[2]);
      },
      tria);
}

void make_shell(dealii::Triangulation<3> &tria, double a, double b, unsigned refinements) {
  dealii::Triangulation<3> hex;
  dealii::GridGenerator::hyper_shell(hex, dealii::Point<3>(), a, b, 6, true);
  hex.refine_global(refinements);
  to_simplices(hex, tria);
  project_boundary_vertices(tria, shell_projection(a, b));
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        cell->face(f)->set_boundary_id(cell->face(f)->center().norm() < 0.5 * (a + b) ? 0 : 1);
}

SurfaceProjection shell_projection(double a, double b) {
  return [a, b](const dealii::Point<3> &p) {
    const double r = p.norm();
    return dealii::Point<3>(p * ((r < 0.5 * (a + b) ? a : b) / r));
  };
}

std::vector<loads::Vec3> SphereGravity::acceleration(const std::vector<loads::Vec3> &points) const {
  const double k = 4.0 / 3.0 * constants::pi * constants::G * density_;
  std::vector<loads::Vec3> g(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    g[i] = -k * points[i];
  return g;
}

std::vector<double> SphereGravity::potential(const std::vector<loads::Vec3> &points) const {
  std::vector<double> phi(points.size(), 0.0);
  return phi;
}

dealii::SymmetricTensor<2, 3> gravitating_sphere_stress(const dealii::Point<3> &x, double R,
                                                        double density, double nu) {
  const double beta = 4.0 / 3.0 * constants::pi * constants::G * density * density;
  const double r2 = x.norm_square();
  const double stt = beta * ((1 + 3 * nu) * r2 - (3 - nu) * R * R) / (10 * (1 - nu));
  const double c = beta * (1 - 2 * nu) / (5 * (1 - nu));
  dealii::SymmetricTensor<2, 3> s;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = i; j < 3; ++j)
      s[i][j] = (i == j ? stt : 0.0) + c * x[i] * x[j];
  return s;
}

dealii::Tensor<1, 3> gravitating_sphere_displacement(const dealii::Point<3> &x, double R,
                                                     double density, double E, double nu) {
  const double beta = 4.0 / 3.0 * constants::pi * constants::G * density * density;
  const double mu = E / (2 * (1 + nu));
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double A = beta / (10 * (lambda + 2 * mu));
  const double B = -(5 * lambda + 6 * mu) * A * R * R / (3 * lambda + 2 * mu);
  // u(r) e_r = (A r^2 + B) x
  return (A * x.norm_square() + B) * dealii::Tensor<1, 3>(x);
}

dealii::SymmetricTensor<2, 3> lame_sphere_stress(const dealii::Point<3> &x, double a, double b,
                                                 double p) {
  const double r = x.norm();
  const double k = p * a * a * a / (b * b * b - a * a * a);
  const double b3r3 = std::pow(b / r, 3);
  const double srr = k * (1 - b3r3);
  const double stt = k * (1 + 0.5 * b3r3);
  dealii::SymmetricTensor<2, 3> s;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = i; j < 3; ++j)
      s[i][j] = (i == j ? stt : 0.0) + (srr - stt) * x[i] * x[j] / (r * r);
  return s;
}

double mohr_coulomb_sphere_limit_pressure(double a, double b, double cohesion, double phi) {
  if (phi < 1e-12)
    return 4 * cohesion * std::log(b / a);
  const double alpha = 4 * std::sin(phi) / (1 + std::sin(phi));
  return cohesion / std::tan(phi) * (std::pow(b / a, alpha) - 1);
}

std::shared_ptr<const materials::StressUpdate> elastic_law(double E, double nu) {
  return std::make_shared<materials::LinearElasticity>(
      materials::ElasticModuli::from_youngs_poisson(E, nu));
}

FieldErrors relative_field_errors(
    const FreeBodyProblem &problem,
    const std::function<dealii::SymmetricTensor<2, 3>(const dealii::Point<3> &)> &exact_stress,
    const std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)> &exact_displacement) {
  double e2 = 0, s2 = 0;
  problem.for_each_quadrature_point([&](const QuadraturePointView &p) {
    const auto exact = exact_stress(p.x);
    e2 += dealii::Utilities::fixed_power<2>((p.stress - exact).norm()) * p.JxW;
    s2 += dealii::Utilities::fixed_power<2>(exact.norm()) * p.JxW;
  });
  double du = 0, umax = 0;
  problem.for_each_node([&](const dealii::Point<3> &x, const dealii::Tensor<1, 3> &u) {
    const auto exact = exact_displacement(x);
    du = std::max(du, (u - exact).norm());
    umax = std::max(umax, exact.norm());
  });
  FieldErrors errors;
  errors.stress = std::sqrt(e2 / s2);
  errors.displacement = du / umax;
  return errors;
}

} // namespace roche::solver::test
