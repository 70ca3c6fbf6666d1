// Rigid-body surface stripping analysis (loads/surface_analysis.h): d_lift of a sphere and of an
// ellipsoid against the closed-form sub-primary balance, slopes, outcomes.
#include "analytic/root_search.h"
#include "analytic/shape_integrals.h"
#include "base/constants.h"
#include "loads/ellipsoid_gravity.h"
#include "loads/layered_gravity.h"
#include "loads/point_mass_tide.h"
#include "loads/polyhedron_gravity.h"
#include "loads/surface_analysis.h"
#include "tests/loads/concentric_spheres.h"
#include "tests/loads/test_surfaces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace roche;
using loads::Vec3;
namespace lt = roche::loads::testing;

namespace {
const double GM1 = constants::mars_GM;
const double RM = constants::mars_mean_radius;
const double G = constants::G;
const double rho = constants::phobos_density;
const double rho1 = 3 * GM1 / (4 * constants::pi * G * RM * RM * RM); // Mars' mean density
} // namespace

TEST(SurfaceAnalysis, SphereLiftsOffAtTheRotatingRigidRocheLimit) {
  // Homogeneous sphere, quadrupole tide + synchronous rotation: at the sub-primary point
  // -GM2/R^2 + 3 GM1 R/d^3 + GM2 R/d^3 ... = 0 gives d^3 = 3 (rho1/rho2) R1^3 + R^3, i.e.
  // (3 rho1/rho2)^(1/3) R1 to 1e-9 (Agrusa & Michel 2026, Sect. 2.1).
  const double R = 11e3;
  const loads::EllipsoidGravity sphere({{R, R, R}}, rho);
  const loads::PointMassTide field(GM1, G * sphere.mass(), loads::TideModel::quadrupole);
  const auto surface = lt::ellipsoid_surface({{R, R, R}}, 5, true);
  const loads::SurfaceAnalysis analysis(surface, sphere, field, 35 * constants::deg);
  const auto lift = analysis.lift_off(1.2 * RM, 4 * RM, 1e-6 * RM);
  ASSERT_EQ(lift.outcome, loads::LiftOff::Outcome::lifts_at_distance);
  const double expected = std::cbrt(3 * rho1 / rho) * RM;
  std::cout << "sphere d_lift = " << *lift.distance / RM
            << " R_M, (3 rho1/rho2)^(1/3) R1 = " << expected / RM << " R_M\n";
  EXPECT_NEAR(*lift.distance / expected, 1.0, 1e-4);
  EXPECT_NEAR(*lift.distance, expected, 1e-4 * RM);
  EXPECT_GT(lift.point[0], 0.99 * R);   // the sub-primary point
  EXPECT_EQ(analysis.n_excluded(), 0u); // no slivers on an icosphere
  // Polyhedral self-gravity of a 5 120-facet sphere: its surface field is the sphere's to the
  // triangulation error, so d_lift moves by ~1e-4 relative at most.
  const auto coarse = lt::ellipsoid_surface({{R, R, R}}, 4, true);
  const loads::PolyhedronGravity poly(coarse, rho);
  const loads::SurfaceAnalysis poly_analysis(coarse, poly, field, 35 * constants::deg);
  const auto poly_lift = poly_analysis.lift_off(1.2 * RM, 4 * RM, 1e-6 * RM);
  ASSERT_EQ(poly_lift.outcome, loads::LiftOff::Outcome::lifts_at_distance);
  std::cout << "polyhedral sphere d_lift = " << *poly_lift.distance / RM << " R_M\n";
  EXPECT_NEAR(*poly_lift.distance / expected, 1.0, 5e-4);
}

