#pragma once
// Holsapple's volume-averaged Drucker-Prager limits for a homogeneous, synchronously rotating
// ellipsoid (Holsapple 2008, Eq. 13; Agrusa & Michel 2026, Sect. 2.2). Stress tension-positive.
#include "analytic/satellite_system.h"

#include <array>
#include <optional>
#include <string>

namespace roche::analytic {

/// Drucker-Prager cone f = sqrt(J2) + s I1 - k, with k proportional to the bulk cohesion C:
/// k = k_per_cohesion * C. The matching to Mohr-Coulomb (outer, inner, ...) lives in materials/.
struct DruckerPragerCone {
  double k_per_cohesion = 0; ///< dimensionless
  double s = 0;              ///< dimensionless
};

/// Volume-averaged principal stresses (sigma_x, sigma_y, sigma_z) [Pa] at distance d [m]:
///   sigma_x = [rho2 w^2 - 2 pi rho2^2 G A_x + 2 rho2 GM1/d^3] a^2/5,
///   sigma_y = [rho2 w^2 - 2 pi rho2^2 G A_y -   rho2 GM1/d^3] b^2/5,
///   sigma_z = [          - 2 pi rho2^2 G A_z -   rho2 GM1/d^3] c^2/5,
/// with w^2 = G (M1 + M2) / d^3 (synchronous circular orbit). d = infinity gives self-gravity.
std::array<double, 3> volume_averaged_stress(const SatelliteSystem &system, double d);

/// The same with the shape integrals A = shape_integrals(a, b, c) given (they do not depend on
/// d: distance scans compute them once).
std::array<double, 3> volume_averaged_stress(const SatelliteSystem &system,
                                             const std::array<double, 3> &A, double d);

/// sqrt(J2) + s I1 - k of a principal stress state [Pa]; > 0 means the criterion is violated.
double drucker_prager_excess(const std::array<double, 3> &principal_stress,
                             const DruckerPragerCone &cone, double cohesion);

struct DisruptionDistance {
  enum class Outcome {
    fails_at_distance,    ///< the criterion is violated inside `distance`
    survives_whole_range, ///< no violation between d_max and d_min
    fails_whole_range     ///< violated already at d_max (not self-supporting)
  };
  Outcome outcome = Outcome::survives_whole_range;
  std::optional<double> distance;        ///< [m], set only for fails_at_distance
  double search_min = 0, search_max = 0; ///< the range [d_min, d_max] searched [m]
  /// The criterion and the distance it defines, as the explanation names them.
  std::string criterion = "volume-averaged criterion";
  std::string distance_name = "d_disrupt";
  /// What fails_whole_range means for this criterion.
  std::string fails_whole_range_meaning = "the shape is not self-supporting with this strength";
  /// One sentence: where the criterion is first violated, or why there is no root in range.
  std::string explanation() const;
};

/// d_disrupt: the largest d in [d_min, d_max] at which the volume-averaged criterion is
/// violated, found by a geometric scan from d_max (8 points) and bisection (relative 1e-12).
/// All stresses are affine in x = d^-3 and sqrt(J2) is the norm of an affine function of x, so
/// the excess sqrt(J2) + s I1 - k is convex in x: once violated (moving inward), the criterion
/// stays violated, the sign change is unique and the scan cannot step over a pair of roots.
DisruptionDistance disruption_distance(const SatelliteSystem &system, const DruckerPragerCone &cone,
                                       double cohesion, double d_min, double d_max);

/// The same search for the excess of the scaled average, stress_scale * sigma_bar (scale > 0):
/// the largest d in [d_min, d_max] with stress_scale (sqrt(J2) + s I1)(sigma_bar) - k > 0. The
/// scale keeps the excess convex in d^-3, so the search is as exact as for scale 1
/// (disruption_distance); analytic/admissible_field_bound.h uses scale 5/2.
DisruptionDistance scaled_average_violation(const SatelliteSystem &system,
                                            const DruckerPragerCone &cone, double cohesion,
                                            double stress_scale, double d_min, double d_max);

/// C_crit(d): the least bulk cohesion [Pa] at which the volume-averaged criterion holds at d.
/// Closed form because k is linear in C: C = max(0, (sqrt(J2) + s I1) / k_per_cohesion).
double critical_cohesion(const SatelliteSystem &system, const DruckerPragerCone &cone, double d);

} // namespace roche::analytic
