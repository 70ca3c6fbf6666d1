#include "app/summaries/dem_summary.h"

#include "analytic/roche_limits.h"

#include <array>
#include <cmath>

namespace roche::app {

namespace {

Json number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json();
}

Json inputs_json(const CaseSystem &system, const dem::DemParameters &dp,
                 const dem::RubblePile &pile, double body_volume) {
  Json inputs = Json::object();
  inputs["bulk_density_kg_m3"] = system.body.density;
  inputs["body_volume_km3"] = body_volume / 1e9;
  inputs["particle_count_target"] = dp.particle_count;
  inputs["minimum_radius_m"] = pile.minimum_radius;
  inputs["size_ratio"] = dp.size_ratio;
  inputs["size_distribution_index"] = dp.size_index;
  inputs["normal_restitution"] = dp.contact.normal_restitution;
  inputs["tangential_restitution"] = dp.contact.tangential_restitution;
  inputs["static_friction"] = dp.contact.static_friction;
  inputs["rolling_friction"] = dp.contact.rolling_friction;
  inputs["twisting_friction"] = dp.contact.twisting_friction;
  inputs["shape_parameter"] = dp.contact.shape_parameter;
  inputs["interparticle_cohesion_Pa"] = dp.contact.cohesion;
  inputs["max_overlap_fraction"] = dp.max_overlap;
  inputs["steps_per_contact"] = dp.steps_per_contact;
  inputs["gravity_method"] = dem::to_string(dp.gravity.method);
  inputs["opening_angle"] = dp.gravity.opening_angle;
  inputs["multipole_order"] = dp.gravity.multipole_order;
  inputs["gravity_refresh_steps"] = dp.gravity_refresh;
  inputs["start_distance_RM"] = dp.start_distance;
  inputs["end_distance_RM"] = dp.end_distance;
  inputs["switch_distance_RM"] = dp.switch_distance;
  inputs["step_above_switch_km"] = dp.step_above / 1e3;
  inputs["step_below_switch_km"] = dp.step_below / 1e3;
  inputs["orbits_to_hold"] = dp.hold_orbits;
  inputs["moment_of_inertia_change"] = dp.inertia_change;
  inputs["lost_mass_fraction_at_disruption"] = dp.stop_lost_fraction;
  inputs["clump_linking_factor"] = dp.linking_factor;
  inputs["seed"] = static_cast<unsigned long>(dp.seed);
  inputs["stop_at_first_loss"] = dp.stop_at_first_loss;
  inputs["pile_file"] = dp.pile_file;
  return inputs;
}

Json pile_json(const dem::DemParameters &dp, const dem::RubblePile &pile, bool pile_loaded) {
  Json built = Json::object();
  built["packing_fraction"] = pile.packing_fraction;
  built["mean_contact_number"] = pile.mean_contact_number;
  built["settled_sphere_particles"] = pile.settling_particles;
  built["settled_sphere_interior_packing"] = pile.sphere_packing_fraction;
  built["settled_sphere_interior_contact_number"] = pile.sphere_contact_number;
  built["particle_density_kg_m3"] = pile.particle_density;
  built["central_pressure_Pa"] = pile.scales.central_pressure;
  built["normal_stiffness_N_m"] = pile.scales.normal_stiffness;
  built["contact_duration_s"] = pile.scales.contact_duration;
  built["time_step_s"] = pile.scales.time_step;
  built["build_s"] = pile.build_seconds;
  built["loaded_from_file"] = pile_loaded;
  built["gravity_field_age_s"] = dp.gravity_refresh * pile.scales.time_step;
  return built;
}

// Where the protocol's time went (thread CPU seconds per phase, dem/step_profile.h).
Json profile_json(const dem::StepProfile &pr) {
  Json prof = Json::object();
  prof["steps"] = static_cast<unsigned long>(pr.steps);
  prof["gravity_evaluations"] = static_cast<unsigned long>(pr.gravity_evaluations);
  prof["list_rebuilds"] = static_cast<unsigned long>(pr.rebuilds);
  prof["neighbours_s"] = pr.neighbours;
  prof["contacts_s"] = pr.contacts;
  prof["gather_s"] = pr.gather;
  prof["gravity_build_s"] = pr.gravity_build;
  prof["gravity_walk_s"] = pr.gravity_walk;
  prof["integration_s"] = pr.integration;
  prof["total_s"] = pr.total();
  return prof;
}

} // namespace

