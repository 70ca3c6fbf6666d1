#pragma once
// d_yield_elastic: the distance at which the exact elastic stress field of a homogeneous
// ellipsoid (analytic/elastic_ellipsoid.h; self-gravity, quadrupole tide, synchronous rotation)
// first touches the Drucker-Prager cone anywhere in the body (docs/theory.md#d-yield-elastic).
// For a cohesive body that is elastic far from the primary this is exactly where the FE run's
// classic first yield (Orbit/Onset skin depth = 0) must converge, whatever the element: a
// closed-form reference for the local onset, as d_disrupt is for the volume average.
//
// The stress is sigma(x, d) = sigma_g(x) + d^-3 sigma_t(x), so at each point the cone excess
// sqrt(J2) + s I1 - k is convex in t = d^-3, and so is its maximum over the body: moving inward
// from an elastic start the field reaches the cone once. The maximum over the body is taken on a
// polar grid of the ellipsoid refined by a compass search from its best points.
#include "analytic/elastic_ellipsoid.h"
#include "analytic/holsapple.h"

#include <array>

namespace roche::analytic {

struct ElasticFirstYield {
  /// fails_at_distance: `distance` is d_yield_elastic [m]; fails_whole_range: the elastic
  /// field is at yield already at the search's outer end (for C = 0 the surface is);
  /// survives_whole_range: elastic down to the inner end.
  DisruptionDistance search;
  /// Where the field first reaches the cone (body frame [m]; at the outer end of the range
  /// when the field is at yield there).
  std::array<double, 3> point{};
  /// The largest utilisation sqrt(J2) / (k - s I1) of the elastic field at the outer end.
  double utilisation_at_start = 0;
};

/// The exact elastic field of `system` at distance d [m] (Young's modulus E [Pa], Poisson's
/// ratio nu): the ellipsoid under its self-gravity, the quadrupole tide and synchronous rotation.
ElasticEllipsoid elastic_ellipsoid_field(const SatelliteSystem &system, double E, double nu,
                                         double d);

/// The largest cone excess sqrt(J2) + s I1 - k [Pa] of the elastic field of `system` at
/// distance d [m] (Young's modulus E [Pa], Poisson's ratio nu) over the ellipsoid, and where.
double largest_elastic_cone_excess(const SatelliteSystem &system, const DruckerPragerCone &cone,
                                   double cohesion, double E, double nu, double d,
                                   std::array<double, 3> &where);

/// The least bulk cohesion [Pa] with which the elastic field is inside the cone everywhere at d:
/// max_x (sqrt(J2) + s I1) / k_per_cohesion, because k is linear in C. For a cohesive body that
/// is elastic far out, the least cohesion with no first yield before d.
double elastic_critical_cohesion(const SatelliteSystem &system, const DruckerPragerCone &cone,
                                 double E, double nu, double d);

/// The largest d in [d_min, d_max] at which the elastic field reaches the cone (bisection in
/// t = d^-3 to a relative 1e-10 in d).
ElasticFirstYield elastic_first_yield(const SatelliteSystem &system, const DruckerPragerCone &cone,
                                      double cohesion, double E, double nu, double d_min,
                                      double d_max);

} // namespace roche::analytic
