#pragma once
// The lower-bound (safe) distance of a homogeneous ellipsoid from one statically admissible
// stress field (docs/theory.md#admissible-field-bound). For the body force b = B x with B
// diagonal (self-gravity, quadrupole tide, synchronous rotation), the field
//   sigma(x) = (5/2) sigma_bar (1 - sum_i x_i^2 / a_i^2),
// sigma_bar the volume average of holsapple.h, satisfies div sigma + rho b = 0 (because
// sigma_bar_i = rho B_i a_i^2 / 5) and vanishes on the surface. By the lower-bound theorem of
// limit analysis (associated flow) the body cannot collapse while this field is inside the
// Drucker-Prager cone everywhere. Since sigma(x) = t (5/2) sigma_bar with t in [0, 1] and the
// cone excess is t (5/2)(sqrt(J2) + s I1)(sigma_bar) - k, the centre (t = 1) is always worst.
#include "analytic/holsapple.h"

#include <array>

namespace roche::analytic {

/// Peak of the admissible field over its volume average (at the centre): 5/2.
constexpr double admissible_field_peak = 2.5;

/// Principal stresses [Pa] (along the body axes, tension positive) of the admissible field at
/// body-frame point x [m] inside the ellipsoid, at distance d [m].
std::array<double, 3> admissible_field_stress(const SatelliteSystem &system, double d,
                                              const std::array<double, 3> &x);

/// d_bound_admissible: the largest d in [d_min, d_max] at which the admissible field leaves
/// the cone, i.e. (5/2)(sqrt(J2) + s I1)(sigma_bar) - k > 0 (same search as
/// disruption_distance). Farther out the body is safe; d_collapse <= d_bound_admissible.
DisruptionDistance admissible_bound_distance(const SatelliteSystem &system,
                                             const DruckerPragerCone &cone, double cohesion,
                                             double d_min, double d_max);

/// The least bulk cohesion [Pa] for which the admissible field is inside the cone at d:
/// exactly (5/2) critical_cohesion(system, cone, d), because k is linear in C.
double admissible_critical_cohesion(const SatelliteSystem &system, const DruckerPragerCone &cone,
                                    double d);

} // namespace roche::analytic
