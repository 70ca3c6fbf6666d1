// The elastic first yield of the ellipsoid (docs/theory.md#d-yield-elastic): the exact elastic
// field is checked against the FE loads code's body force (equilibrium by finite differences,
// traction-free surface), the maximum over the body against a brute-force grid, and the
// distance against the limit-analysis ordering d_disrupt <= d_collapse <= d_yield_elastic.
#include "analytic/elastic_first_yield.h"
#include "analytic/holsapple.h"

#include "ellipsoid_loads.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace roche::analytic;
using roche::analytic::test::body_force;
using roche::analytic::test::outer_cone;

namespace {
constexpr double RM = roche::constants::mars_mean_radius;
constexpr double E = 1e8, nu = 0.25;

int voigt(int i, int j) {
  if (i == j)
    return i;
  return i + j == 1 ? 3 : (i + j == 2 ? 4 : 5);
}
} // namespace

TEST(ElasticFirstYield, FieldIsInEquilibriumWithTheLoadsAndTractionFree) {
  const SatelliteSystem s;
  const double d = 2.0 * RM, h = 1.0;
  const ElasticEllipsoid field = elastic_ellipsoid_field(s, E, nu, d);
  EXPECT_LT(field.residual(), 1e-10);
  const double scale = s.density * 0.005; // rho g [Pa/m] of Phobos, the size of div sigma
  for (const auto &f :
       {std::array<double, 3>{0.3, -0.2, 0.4}, {-0.5, 0.4, -0.1}, {0.1, 0.6, 0.2}}) {
    const std::array<double, 3> x{f[0] * s.a, f[1] * s.b, f[2] * s.c};
    const auto b = body_force(s, d, x);
    for (int i = 0; i < 3; ++i) {
      double div = 0;
      for (int j = 0; j < 3; ++j) {
        auto xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        div += (field.stress(xp)[voigt(i, j)] - field.stress(xm)[voigt(i, j)]) / (2 * h);
      }
      // The stress is quadratic: central differences are exact up to round-off.
      EXPECT_NEAR(div + s.density * b[i], 0.0, 1e-6 * scale) << "component " << i;
    }
  }
  for (const auto &n : {std::array<double, 3>{0.6, 0.0, 0.8}, {0.48, -0.6, 0.64}, {0, 1, 0}}) {
    const std::array<double, 3> x{n[0] * s.a, n[1] * s.b, n[2] * s.c};
    const std::array<double, 3> normal{x[0] / (s.a * s.a), x[1] / (s.b * s.b), x[2] / (s.c * s.c)};
    const auto sigma = field.stress(x);
    for (int i = 0; i < 3; ++i) {
      double t = 0;
      for (int j = 0; j < 3; ++j)
        t += sigma[voigt(i, j)] * normal[j] * s.a;
      EXPECT_NEAR(t, 0.0, 1e-9 * scale * s.a) << "traction component " << i;
    }
  }
}

TEST(ElasticFirstYield, LargestExcessBeatsABruteForceGrid) {
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  for (const double cohesion : {4e3, 40e3}) {
    const double d = 1.6 * RM;
    std::array<double, 3> where{};
    const double found = largest_elastic_cone_excess(s, cone, cohesion, E, nu, d, where);
    const ElasticEllipsoid field = elastic_ellipsoid_field(s, E, nu, d);
    double grid = -INFINITY;
    const int n = 40;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int k = -n; k <= n; ++k) {
          const double u = double(i) / n, v = double(j) / n, w = double(k) / n;
          if (u * u + v * v + w * w > 1)
            continue;
          const auto t = field.stress({u * s.a, v * s.b, w * s.c});
          const double p = (t[0] + t[1] + t[2]) / 3;
          const double j2 =
              0.5 * ((t[0] - p) * (t[0] - p) + (t[1] - p) * (t[1] - p) + (t[2] - p) * (t[2] - p)) +
              t[3] * t[3] + t[4] * t[4] + t[5] * t[5];
          grid = std::max(grid, std::sqrt(j2) + cone.s * 3 * p - cone.k_per_cohesion * cohesion);
        }
    // The search is at least as good as the grid and the grid's spacing (a_i / 40) bounds how
    // far below the true maximum the grid can be: a few per cent of k.
    EXPECT_GE(found, grid - 1e-9 * cone.k_per_cohesion * cohesion) << cohesion;
    EXPECT_LT(found - grid, 0.05 * cone.k_per_cohesion * cohesion) << cohesion;
    EXPECT_LE(where[0] * where[0] / (s.a * s.a) + where[1] * where[1] / (s.b * s.b) +
                  where[2] * where[2] / (s.c * s.c),
              1 + 1e-12);
  }
}

TEST(ElasticFirstYield, LiesOutsideTheVolumeAveragedLimit) {
  // The elastic field is statically admissible: inside the cone it proves the body safe, so
  // d_disrupt (no equilibrium closer) <= d_collapse <= d_yield_elastic.
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  double previous = INFINITY;
  for (const double cohesion : {4e3, 10e3, 40e3, 100e3}) {
    const auto fy = elastic_first_yield(s, cone, cohesion, E, nu, RM + s.a, 100 * RM);
    ASSERT_TRUE(fy.search.distance) << fy.search.explanation();
    const double d = *fy.search.distance;
    const auto disrupt = disruption_distance(s, cone, cohesion, RM + s.a, 100 * RM);
    ASSERT_TRUE(disrupt.distance);
    EXPECT_GT(d, *disrupt.distance) << cohesion;
    EXPECT_LT(d, previous) << "more cohesion yields closer in";
    previous = d;
    std::array<double, 3> where{};
    // At the distance the field touches the cone: just outside it is elastic, just inside not.
    EXPECT_LT(largest_elastic_cone_excess(s, cone, cohesion, E, nu, d * (1 + 1e-6), where), 0);
    EXPECT_GT(largest_elastic_cone_excess(s, cone, cohesion, E, nu, d * (1 - 1e-6), where), 0);
    EXPECT_LT(fy.utilisation_at_start, 1);
  }
}

TEST(ElasticFirstYield, CohesionlessSurfaceIsAtYieldFarAway) {
  const SatelliteSystem s;
  const auto fy = elastic_first_yield(s, outer_cone(35), 0, E, nu, RM + s.a, 100 * RM);
  EXPECT_EQ(fy.search.outcome, DisruptionDistance::Outcome::fails_whole_range);
  EXPECT_FALSE(fy.search.distance);
}

TEST(ElasticFirstYield, CriticalCohesionInvertsTheDistance) {
  // C_elastic(d_yield_elastic(C)) = C: k is linear in C, so the cohesion at which the field
  // just fits the cone at d is the one whose first yield is at d.
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  for (const double cohesion : {10e3, 40e3}) {
    const auto fy = elastic_first_yield(s, cone, cohesion, E, nu, RM + s.a, 100 * RM);
    ASSERT_TRUE(fy.search.distance);
    EXPECT_NEAR(elastic_critical_cohesion(s, cone, E, nu, *fy.search.distance), cohesion,
                1e-6 * cohesion);
  }
}
