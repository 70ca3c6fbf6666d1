#include "analytic/admissible_field_bound.h"

namespace roche::analytic {

std::array<double, 3> admissible_field_stress(const SatelliteSystem &s, double d,
                                              const std::array<double, 3> &x) {
  const double r2 =
      x[0] * x[0] / (s.a * s.a) + x[1] * x[1] / (s.b * s.b) + x[2] * x[2] / (s.c * s.c);
  auto sigma = volume_averaged_stress(s, d);
  for (double &si : sigma)
    si *= admissible_field_peak * (1.0 - r2);
  return sigma;
}

DisruptionDistance admissible_bound_distance(const SatelliteSystem &s,
                                             const DruckerPragerCone &cone, double cohesion,
                                             double d_min, double d_max) {
  auto result = scaled_average_violation(s, cone, cohesion, admissible_field_peak, d_min, d_max);
  result.criterion = "admissible-field criterion (centre of (5/2) sigma_bar)";
  result.distance_name = "d_bound_admissible";
  result.fails_whole_range_meaning = "this field cannot show the body safe anywhere in range";
  return result;
}

double admissible_critical_cohesion(const SatelliteSystem &s, const DruckerPragerCone &cone,
                                    double d) {
  return admissible_field_peak * critical_cohesion(s, cone, d);
}

} // namespace roche::analytic
