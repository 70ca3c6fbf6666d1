#pragma once
// What the orbit protocol (dem/orbit_protocol.h) has found so far and where its loop stands:
// one record per orbit, the first-loss and disruption results, and the comparison state
// carried from one orbit to the next. Kept apart from the loop so that a run can be stopped at
// the end of an orbit, written to disk with the particles (dem/checkpoint.h) and continued in
// another process exactly where it stopped.
#include "dem/particles.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace roche::dem {

/// Why the orbit protocol stopped. A run stopped at a limit (wall clock, number of orbits) is
/// not finished and continues with --resume; the others are final.
enum class StopReason {
  none,             ///< still running (or not started)
  wall_clock_limit, ///< DEM/Wall-clock limit (h)
  maximum_orbits,   ///< DEM/Maximum orbits
  end_distance,     ///< the next orbit would be inside DEM/End distance
  half_mass_lost,   ///< disruption
  first_loss,       ///< DEM/Stop at first loss
};

/// The words dem-summary.json and the checkpoint carry ("" for none).
inline std::string to_string(StopReason reason) {
  switch (reason) {
  case StopReason::wall_clock_limit:
    return "wall-clock limit";
  case StopReason::maximum_orbits:
    return "maximum number of orbits";
  case StopReason::end_distance:
    return "end distance reached";
  case StopReason::half_mass_lost:
    return "half the mass lost";
  case StopReason::first_loss:
    return "first loss";
  case StopReason::none:
    break;
  }
  return "";
}

/// The reason whose to_string() is `text`; false when no reason has that text.
inline bool stop_reason_from_string(const std::string &text, StopReason &reason) {
  for (const StopReason r :
       {StopReason::none, StopReason::wall_clock_limit, StopReason::maximum_orbits,
        StopReason::end_distance, StopReason::half_mass_lost, StopReason::first_loss})
    if (to_string(r) == text) {
      reason = r;
      return true;
    }
  return false;
}

/// A stop at a limit: the run is not finished and can continue from its checkpoint.
inline bool stopped_at_limit(StopReason reason) {
  return reason == StopReason::wall_clock_limit || reason == StopReason::maximum_orbits;
}

struct OrbitRecord {
  unsigned orbit = 0;
  double time = 0;       ///< at the end of the orbit [s]
  double distance = 0;   ///< [m]
  double period = 0;     ///< [s]
  unsigned steps = 0;    ///< in this orbit
  double bound_mass = 0; ///< largest clump [kg]
  double lost_mass = 0;  ///< initial mass - bound mass [kg]
  unsigned n_bound = 0;
  unsigned n_removed = 0;         ///< entered the primary (cumulative)
  double mean_contact_number = 0; ///< within the largest clump
  Vec3 moments = Vec3::Zero();    ///< principal moments of the clump, ascending [kg m^2]
  double max_moment_change = 0;   ///< relative, vs the previous orbit
  bool event = false;             ///< particles lost/gained or moments changed
  unsigned quiet = 0;             ///< consecutive quiet orbits so far
  bool shrink = false;            ///< the orbit is shrunk after this orbit
  double wall = 0; ///< protocol wall-clock time since the start of the run [s] (all segments)
};

struct ProtocolResult {
  std::vector<OrbitRecord> records;
  double initial_mass = 0;
  unsigned initial_particles = 0;
  double initial_contact_number = 0;
  double d_first_loss = std::numeric_limits<double>::quiet_NaN(); ///< [m]
  double t_first_loss = std::numeric_limits<double>::quiet_NaN(); ///< [s]
  double d_half_mass = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  double t_half_mass = std::numeric_limits<double>::quiet_NaN();  ///< [s]
  /// Angle between the x axis (either direction) and the position, at the start of the orbit
  /// in which they were lost, of the first particles lost (those missing from the largest
  /// clump at the first check that finds any missing) [deg].
  std::vector<double> first_loss_angles;
  /// The same particles' positions (start of that orbit, relative to the body) [m].
  std::vector<Vec3> first_loss_positions;
  /// Angle from the x axis of the mass-weighted centre of the first lost particles on each side
  /// (x > 0: sub-primary, x < 0: anti-primary; NaN if none on that side) [deg].
  double first_loss_region_angle[2] = {std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::quiet_NaN()};
  StopReason stop_reason = StopReason::none; ///< none while the run can go on
  double wall = 0;                           ///< protocol wall-clock time, all segments [s]
};

/// The protocol between two orbits. The orbit change decided at the end of an orbit (`shrink`)
/// is carried out when the next orbit begins, so a run stopped here (wall-clock or orbit limit)
/// leaves the particles as the last orbit ended.
struct ProtocolState {
  bool started = false; ///< the body has been placed on its first orbit
  unsigned orbit = 0;   ///< orbits completed
  double distance = 0;  ///< of the last orbit (the start distance before the first) [m]
  bool shrink = false;  ///< shrink the orbit before the next one
  bool holding = false; ///< an event happened since the last shrink
  unsigned quiet = 0;   ///< consecutive quiet orbits
  // The largest clump at the end of the last orbit, for the comparison after the next one.
  Vec3 prev_moments = Vec3::Zero();
  unsigned prev_bound = 0;
  std::vector<std::uint8_t> prev_member;
  ProtocolResult result; ///< records so far; wall: protocol wall time up to this state [s]
};

} // namespace roche::dem
