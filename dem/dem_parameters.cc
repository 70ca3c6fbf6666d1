#include "dem/dem_parameters.h"

#include "base/constants.h"
#include "base/errors.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace roche::dem {

void DemParameters::declare_parameters(dealii::ParameterHandler &prm) {
  using namespace dealii::Patterns;
  prm.enter_subsection("DEM");
  // Particles (paper Sect. 3.1: ~5500 particles, index -3, size ratio 3).
  prm.declare_entry("Particle count", "5500", Integer(10),
                    "Target number of particles in the carved body (the paper's low "
                    "resolution: ~5500). Used when 'Minimum radius (m)' is 0.");
  prm.declare_entry("Minimum radius (m)", "0", Double(0),
                    "Smallest particle radius [m]; > 0 overrides 'Particle count' (the paper: "
                    "~333 m low, 200 m high resolution).");
  prm.declare_entry("Size ratio", "3", Double(1), "Largest over smallest particle radius.");
  prm.declare_entry("Size distribution index", "-3", Double(),
                    "Differential power-law index q of the radii, dN/dr ~ r^q.");
  // Contact law. Defaults: the 'gravel' set commonly used with pkdgrav's SSDEM (Zhang et al.
  // 2017), angle of repose ~35 deg.
  prm.declare_entry("Normal restitution", "0.55", Double(0, 1), "e_n in (0, 1].");
  prm.declare_entry("Tangential restitution", "0.55", Double(0, 1), "e_t in (0, 1].");
  prm.declare_entry("Static friction", "1.0", Double(0), "Coulomb coefficient mu_s.");
  prm.declare_entry("Rolling friction", "1.05", Double(0),
                    "mu_r: rolling torque limit mu_r N beta r_eff.");
  prm.declare_entry("Twisting friction", "1.3", Double(0),
                    "mu_t: twisting torque limit mu_t N beta r_eff.");
  prm.declare_entry("Shape parameter", "0.5", Double(0, 1),
                    "beta: contact-patch radius beta r_eff (rolling, twisting, cohesion).");
  prm.declare_entry("Interparticle cohesion (Pa)", "0", Double(0),
                    "c [Pa]: cohesive force c (2 beta r_eff)^2 between touching particles. "
                    "Bulk cohesion ~ beta^2 N_c eta tan(phi) c / (4 pi) ~ 4 % of c.");
  prm.declare_entry("Maximum overlap (fraction of radius)", "0.01", Double(0, 0.5),
                    "Largest expected overlap under the central overburden pressure; sets the "
                    "normal stiffness.");
  prm.declare_entry("Steps per contact", "30", Integer(5),
                    "Time steps per duration of the shortest contact.");
  // Gravity.
  prm.declare_entry("Gravity method", "tree", Selection("tree|direct"),
                    "Self-gravity: Barnes-Hut octree or direct O(N^2) summation.");
  prm.declare_entry("Opening angle", "0.5", Double(0, 1.5), "Barnes-Hut theta.");
  prm.declare_entry("Multipole order", "quadrupole", Selection("monopole|quadrupole"),
                    "Cell moments used by the tree.");
  prm.declare_entry("Gravity refresh interval (steps)", "200", Integer(1),
                    "Steps between self-gravity evaluations (the field is kept in the "
                    "co-rotating frame, where the body is at rest, in between). At 200 the "
                    "stored field differs from a fresh one by 1.7e-4 (median) just before a "
                    "refresh on the 5500-particle Phobos pile, less than the tree's own error "
                    "(docs/dem.md).");
  // Orbit protocol.
  prm.declare_entry("Start distance (primary radii)", "2.76", Double(1),
                    "d0 of the circular synchronous orbit (Phobos today: 2.76).");
  prm.declare_entry("End distance (primary radii)", "1.8", Double(1),
                    "Stop when the orbit would shrink below this.");
  prm.declare_entry("Switch distance (primary radii)", "2.25", Double(1),
                    "Below it the orbit shrinks by 'Step below switch (km)'.");
  prm.declare_entry("Step above switch (km)", "24.6", Double(0),
                    "Orbit decrement per orbit above the switch distance (the paper: one Phobos "
                    "diameter, 24.6 km).");
  prm.declare_entry("Step below switch (km)", "12.3", Double(0),
                    "Orbit decrement below the switch distance (one Phobos radius).");
  prm.declare_entry("Orbits to hold", "10", Integer(0),
                    "After particles are lost or a moment of inertia changes, hold the orbit "
                    "until this many consecutive quiet orbits pass.");
  prm.declare_entry("Moment of inertia change", "0.01", Double(0),
                    "Relative change of a principal moment (orbit to orbit) that holds.");
  prm.declare_entry("Lost mass fraction at disruption", "0.5", Double(0, 1),
                    "Stop (disruption) when this fraction of the mass is lost.");
  prm.declare_entry("Clump linking factor", "1.5", Double(1),
                    "Friends-of-friends linking length in units of r_i + r_j for the bound "
                    "body (largest group).");
  prm.declare_entry("Debris collision radius (body radii)", "4", Double(1),
                    "Particles farther than this from the body's centre do not collide.");
  prm.declare_entry("Maximum orbits", "2000", Integer(1), "Safety stop.");
  prm.declare_entry("Wall-clock limit (h)", "0", Double(0),
                    "Stop after this much wall-clock time of one invocation, leaving a "
                    "checkpoint (continue with `roche dem --resume`); 0: none.");
  prm.declare_entry("Checkpoint interval (min)", "10", Double(0),
                    "Write dem-checkpoint.bin in the output folder at the end of the first orbit "
                    "after this much wall-clock time [min] since the last one, so that a killed "
                    "run continues, bit for bit, with `roche dem --resume`; 0: only when the run "
                    "stops at the wall-clock or orbit limit.");
  prm.declare_entry("Stop at first loss", "false", Bool(),
                    "Stop after the first orbit whose largest clump lost a particle (the "
                    "stripping distance only: for studies that do not need the disruption).");
  // Construction and run.
  prm.declare_entry("Settling friction", "0.5", Double(0),
                    "mu_s while the random packing settles (no rolling/twisting resistance).");
  prm.declare_entry("Settling restitution", "0.1", Double(0, 1),
                    "e_n and e_t while settling (strong damping).");
  prm.declare_entry("Seed", "1", Integer(0), "Random seed of the packing.");
  prm.declare_entry("Pile file", "", Anything(),
                    "If set: read the built rubble pile from this file when it was built with "
                    "the same shape, sizes, density, seed and contact law, else build it and "
                    "write it there (settling is the most expensive part of a short run). "
                    "Relative paths are relative to the working directory.");
  prm.declare_entry("Threads", "0", Integer(0),
                    "OpenMP threads; 0: OMP_NUM_THREADS or all cores. Results are the same, bit "
                    "for bit, with 1 and 2 threads. On a machine shared with other jobs run with "
                    "OMP_WAIT_POLICY=passive (docs/dem.md).");
  prm.leave_subsection();
}

