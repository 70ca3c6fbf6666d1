#include "analytic/elastic_first_yield.h"

#include "analytic/root_search.h"
#include "analytic/shape_integrals.h"
#include "base/errors.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace roche::analytic {

namespace {

/// Polar sampling of the unit ball: radii k / radial_samples and directions on a Fibonacci
/// sphere. The field is a quadratic polynomial, so this finds the basin of the maximum; the
/// compass search below then resolves it to `final_step`.
constexpr int radial_samples = 12;
constexpr int direction_samples = 300;
constexpr int refined_starts = 6;
constexpr double initial_step = 0.08;
constexpr double final_step = 1e-7;

/// The body force rho B x of self-gravity, quadrupole tide and synchronous rotation, from the
/// volume-averaged stresses sigma_bar_i = rho B_i a_i^2 / 5 (holsapple.h).
std::array<double, 3> body_force_coefficients(const SatelliteSystem &s,
                                              const std::array<double, 3> &A, double d) {
  const auto sigma_bar = volume_averaged_stress(s, A, d);
  const std::array<double, 3> axes{s.a, s.b, s.c};
  std::array<double, 3> rho_B{};
  for (int i = 0; i < 3; ++i)
    rho_B[i] = 5 * sigma_bar[i] / (axes[i] * axes[i]);
  return rho_B;
}

struct Field {
  ElasticEllipsoid elastic;
  std::array<double, 3> axes;
  DruckerPragerCone cone;
  double cohesion;

  /// Point of the ellipsoid for a point u of the unit ball (projected onto it if outside).
  std::array<double, 3> at(std::array<double, 3> u) const {
    const double r = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (r > 1)
      for (double &c : u)
        c /= r;
    return {u[0] * axes[0], u[1] * axes[1], u[2] * axes[2]};
  }
  double sqrt_j2(const ElasticEllipsoid::Stress &s) const {
    const double p = (s[0] + s[1] + s[2]) / 3;
    const double dev = (s[0] - p) * (s[0] - p) + (s[1] - p) * (s[1] - p) + (s[2] - p) * (s[2] - p);
    return std::sqrt(0.5 * dev + s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  }
  double excess(const std::array<double, 3> &u) const {
    const auto s = elastic.stress(at(u));
    return sqrt_j2(s) + cone.s * (s[0] + s[1] + s[2]) - cone.k_per_cohesion * cohesion;
  }
  double utilisation(const std::array<double, 3> &u) const {
    const auto s = elastic.stress(at(u));
    const double available = cone.k_per_cohesion * cohesion - cone.s * (s[0] + s[1] + s[2]);
    const double q = sqrt_j2(s);
    return available > 0 ? q / available : (q > 0 ? INFINITY : 1.0);
  }
};

Field field_at(const SatelliteSystem &s, const std::array<double, 3> &A,
               const DruckerPragerCone &cone, double cohesion, double E, double nu, double d) {
  const std::array<double, 3> axes{s.a, s.b, s.c};
  return Field{ElasticEllipsoid(axes, body_force_coefficients(s, A, d), E, nu), axes, cone,
               cohesion};
}

std::vector<std::array<double, 3>> ball_samples() {
  std::vector<std::array<double, 3>> points{{0, 0, 0}};
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int k = 1; k <= radial_samples; ++k) {
    const double r = static_cast<double>(k) / radial_samples;
    for (int j = 0; j < direction_samples; ++j) {
      const double z = 1 - (2 * j + 1.0) / direction_samples;
      const double rho = std::sqrt(1 - z * z), phi = golden * j;
      points.push_back({r * rho * std::cos(phi), r * rho * std::sin(phi), r * z});
    }
  }
  return points;
}

/// max over the unit ball of `value(u)`, and its argument.
template <class Value>
double maximise(const Value &value, std::array<double, 3> &argmax) {
  static const std::vector<std::array<double, 3>> samples = ball_samples();
  std::vector<std::pair<double, std::size_t>> ranked;
  ranked.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    ranked.emplace_back(value(samples[i]), i);
  const std::size_t starts = std::min<std::size_t>(refined_starts, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + starts, ranked.end(),
                    [](const auto &x, const auto &y) { return x.first > y.first; });
  double best = -INFINITY;
  for (std::size_t n = 0; n < starts; ++n) {
    std::array<double, 3> u = samples[ranked[n].second];
    double f = ranked[n].first;
    for (double step = initial_step; step >= final_step;) {
      bool moved = false;
      for (int axis = 0; axis < 3 && !moved; ++axis)
        for (const double sign : {1.0, -1.0}) {
          auto trial = u;
          trial[axis] += sign * step;
          const double r =
              std::sqrt(trial[0] * trial[0] + trial[1] * trial[1] + trial[2] * trial[2]);
          if (r > 1)
            for (double &c : trial)
              c /= r;
          const double ft = value(trial);
          if (ft > f) {
            u = trial;
            f = ft;
            moved = true;
            break;
          }
        }
      if (!moved)
        step *= 0.5;
    }
    if (f > best) {
      best = f;
      argmax = u;
    }
  }
  return best;
}

} // namespace

