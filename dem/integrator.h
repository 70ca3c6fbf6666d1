#pragma once
// Time integration: second-order kick-drift-kick leapfrog,
//   K(dt/2) C(dt/2)  D(dt)  C(dt/2) K(dt/2),
// where K kicks velocities and spins with the forces, C rotates them exactly by the Coriolis
// (velocity, angle -2 n t) and frame (spin, angle -n t) terms of the rotating frame, and D
// drifts positions. The composition is time-symmetric, so energy (Jacobi constant) errors stay
// bounded and linear/angular momentum are conserved to round-off when no frame terms act.
// Contact springs advance with the half-step velocities (exact displacement increments); the
// dashpots use velocities predicted at the end of the step, v(n+1/2) + dt/2 a(n), which keeps
// the restitution of strongly damped contacts within 1 % at 30 steps per contact. Self-gravity may
// be refreshed every k steps; between refreshes the stored field (in the co-rotating frame, where
// the body is at rest) is reused.
#include "dem/contact_list.h"
#include "dem/gravity.h"
#include "dem/gravity_tree.h"
#include "dem/orbit_frame.h"
#include "dem/step_profile.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace roche::dem {

struct IntegratorSettings {
  double time_step = 0;         ///< dt [s]
  unsigned gravity_refresh = 1; ///< steps between self-gravity evaluations
  GravitySettings gravity;
  double skin = 0; ///< Verlet-list skin [m]; 0: 0.2 x smallest radius
  /// Particles farther than this from the origin take no part in contacts (debris spread along
  /// the orbit: mutual collisions there are rare in these runs, and skipping them keeps the
  /// neighbour list from being rebuilt every step) [m].
  double collision_radius = std::numeric_limits<double>::infinity();
  double drag_rate = 0; ///< global damping of velocities and spins [s^-1] (settling only)
};

class DemSystem {
public:
  DemSystem(Particles particles, ContactParameters contact, IntegratorSettings settings,
            OrbitFrame frame = {});

  /// Advance one step.
  void step();
  void advance(std::size_t n_steps);
  /// Re-evaluate forces now, after positions/velocities, masses or the frame were changed by
  /// hand. history = false also forgets the contact springs.
  void refresh(bool keep_history = true);

  Particles &particles() { return p_; }
  const Particles &particles() const { return p_; }
  const ContactParameters &contact() const { return contact_; }
  ContactParameters &contact() { return contact_; }
  const IntegratorSettings &settings() const { return settings_; }
  IntegratorSettings &settings() { return settings_; }
  const OrbitFrame &frame() const { return frame_; }
  void set_frame(const OrbitFrame &f) { frame_ = f; }
  const ContactList &contacts() const { return contacts_; }
  /// Self-gravity last computed at each particle [m s^-2].
  const std::vector<Vec3> &self_gravity() const { return gravity_; }
  /// Total acceleration (contact + gravity + frame, without Coriolis) [m s^-2].
  const std::vector<Vec3> &acceleration() const { return acc_; }

  double time() const { return time_; }
  std::uint64_t n_steps() const { return steps_; }
  std::size_t n_removed() const { return removed_; }
  /// Wall-clock time per phase since construction or the last reset_profile().
  const StepProfile &profile() const { return profile_; }
  void reset_profile() { profile_ = StepProfile{}; }
  double removed_mass() const { return removed_mass_; }

  /// Everything that carries over from one step to the next (a checkpoint, dem/checkpoint.h):
  /// with the same contact parameters and settings, a system restore()d from it continues bit
  /// for bit as this one would. Scratch arrays (pair forces, predicted velocities, 1/m) are
  /// recomputed from it.
  struct State {
    Particles particles;
    ContactList::State contacts;
    OrbitFrame frame;
    double time_step = 0; ///< set per orbit by the protocol [s]
    double skin = 0;      ///< as chosen at construction [m]
    std::vector<Vec3> gravity, acc, alpha;
    double time = 0;
    std::uint64_t steps = 0;
    std::uint64_t since_gravity = 0;
    std::size_t removed = 0;
    double removed_mass = 0;
    StepProfile profile;
  };
  State state() const;
  /// Throws InputError if the arrays do not match the particle count.
  void restore(State s);

  /// Translational + rotational kinetic energy in the frame [J].
  double kinetic_energy() const;
  /// Elastic energy stored in all contacts [J].
  double elastic_energy() const;
  /// Total linear momentum and angular momentum about the origin (orbital + spin), frame [SI].
  Vec3 momentum() const;
  Vec3 angular_momentum() const;

private:
  /// Forces and accelerations at the current positions; kick > 0 then applies the closing
  /// C(kick) K(kick) of the step in the same pass over the particles. prepared: step() has
  /// already set the collision flags and the dashpot velocities and found whether the
  /// neighbour list must be rebuilt (`rebuild`).
  void compute_accelerations(bool force_gravity, double kick = 0, bool prepared = false,
                             bool rebuild = false);
  void evaluate_gravity();
  void update_inverse_masses();

  Particles p_;
  ContactParameters contact_;
  IntegratorSettings settings_;
  OrbitFrame frame_;
  ContactList contacts_;
  GravityTree tree_; // kept between evaluations to reuse its storage
  StepProfile profile_;
  std::vector<Vec3> gravity_, acc_, alpha_, force_, torque_, vpred_, wpred_;
  std::vector<double> inv_mass_, inv_inertia_; // multiplications instead of divisions per step
  std::vector<std::uint8_t> collisional_, entered_;
  double time_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t since_gravity_ = 0;
  std::size_t removed_ = 0;
  double removed_mass_ = 0;
};

} // namespace roche::dem
