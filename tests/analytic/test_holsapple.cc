// Holsapple volume-averaged stresses, d_disrupt and C_crit (paper Sect. 2.2).
#include "analytic/holsapple.h"
#include "analytic/shape_integrals.h"
#include "materials/drucker_prager_matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace roche::analytic;
using roche::constants::G;
using roche::constants::pi;

namespace {
DruckerPragerCone outer_cone(double phi_deg) {
  const auto unit =
      roche::materials::match_cone(roche::materials::ConeMatching::outer, 1.0, phi_deg * pi / 180);
  return {unit.k, unit.s};
}
constexpr double RM = roche::constants::mars_mean_radius;
} // namespace

TEST(Holsapple, SelfGravitatingSphereIsHydrostatic) {
  // Mean pressure of a uniform self-gravitating sphere: P(r) = (2 pi/3) G rho^2 (R^2 - r^2),
  // volume average (4 pi/15) G rho^2 R^2.
  SatelliteSystem s;
  s.a = s.b = s.c = 11e3;
  const auto sigma = volume_averaged_stress(s, INFINITY);
  const double expected = -4 * pi / 15 * G * s.density * s.density * s.a * s.a;
  for (double si : sigma)
    EXPECT_NEAR(si / expected, 1.0, 1e-13);
}

TEST(Holsapple, MatchesThePapersSimplifiedForm) {
  // Paper Eqs. 20-22: sigma_x = -(2 pi G rho2^2 a^2/5)[A_x - (2/3)(rho1/rho2)(3 + M2/M1)(d/R1)^-3]
  // etc. An independent algebraic route to the same stresses.
  const SatelliteSystem s;
  const auto A = shape_integrals(s.a, s.b, s.c);
  const double q = s.satellite_mass() / s.primary_mass();
  const double r = s.primary_density() / s.density;
  for (double d_RM : {1.5, 2.0, 2.76, 10.0}) {
    const double x = std::pow(d_RM * s.primary_radius / s.primary_radius, -3);
    const double pre = -2 * pi * G * s.density * s.density / 5;
    const double expected[3] = {pre * s.a * s.a * (A[0] - 2.0 / 3 * r * (3 + q) * x),
                                pre * s.b * s.b * (A[1] - 2.0 / 3 * r * q * x),
                                pre * s.c * s.c * (A[2] + 2.0 / 3 * r * x)};
    const auto sigma = volume_averaged_stress(s, d_RM * s.primary_radius);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(sigma[i], expected[i], 1e-12 * std::abs(expected[2])) << "d = " << d_RM;
  }
}

TEST(Holsapple, DisruptionDistanceFallsMonotonicallyAndContinuouslyWithCohesion) {
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  double previous = INFINITY;
  for (double C_kPa = 0; C_kPa <= 60.0 + 1e-9; C_kPa += 0.5) {
    const auto r = disruption_distance(s, cone, C_kPa * 1e3, RM + s.a, 100 * RM);
    ASSERT_TRUE(r.distance.has_value()) << "C = " << C_kPa << " kPa: " << r.explanation();
    const double d = *r.distance / RM;
    EXPECT_LT(d, previous) << "not decreasing at C = " << C_kPa << " kPa";
    // Continuity: a 0.5 kPa step never moves d_disrupt by more than 0.05 R_M.
    if (std::isfinite(previous)) {
      EXPECT_LT(previous - d, 0.05) << "jump at C = " << C_kPa << " kPa";
    }
    previous = d;
  }
}

TEST(Holsapple, CriticalCohesionInvertsDisruptionDistance) {
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  for (double C_kPa : {0.4, 4.0, 10.0, 40.0}) {
    const auto r = disruption_distance(s, cone, C_kPa * 1e3, RM + s.a, 100 * RM);
    ASSERT_TRUE(r.distance.has_value());
    EXPECT_NEAR(critical_cohesion(s, cone, *r.distance) / 1e3, C_kPa, 1e-8 * C_kPa);
  }
}