DemSummary::DemSummary(const CaseSystem &system, const dem::DemParameters &dp,
                       const dem::RubblePile &pile, double body_volume, std::size_t n_particles,
                       bool resumed, bool pile_loaded, int threads)
    : R1_(system.primary.radius)
    , summary_(Json::object()) {
  summary_["complete"] = false;
  summary_["body"] = system.body.name;
  summary_["primary"] = system.primary.name;
  summary_["shape"] = system.shape.surface.source;
  summary_["d_first_loss_RM"] = Json();
  summary_["d_half_mass_RM"] = Json();
  summary_["n_particles"] = static_cast<unsigned long>(n_particles);
  summary_["wall_s"] = 0.0;
  summary_["resumed"] = resumed;
  summary_["threads"] = threads;
  summary_["d_strip_deeve_RM"] = analytic::strip_distance(system.ellipsoid) / R1_;
  summary_["inputs"] = inputs_json(system, dp, pile, body_volume);
  summary_["rubble_pile"] = pile_json(dp, pile, pile_loaded);
}

void DemSummary::restore(const dem::ProtocolResult &res) {
  if (!res.records.empty()) {
    const auto &r = res.records.back();
    summary_["orbits"] = r.orbit;
    summary_["last_distance_RM"] = r.distance / R1_;
    summary_["lost_fraction"] = r.lost_mass / res.initial_mass;
  }
  if (std::isfinite(res.d_first_loss))
    summary_["d_first_loss_RM"] = res.d_first_loss / R1_;
}

void DemSummary::record_orbit(const dem::OrbitRecord &r, double initial_mass) {
  summary_["orbits"] = r.orbit;
  summary_["last_distance_RM"] = r.distance / R1_;
  summary_["lost_fraction"] = r.lost_mass / initial_mass;
}

void DemSummary::record_first_loss(double distance) {
  summary_["d_first_loss_RM"] = distance / R1_;
}

void DemSummary::finish(const dem::ProtocolResult &result, const dem::StepProfile &profile) {
  summary_["complete"] = true;
  summary_["d_first_loss_RM"] = number_or_null(result.d_first_loss / R1_);
  summary_["d_half_mass_RM"] = number_or_null(result.d_half_mass / R1_);
  summary_["t_first_loss_days"] = number_or_null(result.t_first_loss / 86400);
  summary_["t_half_mass_days"] = number_or_null(result.t_half_mass / 86400);
  summary_["first_loss_angles_deg"] = result.first_loss_angles;
  summary_["first_loss_region_angle_deg"] =
      std::array<Json, 2>{number_or_null(result.first_loss_region_angle[0]),
                          number_or_null(result.first_loss_region_angle[1])};
  summary_["initial_contact_number"] = result.initial_contact_number;
  summary_["stop_reason"] = dem::to_string(result.stop_reason);
  summary_["orbits"] = static_cast<unsigned long>(result.records.size());
  summary_["protocol_wall_s"] = result.wall;
  summary_["step_profile"] = profile_json(profile);
}

void DemSummary::write(const std::filesystem::path &file,
                       const std::vector<dem::RunSegment> &segments) {
  // Summed over the invocations (a resumed run: each up to its last checkpoint).
  double wall = 0;
  Json list = Json::array();
  for (const auto &s : segments) {
    wall += s.wall;
    Json j = Json::object();
    j["wall_s"] = s.wall;
    j["orbits"] = s.orbits;
    list.push_back(j);
  }
  summary_["wall_s"] = wall;
  summary_["segments"] = list;
  write_json_file(file, summary_);
}

} // namespace roche::app
