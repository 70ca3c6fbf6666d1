#pragma once
// The paper's orbit protocol (Agrusa & Michel 2026, Sect. 3.1): a circular synchronous orbit
// from d0; integrate one orbital period, then shrink the orbit by one step (one body diameter,
// one radius below the switch distance), reset the spin of the body to the new mean motion and
// go on. After each orbit the largest clump (dem/diagnostics.h) is compared with the previous
// orbit's: if its particle count changed or a principal moment of inertia changed by more than
// 1 %, the orbit is held until ten consecutive quiet orbits have passed. The run stops when
// half the mass is lost (disruption) or below the end distance.
//
// A shrink moves the body (largest clump) onto the new circular orbit with its centre of mass
// at the new frame origin and its spin set to n (its rigid rotation relative to the frame is
// removed; internal motions are kept). Debris near the body (within its extent plus one step
// plus two particle diameters) moves with it, keeping its position and velocity relative to
// the body; farther debris keeps its state relative to the primary (already in circumplanetary
// orbit).
//
// The loop's state lives in a ProtocolState (dem/protocol_state.h), so a run can be stopped
// between two orbits, saved with the system and continued bit for bit (dem/checkpoint.h).
#include "dem/diagnostics.h"
#include "dem/integrator.h"
#include "dem/protocol_state.h"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace roche::dem {

struct ProtocolSettings {
  double GM = 4.282837e13;          ///< primary [m^3 s^-2]
  double primary_radius = 3389.5e3; ///< [m]
  double start_distance = 0;        ///< d0 [m]
  double end_distance = 0;          ///< [m]
  double switch_distance = 0;       ///< below it the step is step_below [m]
  double step_above = 24.6e3;       ///< [m]
  double step_below = 12.3e3;       ///< [m]
  unsigned hold_orbits = 10;
  double inertia_change = 0.01; ///< relative change of a principal moment that holds
  double stop_lost_fraction = 0.5;
  double linking_factor = 1.5; ///< friends-of-friends, see dem/diagnostics.h
  double max_time_step = 0;    ///< [s]; each orbit uses period / ceil(period / this)
  unsigned max_orbits = 100000;
  /// Until the first loss, the largest clump is also checked this many times per orbit, so the
  /// first particles to leave (and where they came from) are caught as they detach.
  unsigned loss_checks_per_orbit = 20;
  bool stop_at_first_loss = false;
  /// Stop after this much wall-clock time of one run() call (a segment of a resumed run) [s].
  double wall_limit = std::numeric_limits<double>::infinity();
  /// Call on_checkpoint at the end of the first orbit after this much wall-clock time since
  /// the last call (or the start of the segment) [s]; 0: after every orbit.
  double checkpoint_interval = std::numeric_limits<double>::infinity();
  double G = 6.67430e-11;
};

/// Net acceleration of each particle without contacts (self-gravity + tide + rotation) relative
/// to the centre of mass of the frame [m s^-2].
std::vector<Vec3> net_accelerations(const DemSystem &system);

class OrbitProtocol {
public:
  OrbitProtocol(DemSystem &system, const ProtocolSettings &settings);

  /// Called after every orbit.
  std::function<void(const OrbitRecord &)> on_orbit;
  /// Called at the first loss ("first_loss") and at disruption ("disruption").
  std::function<void(const std::string &, const DemSystem &, const Clump &)> on_snapshot;

  /// Called between two orbits when a checkpoint is due (settings.checkpoint_interval) and
  /// when the run stops at the wall-clock or orbit limit: the system and state() then hold
  /// everything needed to continue (dem/checkpoint.h).
  std::function<void()> on_checkpoint;

  /// Run the protocol from the start, or on from a restore()d state, until it stops.
  ProtocolResult run();

  /// Where the protocol stands (between two orbits when on_checkpoint is called).
  const ProtocolState &state() const { return st_; }
  /// Continue from `state` at the next run(); the system must hold the particles, contacts and
  /// fields saved with it (DemSystem::restore()).
  void restore(ProtocolState state);

private:
  void start();
  void place_on_orbit(double d, const Clump &clump, bool first);
  /// Note the first lost particles: members of `before` that are not members of `after`, at
  /// their positions `x_start` (relative to the body at the start of the orbit).
  void record_first_loss(const std::vector<Vec3> &x_start, const std::vector<std::uint8_t> &before,
                         const std::vector<std::uint8_t> &after);

  DemSystem &sys_;
  ProtocolSettings s_;
  ProtocolState st_;
};

} // namespace roche::dem
