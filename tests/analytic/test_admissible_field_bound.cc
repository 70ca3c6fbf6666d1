// The admissible-field (lower-bound) distance of the ellipsoid (docs/theory.md
// #admissible-field-bound): the field is checked against the body force of the FE loads code
// and the closed-form ellipsoid gravity, not against the formula it was built from.
#include "analytic/admissible_field_bound.h"
#include "analytic/holsapple.h"

#include "ellipsoid_loads.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace roche::analytic;
using roche::analytic::test::body_force;
using roche::analytic::test::outer_cone;
using roche::constants::pi;

namespace {
constexpr double RM = roche::constants::mars_mean_radius;

/// Interior points as fractions of the semiaxes (all with sum x_i^2/a_i^2 < 1).
const std::vector<std::array<double, 3>> interior_fractions = {
    {0.0, 0.0, 0.0},    {0.3, -0.2, 0.5},   {-0.7, 0.1, 0.2}, {0.1, 0.8, -0.3},
    {0.45, 0.45, 0.45}, {-0.2, -0.6, -0.6}, {0.9, 0.0, 0.1}};
} // namespace

TEST(AdmissibleFieldBound, FieldIsInEquilibriumWithTheBodyForce) {
  // div sigma + rho b = 0 by central differences. The field is quadratic in x, so the only
  // error is round-off: about |sigma| eps / h ~ 1e-11 of rho |b| for h = 1e-3 a_i. Asserted to
  // 1e-7 of rho |b|_max, the largest body-force component over the points (the origin's b is 0).
  const SatelliteSystem s;
  const std::array<double, 3> semi = {s.a, s.b, s.c};
  for (double d_RM : {1.4, 2.0, 2.76}) {
    const double d = d_RM * RM;
    double scale = 0;
    for (const auto &f : interior_fractions)
      for (double bi : body_force(s, d, {f[0] * s.a, f[1] * s.b, f[2] * s.c}))
        scale = std::max(scale, s.density * std::abs(bi));
    for (const auto &f : interior_fractions) {
      const std::array<double, 3> x = {f[0] * s.a, f[1] * s.b, f[2] * s.c};
      const auto b = body_force(s, d, x);
      for (int i = 0; i < 3; ++i) {
        // The field is diagonal in the body axes: (div sigma)_i = d sigma_ii / dx_i.
        const double h = 1e-3 * semi[i];
        auto xp = x, xm = x;
        xp[i] += h;
        xm[i] -= h;
        const double div =
            (admissible_field_stress(s, d, xp)[i] - admissible_field_stress(s, d, xm)[i]) / (2 * h);
        EXPECT_NEAR((div + s.density * b[i]) / scale, 0.0, 1e-7)
            << "d = " << d_RM << " R_M, point (" << f[0] << ", " << f[1] << ", " << f[2]
            << ") of the semiaxes, component " << i;
      }
    }
  }
}

TEST(AdmissibleFieldBound, FieldIsTractionFreeOnTheSurface) {
  // sigma n = 0 on the surface: the diagonal field vanishes there, so every component of the
  // traction must be 0 to round-off (1e-14 of the central stress).
  const SatelliteSystem s;
  const double d = 2.0 * RM;
  const auto centre = admissible_field_stress(s, d, {0, 0, 0});
  const double scale = std::max({std::abs(centre[0]), std::abs(centre[1]), std::abs(centre[2])});
  for (double theta : {0.3, 1.1, 1.9, 2.8})
    for (double phi : {0.0, 1.3, 2.9, 4.4, 5.8}) {
      const std::array<double, 3> x = {s.a * std::sin(theta) * std::cos(phi),
                                       s.b * std::sin(theta) * std::sin(phi),
                                       s.c * std::cos(theta)};
      const std::array<double, 3> n = {x[0] / (s.a * s.a), x[1] / (s.b * s.b), x[2] / (s.c * s.c)};
      const auto sigma = admissible_field_stress(s, d, x);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(sigma[i] * n[i] / std::hypot(n[0], n[1], n[2]) / scale, 0.0, 1e-14);
    }
}

TEST(AdmissibleFieldBound, VolumeAverageOfTheFieldIsSigmaBar) {
  // The average over the body, x = (a u, b v, c w) with (u, v, w) in the unit ball: 3-point
  // Gauss-Legendre in the radius (weight r^2, exact for the quadratic field) and a product rule
  // on the sphere (Gauss-Legendre in cos(theta), uniform in phi). Exact to round-off: 1e-12.
  const SatelliteSystem s;
  const double d = 1.8 * RM;
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  std::array<double, 3> sum = {0, 0, 0};
  double weight = 0;
  for (int i = 0; i < 3; ++i)       // radius r = (1 + g)/2
    for (int j = 0; j < 3; ++j)     // cos(theta) = g
      for (int k = 0; k < 8; ++k) { // phi
        const double r = 0.5 * (1 + gx[i]), ct = gx[j], st = std::sqrt(1 - ct * ct);
        const double phi = 2 * pi * (k + 0.5) / 8;
        const double w = 0.5 * gw[i] * r * r * gw[j];
        const auto sigma = admissible_field_stress(
            s, d, {s.a * r * st * std::cos(phi), s.b * r * st * std::sin(phi), s.c * r * ct});
        for (int c = 0; c < 3; ++c)
          sum[c] += w * sigma[c];
        weight += w;
      }
  const auto bar = volume_averaged_stress(s, d);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(sum[c] / weight / bar[c], 1.0, 1e-12) << "component " << c;
}