void DemParameters::parse_parameters(dealii::ParameterHandler &prm) {
  prm.enter_subsection("DEM");
  particle_count = static_cast<unsigned>(prm.get_integer("Particle count"));
  minimum_radius = prm.get_double("Minimum radius (m)");
  size_ratio = prm.get_double("Size ratio");
  size_index = prm.get_double("Size distribution index");
  contact.normal_restitution = prm.get_double("Normal restitution");
  contact.tangential_restitution = prm.get_double("Tangential restitution");
  contact.static_friction = prm.get_double("Static friction");
  contact.rolling_friction = prm.get_double("Rolling friction");
  contact.twisting_friction = prm.get_double("Twisting friction");
  contact.shape_parameter = prm.get_double("Shape parameter");
  contact.cohesion = prm.get_double("Interparticle cohesion (Pa)");
  max_overlap = prm.get_double("Maximum overlap (fraction of radius)");
  steps_per_contact = static_cast<unsigned>(prm.get_integer("Steps per contact"));
  gravity.method =
      prm.get("Gravity method") == "direct" ? GravityMethod::direct : GravityMethod::tree;
  gravity.opening_angle = prm.get_double("Opening angle");
  gravity.multipole_order = prm.get("Multipole order") == "monopole" ? 0 : 2;
  gravity.G = constants::G;
  gravity_refresh = static_cast<unsigned>(prm.get_integer("Gravity refresh interval (steps)"));
  start_distance = prm.get_double("Start distance (primary radii)");
  end_distance = prm.get_double("End distance (primary radii)");
  switch_distance = prm.get_double("Switch distance (primary radii)");
  step_above = prm.get_double("Step above switch (km)") * 1e3;
  step_below = prm.get_double("Step below switch (km)") * 1e3;
  hold_orbits = static_cast<unsigned>(prm.get_integer("Orbits to hold"));
  inertia_change = prm.get_double("Moment of inertia change");
  stop_lost_fraction = prm.get_double("Lost mass fraction at disruption");
  linking_factor = prm.get_double("Clump linking factor");
  collision_radius = prm.get_double("Debris collision radius (body radii)");
  max_orbits = static_cast<unsigned>(prm.get_integer("Maximum orbits"));
  wall_limit = prm.get_double("Wall-clock limit (h)") * 3600.0;
  checkpoint_interval = prm.get_double("Checkpoint interval (min)") * 60.0;
  settling_friction = prm.get_double("Settling friction");
  settling_restitution = prm.get_double("Settling restitution");
  seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
  threads = static_cast<unsigned>(prm.get_integer("Threads"));
  stop_at_first_loss = prm.get_bool("Stop at first loss");
  pile_file = prm.get("Pile file");
  prm.leave_subsection();

  if (!(contact.normal_restitution > 0))
    throw InputError("DEM/Normal restitution must lie in (0, 1]");
  if (!(contact.tangential_restitution > 0))
    throw InputError("DEM/Tangential restitution must lie in (0, 1]");
  if (!(contact.shape_parameter > 0))
    throw InputError("DEM/Shape parameter must lie in (0, 1]");
  if (!(max_overlap > 0))
    throw InputError("DEM/Maximum overlap (fraction of radius) must be > 0");
  if (!(settling_restitution > 0))
    throw InputError("DEM/Settling restitution must lie in (0, 1]");
  if (!(gravity.opening_angle > 0))
    throw InputError("DEM/Opening angle must be > 0");
  if (!(end_distance < start_distance))
    throw InputError("DEM/End distance (primary radii) must be smaller than DEM/Start distance "
                     "(primary radii)");
  if (!(step_above > 0))
    throw InputError("DEM/Step above switch (km) must be > 0");
  if (!(step_below > 0))
    throw InputError("DEM/Step below switch (km) must be > 0");
}

