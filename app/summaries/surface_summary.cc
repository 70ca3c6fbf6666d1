#include "app/summaries/surface_summary.h"

#include "base/constants.h"

namespace roche::app {

Json surface_summary(const SurfaceRecord &r) {
  const auto &system = *r.system;
  const auto &lift = *r.lift;
  const auto &centre = r.loads->centre_of_mass;
  const double R1 = system.primary.radius;
  Json j = Json::object();
  j["body"] = system.body.name;
  j["primary"] = system.primary.name;
  j["n_facets"] = static_cast<unsigned long>(system.shape.surface.n_triangles());
  j["self_gravity"] = r.loads->self_gravity->describe();
  j["orbital_field"] = r.loads->orbital_field->describe();
  j["centre_of_mass_body_km"] =
      std::array<double, 3>{centre[0] / 1e3, centre[1] / 1e3, centre[2] / 1e3};
  j["friction_angle_deg"] = system.material.friction_angle / constants::deg;
  j["d_lift_RM"] = lift.distance ? Json(*lift.distance / R1) : Json();
  j["d_lift_km"] = lift.distance ? Json(*lift.distance / 1e3) : Json();
  j["d_lift_status"] = lift.explanation();
  j["d_lift_tolerance_RM"] = r.search.tolerance / R1;
  j["d_lift_search_range_RM"] = std::array<double, 2>{r.search.d_min / R1, r.search.d_max / R1};
  j["lift_point_body_km"] =
      std::array<double, 3>{lift.point[0] / 1e3, lift.point[1] / 1e3, lift.point[2] / 1e3};
  j["lift_facet"] = static_cast<unsigned long>(lift.facet);
  j["n_facets_excluded_from_lift"] = static_cast<unsigned long>(r.analysis->n_excluded());
  j["d_strip_RM"] = r.d_strip / R1;
  j["d_strip_full_RM"] = r.d_strip_full / R1;
  j["deeve_km"] = std::array<double, 3>{system.ellipsoid.a / 1e3, system.ellipsoid.b / 1e3,
                                        system.ellipsoid.c / 1e3};
  j["deeve_source"] = system.deeve_source;
  j["distances_RM"] = r.curve->distances_RM;
  j["slope_fraction"] = r.curve->slope_fraction;
  j["max_outward_acceleration_m_s2"] = r.curve->max_outward;
  Json where = Json::array();
  for (const auto &p : r.curve->max_point_km)
    where.push_back(Json(p));
  j["max_outward_point_body_km"] = where;
  j["maps"] = r.maps;
  j["self_gravity_seconds"] = r.self_gravity_seconds;
  return j;
}

} // namespace roche::app
