#pragma once
// Shared by the solver tests: small simplex meshes of balls, shells and ellipsoids from deal.II's
// generators (independent of the gmsh mesher), the closed-form gravity of a homogeneous sphere,
// and the closed-form solutions the tests compare with (derived in docs/solver.md).
#include "loads/body_force.h"
#include "solver/free_body_problem.h"

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

#include <functional>
#include <memory>

namespace dealii {
template <int dim, int spacedim>
class Triangulation;
}

namespace roche::solver::test {

/// Ball of radius R: deal.II's 7-hexahedron ball refined `refinements` times on its spherical
/// manifold, each hexahedron split into 24 tetrahedra, boundary vertices moved onto the sphere,
/// every manifold id flat. Scaled by (a, b, c)/R afterwards when `semiaxes` is given.
void make_ball(dealii::Triangulation<3, 3> &tria, double R, unsigned refinements);
void make_ellipsoid(dealii::Triangulation<3, 3> &tria, double a, double b, double c,
                    unsigned refinements);
/// Spherical shell a <= r <= b (6 hexahedra refined, split, boundary vertices on the spheres);
/// boundary id 0 inside, 1 outside.
void make_shell(dealii::Triangulation<3, 3> &tria, double a, double b, unsigned refinements);

/// Boundary projection onto r = a or r = b, whichever is nearer.
SurfaceProjection shell_projection(double a, double b);

/// Interior gravity of a homogeneous sphere, g = -(4/3) pi G rho x.
class SphereGravity : public loads::SelfGravity {
public:
  explicit SphereGravity(double density)
      : density_(density) {}
  std::vector<loads::Vec3> acceleration(const std::vector<loads::Vec3> &points) const override;
  std::vector<double> potential(const std::vector<loads::Vec3> &points) const override;
  double mass() const override { return 0; }
  std::string describe() const override { return "test sphere gravity"; }

private:
  double density_;
};

/// Stress of the self-gravitating homogeneous elastic sphere (small strain, no prestress,
/// traction-free surface): sigma = sigma_tt I + beta (1 - 2 nu) / (5 (1 - nu)) x (x) x with
/// sigma_tt = beta ((1 + 3 nu) r^2 - (3 - nu) R^2) / (10 (1 - nu)), beta = 4/3 pi G rho^2.
dealii::SymmetricTensor<2, 3> gravitating_sphere_stress(const dealii::Point<3> &x, double R,
                                                        double density, double nu);
/// Its radial displacement u(r) = A r^3 + B r (vector u(r) x / r), E, nu the elastic constants.
dealii::Tensor<1, 3> gravitating_sphere_displacement(const dealii::Point<3> &x, double R,
                                                     double density, double E, double nu);

/// Lame's thick sphere a <= r <= b under internal pressure p: sigma_rr, sigma_tt as a tensor.
dealii::SymmetricTensor<2, 3> lame_sphere_stress(const dealii::Point<3> &x, double a, double b,
                                                 double p);

/// Limit pressure of the Mohr-Coulomb thick sphere: C cot(phi) ((b/a)^alpha - 1),
/// alpha = 4 sin(phi) / (1 + sin(phi)); phi -> 0: 4 C ln(b/a) (Tresca).
double mohr_coulomb_sphere_limit_pressure(double a, double b, double cohesion, double phi);

/// Errors of a solved problem against exact fields: the relative L2 stress error over the
/// quadrature points, and the largest nodal displacement error relative to the largest exact
/// displacement.
struct FieldErrors {
  double stress = 0;
  double displacement = 0;
};
FieldErrors relative_field_errors(
    const FreeBodyProblem &problem,
    const std::function<dealii::SymmetricTensor<2, 3>(const dealii::Point<3> &)> &exact_stress,
    const std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)> &exact_displacement);

/// Elastic law for tests that must not depend on the materials module's return mapping.
std::shared_ptr<const materials::StressUpdate> elastic_law(double E, double nu);

} // namespace roche::solver::test
