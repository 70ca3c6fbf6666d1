#pragma once
// The rigid-body lift-off distance d_lift of a case's real surface, searched in one range for
// every command that reports it (`roche surface`, `roche run`).
#include "loads/surface_analysis.h"
#include "mesh/triangle_surface.h"

namespace roche::app {

/// Where and how finely d_lift is searched [m].
struct LiftOffSearch {
  double d_min = 0;     ///< just above the primary: its radius + twice the body's extent
  double d_max = 0;     ///< far outside any tidal effect: 4 x start distance, >= 10 radii
  double tolerance = 0; ///< 1e-5 primary radii
};

/// The search range for a body of surface `surface` (body frame, centred) around a primary of
/// radius `primary_radius` [m], for a case starting at `start_distance_RM` [primary radii].
LiftOffSearch lift_off_search(const mesh::TriangleSurface &surface, double primary_radius,
                              double start_distance_RM);

/// d_lift in that range.
loads::LiftOff find_lift_off(const loads::SurfaceAnalysis &analysis, const LiftOffSearch &search);

} // namespace roche::app