RubblePileSettings DemParameters::pile_settings(double bulk_density) const {
  RubblePileSettings s;
  s.particle_count = particle_count;
  s.minimum_radius = minimum_radius;
  s.size_ratio = size_ratio;
  s.size_index = size_index;
  s.bulk_density = bulk_density;
  s.seed = seed;
  s.material = contact;
  s.max_overlap = max_overlap;
  s.steps_per_contact = steps_per_contact;
  s.gravity = gravity;
  s.settling_friction = settling_friction;
  s.settling_restitution = settling_restitution;
  return s;
}

ProtocolSettings DemParameters::protocol_settings(double GM, double primary_radius) const {
  ProtocolSettings p;
  p.GM = GM;
  p.primary_radius = primary_radius;
  p.start_distance = start_distance * primary_radius;
  p.end_distance = end_distance * primary_radius;
  p.switch_distance = switch_distance * primary_radius;
  p.step_above = step_above;
  p.step_below = step_below;
  p.hold_orbits = hold_orbits;
  p.inertia_change = inertia_change;
  p.stop_lost_fraction = stop_lost_fraction;
  p.linking_factor = linking_factor;
  p.max_orbits = max_orbits;
  if (wall_limit > 0)
    p.wall_limit = wall_limit;
  if (checkpoint_interval > 0)
    p.checkpoint_interval = checkpoint_interval;
  p.stop_at_first_loss = stop_at_first_loss;
  p.G = gravity.G;
  return p;
}

} // namespace roche::dem
