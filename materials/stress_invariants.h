#pragma once
// Stress invariants and the Drucker-Prager yield measures (tension positive; docs/theory.md#units,
// #utilisation).
#include "materials/stress_update.h"

#include <cmath>

namespace roche::materials {

/// I1 = tr(sigma) [Pa].
inline double first_invariant(const Stress &sigma) {
  return trace(sigma);
}

/// sqrt(J2), J2 = s:s / 2 with s the deviator [Pa].
inline double sqrt_j2(const Stress &sigma) {
  const Stress s = deviator(sigma);
  return std::sqrt(0.5 * (s * s));
}

/// f = sqrt(J2) + s I1 - k [Pa].
inline double drucker_prager_yield(const Stress &sigma, double k, double s) {
  return sqrt_j2(sigma) + s * first_invariant(sigma) - k;
}

/// Utilisation reported where the available strength k - s I1 is not positive but the stress
/// has a deviator (beyond the cone's apex; only reachable by the elastic model).
constexpr double utilisation_beyond_apex = 1e6;

/// Yield utilisation sqrt(J2) / (k - s I1) [-]: 0 unloaded, 1 on the cone. Where k - s I1 <= 0
/// (at or beyond the apex, e.g. zero stress with C = 0) it is 1 when sqrt(J2) = 0 (the apex is on
/// the yield surface) and `utilisation_beyond_apex` otherwise; it is never NaN and is capped at
/// `utilisation_beyond_apex`.
inline double yield_utilisation(double sqrt_j2_value, double i1, double k, double s) {
  const double available = k - s * i1;
  if (available > 0)
    return std::fmin(sqrt_j2_value / available, utilisation_beyond_apex);
  return sqrt_j2_value > 0 ? utilisation_beyond_apex : 1.0;
}

} // namespace roche::materials