TEST(AdmissibleFieldBound, CentreIsTheWorstPointOfTheField) {
  // The field is t (5/2) sigma_bar with t in [0, 1], so its largest cone excess over the body is
  // max((5/2)(sqrt(J2) + s I1)(sigma_bar), 0) - k: at the centre when the average demand is
  // positive, at the (stress-free) surface otherwise. Checked at C = 4 kPa over the interior
  // points at distances of both kinds (1e-9 relative).
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  const double C = 4e3, k = cone.k_per_cohesion * C;
  int centre_worst = 0;
  for (double d_RM : {1.4, 1.5, 1.9, 2.5}) {
    const double d = d_RM * RM;
    const double centre = drucker_prager_excess(admissible_field_stress(s, d, {0, 0, 0}), cone, C);
    const double worst = std::max(centre, -k);
    centre_worst += centre > -k;
    for (const auto &f : interior_fractions) {
      const auto sigma = admissible_field_stress(s, d, {f[0] * s.a, f[1] * s.b, f[2] * s.c});
      EXPECT_LE(drucker_prager_excess(sigma, cone, C), worst + 1e-9 * k) << "d = " << d_RM;
    }
  }
  EXPECT_GE(centre_worst, 1); // at least one distance where the centre is the worst point
}

TEST(AdmissibleFieldBound, CriticalCohesionIsFiveHalvesOfTheAverage) {
  // At C = C_adm(d) the centre of the field is on the cone (excess 0 to 1e-9 of k), C_adm is
  // 5/2 of Holsapple's C_crit (1e-13), and the bound distance at that cohesion is d (1e-10).
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  for (double d_RM : {1.5, 1.7, 1.9}) {
    const double d = d_RM * RM;
    const double C_avg = critical_cohesion(s, cone, d);
    const double C_adm = admissible_critical_cohesion(s, cone, d);
    ASSERT_GT(C_avg, 0.0);
    EXPECT_NEAR(C_adm / C_avg, 2.5, 1e-13);
    const auto centre = admissible_field_stress(s, d, {0, 0, 0});
    EXPECT_NEAR(drucker_prager_excess(centre, cone, C_adm) / (cone.k_per_cohesion * C_adm), 0.0,
                1e-9);
    const auto bound = admissible_bound_distance(s, cone, C_adm, RM + s.a, 100 * RM);
    ASSERT_TRUE(bound.distance.has_value());
    EXPECT_NEAR(*bound.distance / d, 1.0, 1e-10);
  }
}

TEST(AdmissibleFieldBound, BoundsCoincideWithoutCohesionAndOrderWithIt) {
  // C = 0: the two criteria have the same sign at every d, so both distances are equal (1e-12):
  // why Holsapple's distance is the exact collapse of a cohesionless ellipsoid. C > 0: the
  // admissible bound lies strictly farther out.
  const SatelliteSystem s;
  for (double phi : {25.0, 35.0, 45.0}) {
    const auto cone = outer_cone(phi);
    const auto average = disruption_distance(s, cone, 0.0, RM + s.a, 100 * RM);
    const auto admissible = admissible_bound_distance(s, cone, 0.0, RM + s.a, 100 * RM);
    ASSERT_TRUE(average.distance && admissible.distance) << "phi = " << phi;
    EXPECT_NEAR(*admissible.distance / *average.distance, 1.0, 1e-12) << "phi = " << phi;
    for (double C : {400.0, 4e3, 40e3}) {
      const auto avg = disruption_distance(s, cone, C, RM + s.a, 100 * RM);
      const auto adm = admissible_bound_distance(s, cone, C, RM + s.a, 100 * RM);
      ASSERT_TRUE(avg.distance && adm.distance) << "phi = " << phi << ", C = " << C;
      EXPECT_GT(*adm.distance, *avg.distance * (1 + 1e-6)) << "phi = " << phi << ", C = " << C;
      // The admissible bound at C is Holsapple's distance at C / (5/2) (k linear in C).
      const auto scaled = disruption_distance(s, cone, C / 2.5, RM + s.a, 100 * RM);
      EXPECT_NEAR(*adm.distance / *scaled.distance, 1.0, 1e-11);
    }
  }
}

TEST(AdmissibleFieldBound, ExplainsANoRootOutcome) {
  const SatelliteSystem s;
  const auto strong = admissible_bound_distance(s, outer_cone(35), 1e8, RM + s.a, 100 * RM);
  EXPECT_FALSE(strong.distance.has_value());
  EXPECT_NE(strong.explanation().find("admissible-field criterion"), std::string::npos);
  EXPECT_NE(strong.explanation().find("no root in range"), std::string::npos);
}
