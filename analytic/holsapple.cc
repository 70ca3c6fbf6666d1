#include "analytic/holsapple.h"

#include "analytic/root_search.h"
#include "analytic/shape_integrals.h"

#include <cmath>
#include <limits>

namespace roche::analytic {

using constants::G;
using constants::pi;

std::array<double, 3> volume_averaged_stress(const SatelliteSystem &s, double d) {
  return volume_averaged_stress(s, shape_integrals(s.a, s.b, s.c), d);
}

std::array<double, 3> volume_averaged_stress(const SatelliteSystem &s,
                                             const std::array<double, 3> &A, double d) {
  const double rho = s.density;
  const double tide = std::isinf(d) ? 0.0 : s.primary_GM / (d * d * d); // GM1 / d^3
  const double omega2 =
      std::isinf(d) ? 0.0 : G * (s.primary_mass() + s.satellite_mass()) / (d * d * d);
  const double self = 2.0 * pi * rho * rho * G;
  return {(rho * omega2 - self * A[0] + 2.0 * rho * tide) * s.a * s.a / 5.0,
          (rho * omega2 - self * A[1] - rho * tide) * s.b * s.b / 5.0,
          (-self * A[2] - rho * tide) * s.c * s.c / 5.0};
}

double drucker_prager_excess(const std::array<double, 3> &p, const DruckerPragerCone &cone,
                             double cohesion) {
  const double J2 = ((p[0] - p[1]) * (p[0] - p[1]) + (p[1] - p[2]) * (p[1] - p[2]) +
                     (p[2] - p[0]) * (p[2] - p[0])) /
                    6.0;
  const double I1 = p[0] + p[1] + p[2];
  return std::sqrt(J2) + cone.s * I1 - cone.k_per_cohesion * cohesion;
}

std::string DisruptionDistance::explanation() const {
  switch (outcome) {
  case Outcome::fails_at_distance:
    return criterion + " first violated at " + distance_name;
  case Outcome::survives_whole_range:
    return "no root in range: the " + criterion + " holds down to the smallest distance searched";
  case Outcome::fails_whole_range:
    return "no root in range: the " + criterion +
           " is violated already at the largest distance searched (" + fails_whole_range_meaning +
           ")";
  }
  return {};
}

DisruptionDistance disruption_distance(const SatelliteSystem &s, const DruckerPragerCone &cone,
                                       double cohesion, double d_min, double d_max) {
  return scaled_average_violation(s, cone, cohesion, 1.0, d_min, d_max);
}

DisruptionDistance scaled_average_violation(const SatelliteSystem &s, const DruckerPragerCone &cone,
                                            double cohesion, double stress_scale, double d_min,
                                            double d_max) {
  s.validate();
  if (!(cohesion >= 0))
    throw InputError("cohesion must be >= 0");
  if (!(stress_scale > 0))
    throw InputError("the stress scale of the averaged criterion must be > 0");
  const auto A = shape_integrals(s.a, s.b, s.c);
  auto excess = [&](double d) {
    auto sigma = volume_averaged_stress(s, A, d);
    for (double &si : sigma)
      si *= stress_scale;
    return drucker_prager_excess(sigma, cone, cohesion);
  };
  DisruptionDistance result;
  result.search_min = d_min;
  result.search_max = d_max;
  if (excess(d_max) > 0) {
    result.outcome = DisruptionDistance::Outcome::fails_whole_range;
    return result;
  }
  // The excess is convex in x = d^-3 (see holsapple.h): with excess(d_max) < 0 there is at most
  // one sign change in [d_min, d_max], so a coarse scan (kept as a guard) and bisection are exact.
  RootSearchOptions options;
  options.scan_points = 8;
  const auto root = outermost_root(excess, d_min, d_max, options);
  if (root) {
    result.outcome = DisruptionDistance::Outcome::fails_at_distance;
    result.distance = *root;
  }
  return result;
}

double critical_cohesion(const SatelliteSystem &s, const DruckerPragerCone &cone, double d) {
  s.validate();
  if (!(cone.k_per_cohesion > 0))
    throw InputError("critical cohesion needs a cone whose k grows with cohesion");
  const double demand = drucker_prager_excess(volume_averaged_stress(s, d), cone, 0.0);
  return std::max(0.0, demand / cone.k_per_cohesion);
}

} // namespace roche::analytic