TEST(Holsapple, CohesionlessPhobosDeeveFailsNearTwoMarsRadii) {
  // Paper Fig. 2 at Phobos' point: d_strip - d_disrupt > 0 (stripping first), d_strip ~ 2.03.
  // The volume-averaged distance of the cohesionless DEEVE lies below d_strip.
  const SatelliteSystem s;
  const auto r = disruption_distance(s, outer_cone(35), 0.0, RM + s.a, 100 * RM);
  ASSERT_TRUE(r.distance.has_value());
  const double d = *r.distance / RM;
  EXPECT_GT(d, 1.5);
  EXPECT_LT(d, 2.03);
  // At d_disrupt the criterion is met exactly, outside it holds.
  EXPECT_NEAR(drucker_prager_excess(volume_averaged_stress(s, *r.distance), outer_cone(35), 0.0),
              0.0, 1e-9 * std::abs(volume_averaged_stress(s, *r.distance)[2]));
  EXPECT_LT(
      drucker_prager_excess(volume_averaged_stress(s, 1.01 * *r.distance), outer_cone(35), 0.0),
      0.0);
}

TEST(Holsapple, ReportsWhenThereIsNoRoot) {
  SatelliteSystem strong;
  const auto cone = outer_cone(35);
  // 10 MPa of cohesion: survives to the primary's surface.
  const auto survive = disruption_distance(strong, cone, 1e7, RM + strong.a, 100 * RM);
  EXPECT_EQ(survive.outcome, DisruptionDistance::Outcome::survives_whole_range);
  EXPECT_FALSE(survive.distance.has_value());
  // A needle (a/c = 10) without friction or cohesion cannot hold itself together at all.
  SatelliteSystem needle;
  needle.b = needle.c = needle.a / 10;
  const auto fails = disruption_distance(needle, outer_cone(0), 0.0, RM + needle.a, 100 * RM);
  EXPECT_EQ(fails.outcome, DisruptionDistance::Outcome::fails_whole_range);
}

namespace {
/// d_disrupt without any root search: the volume-averaged stresses are affine in x = d^-3,
/// sigma_i = P_i + Q_i x, so sqrt(J2) = k - s I1 is, squared, a quadratic in x whose smallest
/// admissible root (k - s I1 >= 0) above x(d_max) is the answer. Long double throughout.
/// Returns NaN when there is no root for d in [d_min, d_max].
double disruption_distance_by_quadratic(const SatelliteSystem &s, const DruckerPragerCone &cone,
                                        double cohesion, double d_min, double d_max) {
  using L = long double;
  const auto A = shape_integrals(s.a, s.b, s.c);
  const L rho = s.density, GM1 = s.primary_GM;
  const L GMt = G * (s.primary_mass() + s.satellite_mass());
  const L self = 2 * L(pi) * rho * rho * L(G);
  const L a2 = L(s.a) * s.a / 5, b2 = L(s.b) * s.b / 5, c2 = L(s.c) * s.c / 5;
  const L P[3] = {-self * A[0] * a2, -self * A[1] * b2, -self * A[2] * c2};
  const L Q[3] = {(rho * GMt + 2 * rho * GM1) * a2, (rho * GMt - rho * GM1) * b2, -rho * GM1 * c2};
  const L I1P = P[0] + P[1] + P[2], I1Q = Q[0] + Q[1] + Q[2];
  L dPdP = 0, dPdQ = 0, dQdQ = 0;
  for (int i = 0; i < 3; ++i) {
    const L dp = P[i] - I1P / 3, dq = Q[i] - I1Q / 3;
    dPdP += dp * dp;
    dPdQ += dp * dq;
    dQdQ += dq * dq;
  }
  // J2 = (dP + x dQ).(dP + x dQ)/2 = (m - n x)^2 with m = k - s I1P, n = s I1Q.
  const L m = L(cone.k_per_cohesion) * cohesion - L(cone.s) * I1P, n = L(cone.s) * I1Q;
  const L qa = dQdQ / 2 - n * n, qb = dPdQ + 2 * m * n, qc = dPdP / 2 - m * m;
  const L x_lo = 1 / (L(d_max) * d_max * d_max), x_hi = 1 / (L(d_min) * d_min * d_min);
  std::vector<L> roots;
  if (std::abs(qa) * x_hi < 1e-15L * std::abs(qb)) {
    roots.push_back(-qc / qb);
  } else {
    const L disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const L r = std::sqrt(disc), t = -(qb + (qb >= 0 ? r : -r)) / 2; // no cancellation
      roots.push_back(t / qa);
      roots.push_back(qc / t);
    }
  }
  L best = INFINITY;
  for (L x : roots)
    if (x >= x_lo && x <= x_hi && m - n * x >= 0)
      best = std::min(best, x);
  return std::isfinite(best) ? double(1 / std::cbrt(best)) : NAN;
}
} // namespace

