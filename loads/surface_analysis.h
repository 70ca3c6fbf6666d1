#pragma once
// Rigid-body surface stripping analysis (docs/theory.md#d-lift, issue 4): on every facet of the
// body's surface, at orbital distance d, the net acceleration in the co-rotating body frame
//   a(x; d) = g_self(x) + g_tide(x; d) + w^2 (x, y, 0)
// at the facet centroid, its outward normal component a.n, and the slope: the angle between a
// and the inward normal -n (0 on level ground, 90 deg where a is tangential, > 90 deg where a
// points outward). Self-gravity is evaluated once at the centroids and reused for every d.
// d_lift is the largest d at which a.n > 0 somewhere: loose material there lifts off.
#include "loads/body_force.h"
#include "mesh/triangle_surface.h"

#include <optional>
#include <string>
#include <vector>

namespace roche::loads {

/// The surface state at one distance.
struct SurfaceState {
  double distance = 0;                     ///< d [m]
  std::vector<Vec3> net_acceleration;      ///< per facet [m s^-2]
  std::vector<double> normal_acceleration; ///< a.n per facet [m s^-2], > 0 outward
  std::vector<double> slope;               ///< per facet [rad], in [0, pi]
  double slope_fraction = 0;               ///< area fraction with slope > friction angle
  double max_normal_acceleration = 0;      ///< max of a.n over the facets not excluded [m s^-2]
  std::size_t max_facet = 0;               ///< where
};

struct LiftOff {
  enum class Outcome {
    lifts_at_distance,  ///< a.n > 0 somewhere inside `distance`, nowhere outside it
    lifted_whole_range, ///< a.n > 0 somewhere already at d_max
    bound_whole_range   ///< a.n < 0 everywhere down to d_min
  };
  Outcome outcome = Outcome::bound_whole_range;
  std::optional<double> distance; ///< d_lift [m] (lifts_at_distance only)
  std::size_t facet = 0;          ///< facet where the net acceleration first points outward
  Vec3 point = Vec3::Zero();      ///< its centroid, body frame [m]
  std::string explanation() const;
};

class SurfaceAnalysis {
public:
  /// Evaluates `gravity` at the facet centroids of `surface` (body frame) once.
  /// friction_angle [rad] sets slope_fraction. Facets whose normal deviates by more than
  /// `max_normal_deviation` [rad] from the area-weighted normal of the facets around them (their
  /// vertex one-ring) are mesh artefacts (slivers at the poles of latitude-longitude models) and
  /// are not candidates for d_lift and the lift point; they still count in the maps and slopes.
  SurfaceAnalysis(const mesh::TriangleSurface &surface, const SelfGravity &gravity,
                  const OrbitalField &orbit, double friction_angle,
                  double max_normal_deviation = 60.0 * 3.14159265358979323846 / 180.0);

  /// Full per-facet state at distance d [m].
  SurfaceState at(double d) const;
  /// max_f a.n at distance d [m] (and the facet), without storing the per-facet state.
  double max_normal_acceleration(double d, std::size_t *facet = nullptr) const;
  /// d_lift in [d_min, d_max] [m]: outermost sign change of max_normal_acceleration, scanned
  /// geometrically from d_max (400 points) and bisected to `tolerance` [m].
  LiftOff lift_off(double d_min, double d_max, double tolerance) const;

  std::size_t n_facets() const { return centroids_.size(); }
  const std::vector<Vec3> &centroids() const { return centroids_; }
  const std::vector<Vec3> &normals() const { return normals_; }
  const std::vector<double> &areas() const { return areas_; }
  const std::vector<Vec3> &self_gravity() const { return gravity_; }
  double friction_angle() const { return friction_angle_; }
  /// Facets left out of the d_lift search (see the constructor), and their number.
  const std::vector<bool> &excluded() const { return excluded_; }
  std::size_t n_excluded() const { return n_excluded_; }

private:
  std::vector<Vec3> centroids_, normals_, gravity_;
  std::vector<double> areas_;
  std::vector<bool> excluded_;
  std::size_t n_excluded_ = 0;
  double total_area_ = 0;
  const OrbitalField &orbit_;
  double friction_angle_;
};

} // namespace roche::loads
