#include "app/lift_off_search.h"

#include <algorithm>

namespace roche::app {

LiftOffSearch lift_off_search(const mesh::TriangleSurface &surface, double primary_radius,
                              double start_distance_RM) {
  double extent = 0;
  for (const auto &v : surface.vertices)
    extent = std::max(extent, v.norm());
  LiftOffSearch search;
  search.d_max = std::max(4.0 * start_distance_RM, 10.0) * primary_radius;
  search.d_min = primary_radius + 2.0 * extent;
  search.tolerance = 1e-5 * primary_radius;
  return search;
}

loads::LiftOff find_lift_off(const loads::SurfaceAnalysis &analysis, const LiftOffSearch &search) {
  return analysis.lift_off(search.d_min, search.d_max, search.tolerance);
}

} // namespace roche::app