TEST(Holsapple, DisruptionDistanceMatchesTheClosedFormQuadratic) {
  // The bracketing search against an independent closed-form solution, over random shapes
  // (a/b, b/c in [1, 2]), cohesions 0-50 kPa and friction angles 5-45 deg. Agreement 1e-10
  // relative; both must agree on whether a root exists.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ratio(1.0, 2.0), cohesion(0.0, 50e3), phi(5.0, 45.0);
  int with_root = 0;
  for (int i = 0; i < 400; ++i) {
    SatelliteSystem s;
    const double p = ratio(rng), q = ratio(rng), R = s.equivalent_radius();
    s.a = R * std::cbrt(p * p * q);
    s.b = s.a / p;
    s.c = s.b / q;
    const double C = i % 4 == 0 ? 0.0 : cohesion(rng);
    const auto cone = outer_cone(phi(rng));
    const double d_min = RM + s.a, d_max = 100 * RM;
    const auto r = disruption_distance(s, cone, C, d_min, d_max);
    const double expected = disruption_distance_by_quadratic(s, cone, C, d_min, d_max);
    if (r.outcome == DisruptionDistance::Outcome::fails_whole_range)
      continue; // not reached with these strengths; covered by ReportsWhenThereIsNoRoot
    ASSERT_EQ(r.distance.has_value(), std::isfinite(expected))
        << "shape " << p << ", " << q << ", C = " << C << ": " << r.explanation();
    if (r.distance) {
      ++with_root;
      EXPECT_NEAR(*r.distance / expected, 1.0, 1e-10)
          << "shape " << p << ", " << q << ", C = " << C;
    }
  }
  EXPECT_GT(with_root, 300);
}

TEST(Holsapple, DisruptionDistanceIsASmoothDecreasingFunctionOfCohesion) {
  // Continuity in the strong sense: d_disrupt(C) is differentiable, with the slope the implicit
  // function theorem gives, dd/dC = k_per_cohesion / (d excess / d d) < 0 at the root. The
  // centred difference over +-1 Pa must match it to 1e-4 relative, from C = 0 to 40 kPa.
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  const auto A = shape_integrals(s.a, s.b, s.c);
  auto d_of = [&](double C) {
    return *disruption_distance(s, cone, C, RM + s.a, 100 * RM).distance;
  };
  for (double C : {1.0, 400.0, 4e3, 4e4}) {
    const double d = d_of(C), h = 1.0;
    const double slope = (d_of(C + h) - d_of(C - h)) / (2 * h);
    const double dd = 1e-6 * d;
    const double dexcess = (drucker_prager_excess(volume_averaged_stress(s, A, d + dd), cone, C) -
                            drucker_prager_excess(volume_averaged_stress(s, A, d - dd), cone, C)) /
                           (2 * dd);
    const double expected = cone.k_per_cohesion / dexcess;
    EXPECT_LT(slope, 0.0) << "C = " << C << " Pa";
    EXPECT_NEAR(slope / expected, 1.0, 1e-4) << "C = " << C << " Pa";
  }
  // Right-continuous at C = 0, no jump as cohesion appears: the one-sided difference over
  // 0.01 Pa has the implicit slope at C = 0 (to 1e-3; its bisection noise is ~1e-12 d / 0.01 Pa).
  const double d0 = d_of(0.0), h = 0.01;
  const double dexcess0 =
      (drucker_prager_excess(volume_averaged_stress(s, A, d0 * (1 + 1e-6)), cone, 0) -
       drucker_prager_excess(volume_averaged_stress(s, A, d0 * (1 - 1e-6)), cone, 0)) /
      (2e-6 * d0);
  EXPECT_NEAR(((d_of(h) - d0) / h) / (cone.k_per_cohesion / dexcess0), 1.0, 1e-3);
}

TEST(Holsapple, CriticalCohesionIsZeroAtTheCohesionlessDistanceAndOutside) {
  const SatelliteSystem s;
  const auto cone = outer_cone(35);
  const double d0 = *disruption_distance(s, cone, 0.0, RM + s.a, 100 * RM).distance;
  // At d_disrupt(0) the cohesionless body is exactly at the limit: C_crit = 0 to round-off
  // (1e-9 of the stress scale); outside it, none is needed; inside, some is.
  const double scale = std::abs(volume_averaged_stress(s, d0)[2]) / cone.k_per_cohesion;
  EXPECT_NEAR(critical_cohesion(s, cone, d0), 0.0, 1e-9 * scale);
  EXPECT_EQ(critical_cohesion(s, cone, 1.05 * d0), 0.0);
  EXPECT_GT(critical_cohesion(s, cone, 0.95 * d0), 0.0);
}
