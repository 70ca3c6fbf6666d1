#pragma once
// Self-equilibration of a discretised body-force load on a free body ("inertia relief",
// docs/theory.md#inertia-relief). With point weights w_i (mass per point, e.g. rho * JxW) and
// accelerations a_i:
//   F = sum w_i a_i,  T = sum w_i (x_i - c) x a_i   (c = sum w_i x_i / M, M = sum w_i).
// Removing the rigid-body acceleration field a_0 + alpha x (x - c), with a_0 = F / M and
// alpha = J^-1 T (J = sum w_i (|r_i|^2 1 - r_i r_i^T), the inertia tensor of the points about c),
// leaves a load with zero net force and zero net torque about any point. The removed part is
// what the body's free rigid motion would absorb.
#include "loads/body_force.h"

#include <vector>

namespace roche::loads {

struct Resultants {
  Vec3 force = Vec3::Zero();  ///< sum w a [N]
  Vec3 torque = Vec3::Zero(); ///< sum w (x - c) x a about the weighted centroid c [N m]
  Vec3 centre = Vec3::Zero(); ///< c [m]
  double mass = 0;            ///< sum w [kg]
  double total_load = 0;      ///< sum w |a| [N], the scale to which F is compared
  double total_moment = 0;    ///< sum w |x - c| |a| [N m], the scale to which T is compared
  double relative_force() const { return total_load > 0 ? force.norm() / total_load : 0; }
  double relative_torque() const { return total_moment > 0 ? torque.norm() / total_moment : 0; }
};

/// Net force and torque of the load (points [m], weights [kg], accelerations [m s^-2]).
/// Throws InputError on size mismatch or a non-positive total weight.
Resultants resultants(const std::vector<Vec3> &points, const std::vector<double> &weights,
                      const std::vector<Vec3> &accelerations);

struct EquilibrationReport {
  Resultants before;                                ///< of the input load
  Resultants after;                                 ///< of the equilibrated load (round-off)
  Vec3 removed_acceleration = Vec3::Zero();         ///< a_0 [m s^-2]
  Vec3 removed_angular_acceleration = Vec3::Zero(); ///< alpha [s^-2]
  /// sum w |a_0 + alpha x r| / sum w |a|: size of what was removed relative to the total load.
  double removed_fraction = 0;
};

/// Project the net force and torque out of `accelerations` in place and report what was removed.
EquilibrationReport equilibrate(const std::vector<Vec3> &points, const std::vector<double> &weights,
                                std::vector<Vec3> &accelerations);

} // namespace roche::loads