TEST(SurfaceAnalysis, EllipsoidLiftOffIsTheRootOfTheSubPrimaryBalance) {
  // Exact ellipsoid gravity + exact tide + rotation; closed form at (a, 0, 0):
  //   -2 pi G rho A_x a + GM1 [1/(d-a)^2 - 1/d^2] + G (M1+M2) a / d^3 = 0.
  const std::array<double, 3> s{{12.95e3, 11.30e3, 9.16e3}};
  const loads::EllipsoidGravity ellipsoid(s, rho);
  const double GM2 = G * ellipsoid.mass();
  const loads::PointMassTide field(GM1, GM2);
  const auto A = analytic::shape_integrals(s[0], s[1], s[2]);
  const double a = s[0];
  auto balance = [&](double d) {
    return -2 * constants::pi * G * rho * A[0] * a + GM1 * (1 / ((d - a) * (d - a)) - 1 / (d * d)) +
           (GM1 + GM2) * a / (d * d * d);
  };
  const double root = *analytic::outermost_root(balance, 1.2 * RM, 4 * RM);
  const auto surface = lt::ellipsoid_surface(s, 5, true);
  const loads::SurfaceAnalysis analysis(surface, ellipsoid, field, 35 * constants::deg);
  const auto lift = analysis.lift_off(1.2 * RM, 4 * RM, 1e-6 * RM);
  ASSERT_EQ(lift.outcome, loads::LiftOff::Outcome::lifts_at_distance);
  std::cout << "ellipsoid d_lift = " << *lift.distance / RM << " R_M, closed-form root "
            << root / RM << " R_M, difference " << (*lift.distance - root) / RM << " R_M\n";
  EXPECT_NEAR(*lift.distance, root, 1e-4 * RM);
  EXPECT_NEAR(lift.point[1], 0.0, 1e-6 * a);
  EXPECT_GT(lift.point[0], 0.99 * a);
}

TEST(SurfaceAnalysis, SlopesAndOutcomes) {
  const double R = 11e3;
  const loads::EllipsoidGravity sphere({{R, R, R}}, rho);
  const loads::PointMassTide field(GM1, G * sphere.mass());
  const auto surface = lt::ellipsoid_surface({{R, R, R}}, 4);
  const loads::SurfaceAnalysis analysis(surface, sphere, field, 35 * constants::deg);
  // Far away the sphere is level ground everywhere: slopes are the facet tilts (< 1 deg).
  const auto far = analysis.at(50 * RM);
  EXPECT_EQ(far.slope_fraction, 0.0);
  for (double sl : far.slope)
    EXPECT_LT(sl, 1.0 * constants::deg);
  // The slope is the angle between a and the inward normal.
  const auto near = analysis.at(2 * RM);
  const std::size_t t = 17;
  const Vec3 a = analysis.self_gravity()[t] + field.acceleration(analysis.centroids()[t], 2 * RM);
  EXPECT_NEAR(near.slope[t], std::acos(-a.normalized().dot(analysis.normals()[t])), 1e-12);
  EXPECT_NEAR(near.normal_acceleration[t], a.dot(analysis.normals()[t]), 1e-15);
  // Inside the lift-off distance the sub-primary region is steeper than any friction angle.
  const auto inside = analysis.at(1.5 * RM);
  EXPECT_GT(inside.max_normal_acceleration, 0);
  EXPECT_GT(inside.slope_fraction, 0);
  EXPECT_LT(inside.slope_fraction, 1);
  EXPECT_EQ(analysis.lift_off(1.2 * RM, 1.6 * RM, 1e-4 * RM).outcome,
            loads::LiftOff::Outcome::lifted_whole_range);
  EXPECT_EQ(analysis.lift_off(3 * RM, 5 * RM, 1e-4 * RM).outcome,
            loads::LiftOff::Outcome::bound_whole_range);
}

namespace {
/// Counts the batched calls and the points evaluated of the self-gravity it wraps.
class CountingGravity : public loads::SelfGravity {
public:
  explicit CountingGravity(const loads::SelfGravity &inner)
      : inner_(inner) {}
  std::vector<Vec3> acceleration(const std::vector<Vec3> &points) const override {
    ++calls;
    evaluated += points.size();
    return inner_.acceleration(points);
  }
  std::vector<double> potential(const std::vector<Vec3> &points) const override {
    ++calls;
    evaluated += points.size();
    return inner_.potential(points);
  }
  double mass() const override { return inner_.mass(); }
  std::string describe() const override { return inner_.describe(); }
  mutable std::size_t calls = 0, evaluated = 0;

private:
  const loads::SelfGravity &inner_;
};
} // namespace

