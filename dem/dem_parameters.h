#pragma once
// The `DEM` case-file section: particles, contact law, gravity, the orbit protocol. Defaults
// reproduce the paper's low-resolution, cohesionless Phobos (Agrusa & Michel 2026, Sect. 3.1).
#include "dem/orbit_protocol.h"
#include "dem/rubble_pile.h"

#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <string>

namespace roche::dem {

struct DemParameters {
  unsigned particle_count = 5500;
  double minimum_radius = 0; ///< [m]; > 0 overrides the count
  double size_ratio = 3;
  double size_index = -3;
  ContactParameters contact; ///< coefficients (stiffness derived at run time)
  double max_overlap = 0.01;
  unsigned steps_per_contact = 30;
  GravitySettings gravity;
  unsigned gravity_refresh = 200;
  double start_distance = 2.76;  ///< [primary radii]
  double end_distance = 1.8;     ///< [primary radii]
  double switch_distance = 2.25; ///< [primary radii]
  double step_above = 24.6e3;    ///< [m]
  double step_below = 12.3e3;    ///< [m]
  unsigned hold_orbits = 10;
  double inertia_change = 0.01;
  double stop_lost_fraction = 0.5;
  double linking_factor = 1.5;
  double collision_radius = 4; ///< [body radii]
  std::uint64_t seed = 1;
  unsigned threads = 0;
  double settling_friction = 0.5;
  double settling_restitution = 0.1;
  unsigned max_orbits = 2000;
  double wall_limit = 0;            ///< [s]; 0: none
  double checkpoint_interval = 600; ///< wall-clock time between checkpoints [s]; 0: never
  bool stop_at_first_loss = false;
  std::string pile_file; ///< read the pile from here if it matches, else build and write it

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Throws InputError naming the parameter (DEM/...) on impossible values.
  void parse_parameters(dealii::ParameterHandler &prm);

  /// Builder settings for a body of bulk density rho [kg m^-3].
  RubblePileSettings pile_settings(double bulk_density) const;
  /// Protocol settings for a primary (GM [m^3 s^-2], radius [m]); max_time_step is left 0.
  ProtocolSettings protocol_settings(double GM, double primary_radius) const;
};

} // namespace roche::dem
