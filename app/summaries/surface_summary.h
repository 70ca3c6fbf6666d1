#pragma once
// surface.json of `roche surface`: d_lift of the real shape and where, d_strip of the DEEVE
// beside it, the slope-fraction curve and the list of surface maps.
#include "app/case_loads.h"
#include "app/case_system.h"
#include "app/json.h"
#include "app/lift_off_search.h"
#include "loads/surface_analysis.h"

#include <array>
#include <vector>

namespace roche::app {

/// The slope fraction and the largest outward acceleration per distance of the curve.
struct SurfaceCurve {
  std::vector<double> distances_RM; ///< outermost first
  std::vector<double> slope_fraction;
  std::vector<double> max_outward;                 ///< [m s^-2]
  std::vector<std::array<double, 3>> max_point_km; ///< where, body frame
};

struct SurfaceRecord {
  const CaseSystem *system = nullptr;
  const CaseLoads *loads = nullptr;
  const loads::SurfaceAnalysis *analysis = nullptr;
  const loads::LiftOff *lift = nullptr;
  LiftOffSearch search;
  double d_strip = 0;      ///< [m]
  double d_strip_full = 0; ///< [m]
  const SurfaceCurve *curve = nullptr;
  Json maps = Json::array(); ///< one object per map written
  double self_gravity_seconds = 0;
};

Json surface_summary(const SurfaceRecord &record);

} // namespace roche::app
