#include "loads/surface_analysis.h"

#include "analytic/root_search.h"
#include "base/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace roche::loads {

std::string LiftOff::explanation() const {
  std::ostringstream s;
  switch (outcome) {
  case Outcome::lifts_at_distance:
    s << "surface material lifts off inside d_lift = " << *distance / 1e3 << " km";
    break;
  case Outcome::lifted_whole_range:
    s << "the net acceleration points outward somewhere already at the largest distance";
    break;
  case Outcome::bound_whole_range:
    s << "the net acceleration points inward everywhere down to the smallest distance";
    break;
  }
  return s.str();
}

SurfaceAnalysis::SurfaceAnalysis(const mesh::TriangleSurface &surface, const SelfGravity &gravity,
                                 const OrbitalField &orbit, double friction_angle,
                                 double max_normal_deviation)
    : orbit_(orbit)
    , friction_angle_(friction_angle) {
  if (surface.triangles.empty())
    throw InputError("surface analysis: the surface has no facets");
  if (!(friction_angle >= 0 && friction_angle <= M_PI / 2))
    throw InputError("surface analysis: the friction angle must lie in [0, 90] deg");
  const std::size_t n = surface.n_triangles();
  centroids_.resize(n);
  normals_.resize(n);
  areas_.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    centroids_[t] = surface.centroid(t);
    const Vec3 av = surface.area_vector(t);
    areas_[t] = av.norm();
    normals_[t] = areas_[t] > 0 ? Vec3(av / areas_[t]) : Vec3::Zero();
    total_area_ += areas_[t];
  }
  // One-ring normals: area vectors summed at each vertex, then over the facet's vertices.
  std::vector<Vec3> vertex_normal(surface.n_vertices(), Vec3::Zero());
  for (std::size_t t = 0; t < n; ++t)
    for (unsigned v : surface.triangles[t])
      vertex_normal[v] += areas_[t] * normals_[t];
  excluded_.assign(n, false);
  const double cos_limit = std::cos(max_normal_deviation);
  for (std::size_t t = 0; t < n; ++t) {
    Vec3 ring = Vec3::Zero();
    for (unsigned v : surface.triangles[t])
      ring += vertex_normal[v];
    excluded_[t] =
        areas_[t] == 0 || ring.norm() == 0 || normals_[t].dot(ring.normalized()) < cos_limit;
    n_excluded_ += excluded_[t];
  }
  gravity_ = gravity.acceleration(centroids_);
}

double SurfaceAnalysis::max_normal_acceleration(double d, std::size_t *facet) const {
  double best = -std::numeric_limits<double>::infinity();
  std::size_t where = 0;
  const std::vector<Vec3> orbital = orbit_.acceleration(centroids_, d);
  for (std::size_t t = 0; t < centroids_.size(); ++t) {
    if (excluded_[t])
      continue;
    const double an = (gravity_[t] + orbital[t]).dot(normals_[t]);
    if (an > best) {
      best = an;
      where = t;
    }
  }
  if (facet)
    *facet = where;
  return best;
}

SurfaceState SurfaceAnalysis::at(double d) const {
  SurfaceState s;
  s.distance = d;
  const std::size_t n = centroids_.size();
  s.net_acceleration.resize(n);
  s.normal_acceleration.resize(n);
  s.slope.resize(n);
  s.max_normal_acceleration = -std::numeric_limits<double>::infinity();
  double steep_area = 0;
  const std::vector<Vec3> orbital = orbit_.acceleration(centroids_, d);
  for (std::size_t t = 0; t < n; ++t) {
    const Vec3 a = gravity_[t] + orbital[t];
    const double an = a.dot(normals_[t]);
    const double norm = a.norm();
    // Slope: angle between a and the inward normal -n.
    const double cosine = norm > 0 ? std::clamp(-an / norm, -1.0, 1.0) : 1.0;
    s.net_acceleration[t] = a;
    s.normal_acceleration[t] = an;
    s.slope[t] = std::acos(cosine);
    if (s.slope[t] > friction_angle_)
      steep_area += areas_[t];
    if (!excluded_[t] && an > s.max_normal_acceleration) {
      s.max_normal_acceleration = an;
      s.max_facet = t;
    }
  }
  s.slope_fraction = steep_area / total_area_;
  return s;
}

LiftOff SurfaceAnalysis::lift_off(double d_min, double d_max, double tolerance) const {
  if (!(d_min > 0 && d_max > d_min))
    throw InputError("surface analysis: the distance range needs 0 < d_min < d_max");
  if (!(tolerance > 0))
    throw InputError("surface analysis: the lift-off tolerance must be > 0");
  LiftOff result;
  if (max_normal_acceleration(d_max, &result.facet) >= 0) {
    result.outcome = LiftOff::Outcome::lifted_whole_range;
    result.point = centroids_[result.facet];
    return result;
  }
  analytic::RootSearchOptions options;
  options.relative_tolerance = tolerance / d_max;
  const auto root = analytic::outermost_root(
      [this](double d) { return max_normal_acceleration(d); }, d_min, d_max, options);
  if (!root) {
    result.outcome = LiftOff::Outcome::bound_whole_range;
    max_normal_acceleration(d_min, &result.facet);
    result.point = centroids_[result.facet];
    return result;
  }
  result.outcome = LiftOff::Outcome::lifts_at_distance;
  result.distance = *root;
  // The facet that lifts first: the maximiser just inside the root.
  max_normal_acceleration(*root * (1 - 1e-9), &result.facet);
  result.point = centroids_[result.facet];
  return result;
}

} // namespace roche::loads