TEST(SurfaceAnalysis, SelfGravityIsEvaluatedOnceAndReusedForEveryDistance) {
  // The distance-independent self-gravity is computed in one batched call at the facet
  // centroids; the maps at many distances and the whole d_lift root search reuse it.
  const double R = 11e3;
  const auto surface = lt::ellipsoid_surface({{R, R, R}}, 3);
  const loads::PolyhedronGravity poly(surface, rho);
  const CountingGravity counting(poly);
  const loads::PointMassTide field(GM1, G * poly.mass());
  const loads::SurfaceAnalysis analysis(surface, counting, field, 35 * constants::deg);
  EXPECT_EQ(counting.calls, 1u);
  EXPECT_EQ(counting.evaluated, surface.n_triangles());
  for (double d : {1.5, 2.0, 2.5, 3.0})
    (void)analysis.at(d * RM);
  const auto lift = analysis.lift_off(1.2 * RM, 4 * RM, 1e-6 * RM);
  EXPECT_EQ(lift.outcome, loads::LiftOff::Outcome::lifts_at_distance);
  EXPECT_EQ(counting.calls, 1u);
  EXPECT_EQ(counting.evaluated, surface.n_triangles());
}

TEST(SurfaceAnalysis, LayeredSphereLiftsOffAtTheBulkDensityLimit) {
  // A 11 km sphere of two regions (porous shell 1400 kg/m^3, dense 6 km core 3500 kg/m^3) as the
  // sum of two closed-form spheres, quadrupole tide + rotation. At the sub-primary facet centroid
  // (radius r_c just below R, on the x axis) the balance -G M(r_c)/r_c^2 + (3 GM1 + GM2) r_c/d^3
  // = 0 gives d^3 = (3 GM1 + GM2) r_c^3 / (G M(r_c)), M(r) the mass inside r: the search must
  // find it to its 1e-6 R_M tolerance. At r_c = R that is (3 rho1/rho_bulk)^(1/3) R1 (1 + 1e-9);
  // the centroid's depth below the sphere (R - r_c = 2.9e-4 R at 20 480 facets) lowers r^3/M(r)
  // and moves the root by 1.1e-4 R_M (measured), asserted < 2e-4 R_M. The homogeneous shell
  // density alone would give a root 0.14 R_M further out.
  const double R = 11e3, rho_s = 1400;
  const lt::ConcentricSpheres spheres{R, 6e3, rho_s, 3500};
  const loads::LayeredGravity body = spheres.gravity();
  const double volume = 4.0 / 3 * constants::pi * R * R * R;
  const double rho_bulk = body.mass() / volume;
  const double GM2 = G * body.mass();
  const loads::PointMassTide field(GM1, GM2, loads::TideModel::quadrupole);
  const auto surface = lt::ellipsoid_surface({{R, R, R}}, 5, true);
  const loads::SurfaceAnalysis analysis(surface, body, field, 35 * constants::deg);
  const auto lift = analysis.lift_off(1.2 * RM, 4 * RM, 1e-6 * RM);
  ASSERT_EQ(lift.outcome, loads::LiftOff::Outcome::lifts_at_distance);
  EXPECT_GT(lift.point[0], 0.99 * R);
  EXPECT_NEAR(lift.point[1], 0.0, 1e-9 * R);
  EXPECT_NEAR(lift.point[2], 0.0, 1e-9 * R);
  const double rc = lift.point.norm();
  const double at_centroid =
      std::cbrt((3 * GM1 + GM2) * rc * rc * rc / (G * spheres.mass_within(rc)));
  const double bulk = std::cbrt(3 * rho1 / rho_bulk) * RM;
  const double shell_only = std::cbrt(3 * rho1 / rho_s) * RM;
  std::cout << "layered sphere (bulk " << rho_bulk << " kg/m^3): d_lift = " << *lift.distance / RM
            << " R_M; closed form at the centroid (r_c = " << rc / R << " R) " << at_centroid / RM
            << " R_M; (3 rho1/rho_bulk)^(1/3) R1 = " << bulk / RM << " R_M; shell density alone "
            << shell_only / RM << " R_M\n";
  EXPECT_NEAR(*lift.distance, at_centroid, 2e-6 * RM);
  EXPECT_NEAR(*lift.distance, bulk, 2e-4 * RM);
  EXPECT_GT(std::fabs(*lift.distance - shell_only), 0.1 * RM);
}