ElasticEllipsoid elastic_ellipsoid_field(const SatelliteSystem &s, double E, double nu, double d) {
  return ElasticEllipsoid({s.a, s.b, s.c},
                          body_force_coefficients(s, shape_integrals(s.a, s.b, s.c), d), E, nu);
}

double largest_elastic_cone_excess(const SatelliteSystem &s, const DruckerPragerCone &cone,
                                   double cohesion, double E, double nu, double d,
                                   std::array<double, 3> &where) {
  const Field field = field_at(s, shape_integrals(s.a, s.b, s.c), cone, cohesion, E, nu, d);
  std::array<double, 3> u{};
  const double excess = maximise([&](const auto &v) { return field.excess(v); }, u);
  where = field.at(u);
  return excess;
}

double elastic_critical_cohesion(const SatelliteSystem &s, const DruckerPragerCone &cone, double E,
                                 double nu, double d) {
  if (!(cone.k_per_cohesion > 0))
    throw InputError("the elastic critical cohesion needs a cone with k proportional to C");
  std::array<double, 3> where{};
  return std::max(0.0, largest_elastic_cone_excess(s, cone, 0, E, nu, d, where)) /
         cone.k_per_cohesion;
}

ElasticFirstYield elastic_first_yield(const SatelliteSystem &s, const DruckerPragerCone &cone,
                                      double cohesion, double E, double nu, double d_min,
                                      double d_max) {
  s.validate();
  if (!(cohesion >= 0))
    throw InputError("cohesion must be >= 0");
  if (!(d_min > 0 && d_min < d_max))
    throw InputError("the elastic first-yield search needs 0 < d_min < d_max");
  const auto A = shape_integrals(s.a, s.b, s.c);
  ElasticFirstYield result;
  auto &search = result.search;
  search.criterion = "elastic first yield (exact elastic ellipsoid)";
  search.distance_name = "d_yield_elastic";
  search.fails_whole_range_meaning = "the elastic field is at yield already there";
  search.search_min = d_min;
  search.search_max = d_max;
  {
    const Field start = field_at(s, A, cone, cohesion, E, nu, d_max);
    std::array<double, 3> u{};
    result.utilisation_at_start = maximise([&](const auto &v) { return start.utilisation(v); }, u);
  }
  auto excess = [&](double d, std::array<double, 3> &where) {
    return largest_elastic_cone_excess(s, cone, cohesion, E, nu, d, where);
  };
  if (excess(d_max, result.point) >= 0) {
    search.outcome = DisruptionDistance::Outcome::fails_whole_range;
    return result;
  }
  std::array<double, 3> where{};
  if (excess(d_min, where) < 0) {
    search.outcome = DisruptionDistance::Outcome::survives_whole_range;
    return result;
  }
  // Bisection in t = d^-3, in which the largest excess is convex: one sign change.
  const double t = bisect([&](double t) { return excess(std::pow(t, -1.0 / 3), where); },
                          std::pow(d_max, -3), std::pow(d_min, -3), 1e-10);
  search.outcome = DisruptionDistance::Outcome::fails_at_distance;
  search.distance = std::pow(t, -1.0 / 3);
  excess(*search.distance, result.point);
  return result;
}

} // namespace roche::analytic
