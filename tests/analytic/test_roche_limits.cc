// Rigid and fluid Roche limits (Agrusa & Michel 2026, Sect. 2.1).
#include "analytic/roche_limits.h"
#include "base/constants.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace roche::analytic;
namespace c = roche::constants;

namespace {
SatelliteSystem phobos_deeve() {
  return SatelliteSystem{};
} // defaults: Mars + Phobos DEEVE
SatelliteSystem sphere(double radius) {
  SatelliteSystem s;
  s.a = s.b = s.c = radius;
  return s;
}
} // namespace

TEST(RocheLimits, ClassicLimitsOfEqualDensitySpheres) {
  // Paper: d_RRL ~ 1.259 R1 for equal densities ((2)^(1/3)); with rotation 3^(1/3) = 1.442.
  SatelliteSystem s = sphere(1e3);
  s.density = s.primary_density();
  EXPECT_NEAR(rigid_roche_limit(s) / s.primary_radius, std::cbrt(2.0), 1e-12);
  EXPECT_NEAR(rigid_roche_limit_rotating(s) / s.primary_radius, std::cbrt(3.0), 1e-12);
  EXPECT_NEAR(fluid_roche_limit(s) / s.primary_radius, 2.455, 1e-12);
}

TEST(RocheLimits, PhobosPaperValues) {
  // Paper Sect. 2.1 and 4.4: d_RRL ~ 1.6 R_M, d_strip ~ 2.03 R_M, fluid limit ~ 3.1 R_M.
  const auto s = phobos_deeve();
  const double R = s.primary_radius;
  EXPECT_NEAR(rigid_roche_limit(s) / R, 1.6, 0.05);
  EXPECT_NEAR(strip_distance(s) / R, 2.03, 0.01);
  EXPECT_NEAR(fluid_roche_limit(s) / R, 3.1, 0.1);
}

TEST(RocheLimits, StripDistanceOfSphereIsRotatingRigidLimit) {
  // Paper, below Eq. 16: for a sphere the shape factor is 1 -> (3 rho1/rho2)^(1/3) R1.
  const auto s = sphere(11e3);
  EXPECT_NEAR(strip_distance(s) / rigid_roche_limit_rotating(s), 1.0, 1e-14);
}

TEST(RocheLimits, FullBalanceTendsToClosedFormForSmallBodies) {
  // The closed form drops O(a/d) terms (Taylor expansion, M1 + M2 ~ M1): the full root must
  // approach it as the body shrinks at fixed density, with an error ~ a/d.
  for (double scale : {1e-1, 1e-2, 1e-3}) {
    SatelliteSystem s = phobos_deeve();
    s.a *= scale;
    s.b *= scale;
    s.c *= scale;
    const double closed = strip_distance(s), full = strip_distance_full(s);
    EXPECT_NEAR(full / closed, 1.0, 2.0 * s.a / closed) << "scale " << scale;
  }
  // At Phobos' size the two differ by less than 1 %.
  const auto s = phobos_deeve();
  EXPECT_NEAR(strip_distance_full(s) / strip_distance(s), 1.0, 0.01);
}

TEST(RocheLimits, FullBalanceIsARootOfTheBalance) {
  const auto s = phobos_deeve();
  const double d = strip_distance_full(s);
  const double scale = c::G * s.satellite_mass() / (s.a * s.a); // surface gravity scale
  EXPECT_NEAR(sub_primary_net_acceleration_maccullagh(s, d) / scale, 0.0, 1e-10);
  EXPECT_LT(sub_primary_net_acceleration_maccullagh(s, 1.01 * d), 0.0); // bound outside
  EXPECT_GT(sub_primary_net_acceleration_maccullagh(s, 0.99 * d), 0.0); // lifts inside
}

TEST(RocheLimits, ValidationNamesTheProblem) {
  SatelliteSystem s = phobos_deeve();
  s.b = 2 * s.a;
  try {
    s.validate();
    FAIL() << "b > a accepted";
  } catch (const roche::InputError &e) {
    EXPECT_NE(std::string(e.what()).find("a >= b >= c"), std::string::npos);
  }
  s = phobos_deeve();
  s.density = -1;
  EXPECT_THROW(s.validate(), roche::InputError);
}

TEST(RocheLimits, PhobosDeeveAgainstIndependentHighPrecisionValues) {
  // Mars (GM 4.282837e13, R 3389.5 km) and the Phobos DEEVE (12.95, 11.30, 9.16 km, 1861 kg/m^3),
  // G = 6.67430e-11, solved once with mpmath 1.3 at 30 digits: Eq. 16 in closed form and
  // findroot of the full balance, paper Eq. 12 (exact tide, M1 + M2, MacCullagh with A, B, C of the
  // ellipsoid) from the closed-form start. Distances in R_M.
  const auto s = phobos_deeve();
  const double R = s.primary_radius;
  EXPECT_NEAR(rigid_roche_limit(s) / R, 1.61697997019875, 1e-12);
  EXPECT_NEAR(rigid_roche_limit_rotating(s) / R, 1.85098000180997, 1e-12);
  EXPECT_NEAR(fluid_roche_limit(s) / R, 3.15074172875289, 1e-12);
  EXPECT_NEAR(strip_distance(s) / R, 2.03373687584624, 1e-12);
  EXPECT_NEAR(strip_distance_full(s) / R, 2.03501201618835, 1e-10);
}

TEST(RocheLimits, FullBalanceOfASphereIsTheExactClassicEquation) {
  // For a sphere B + C - 2A = 0 and Eq. 12 is the paper's Eq. 1 plus rotation:
  // M2/R2^2 = M1/(d-R2)^2 - M1/d^2 + (M1+M2) R2/d^3. Check the root against an independent
  // Newton iteration on that equation, written out here in the variable y = d/R2.
  SatelliteSystem s = sphere(11e3);
  const double q = s.satellite_mass() / s.primary_mass(); // M2/M1
  auto f = [&](double y) {
    return -q + 1 / ((y - 1) * (y - 1)) - 1 / (y * y) + (1 + q) / (y * y * y);
  };
  auto df = [&](double y) {
    return -2 / std::pow(y - 1, 3) + 2 / (y * y * y) - 3 * (1 + q) / std::pow(y, 4);
  };
  double y = strip_distance(s) / s.a; // start from the closed form
  for (int i = 0; i < 50; ++i)
    y -= f(y) / df(y);
  EXPECT_NEAR(strip_distance_full(s) / s.a, y, 1e-10 * y);
  // The closed form drops the O(R2/d) terms: within a few R2/d of the exact root.
  EXPECT_NEAR(strip_distance(s) / s.a / y, 1.0, 3.0 / y);
}
