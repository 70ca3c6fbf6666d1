#pragma once
// Helpers of the analytic tests that check closed-form stress fields of the ellipsoid against the
// FE loads code: the outer Drucker-Prager cone per unit cohesion, and the body force from the
// closed-form ellipsoid gravity plus the loads' quadrupole tide and synchronous rotation (not
// from the volume-averaged stresses the fields are built from).
#include "analytic/ellipsoid_potential.h"
#include "analytic/holsapple.h"
#include "loads/point_mass_tide.h"
#include "materials/drucker_prager_matching.h"

#include <array>

namespace roche::analytic::test {

inline DruckerPragerCone outer_cone(double phi_deg) {
  const auto unit =
      materials::match_cone(materials::ConeMatching::outer, 1.0, phi_deg * constants::pi / 180);
  return {unit.k, unit.s};
}

/// Body force per unit mass [m s^-2] at body-frame x [m] at distance d [m].
inline std::array<double, 3> body_force(const SatelliteSystem &s, double d,
                                        const std::array<double, 3> &x) {
  const auto self = homogeneous_ellipsoid_field({s.a, s.b, s.c}, s.density, x).acceleration;
  const loads::PointMassTide orbital(s.primary_GM, constants::G * s.satellite_mass(),
                                     loads::TideModel::quadrupole);
  const auto tide = orbital.acceleration(loads::Vec3(x[0], x[1], x[2]), d);
  return {self[0] + tide[0], self[1] + tide[1], self[2] + tide[2]};
}

} // namespace roche::analytic::test
