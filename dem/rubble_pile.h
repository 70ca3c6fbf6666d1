#pragma once
// Rubble-pile construction (the paper's Sect. 3.1): power-law sizes, random loose packing in a
// sphere that encloses the shape, collapse and settling under self-gravity with strong damping
// (low restitution, low friction, global drag), carving to the shape (closed surface in the body
// frame, or ellipsoid), rotation onto the pile's own principal axes, particle density set so the
// bulk density matches, and a short re-settling of the carved body with the material's friction.
#include "dem/contact_model.h"
#include "dem/gravity.h"
#include "dem/time_step.h"
#include "mesh/triangle_surface.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace roche::dem {

/// The body's shape in the body frame (origin at its centre of mass).
struct PileShape {
  const mesh::TriangleSurface *surface = nullptr; ///< closed surface, or null for the ellipsoid
  std::array<double, 3> semiaxes{{0, 0, 0}};      ///< [m], used when surface is null
  double volume = 0;                              ///< [m^3]

  static PileShape ellipsoid(double a, double b, double c);
  static PileShape from_surface(const mesh::TriangleSurface &surface, double volume);
  bool contains(const Vec3 &x) const;
  double bounding_radius() const; ///< max distance of the surface from the origin [m]
};

struct RubblePileSettings {
  unsigned particle_count = 5500; ///< target count in the carved body (used if min radius = 0)
  double minimum_radius = 0;      ///< [m]; > 0 overrides particle_count
  double size_ratio = 3;
  double size_index = -3;
  double bulk_density = 1861; ///< [kg m^-3]
  std::uint64_t seed = 1;
  ContactParameters material; ///< friction, restitution, beta, cohesion (stiffness is derived)
  double max_overlap = 0.01;
  unsigned steps_per_contact = 30;
  GravitySettings gravity;
  unsigned gravity_refresh = 50;     ///< while settling
  double initial_packing = 0.30;     ///< of the random loose packing before collapse
  double settling_friction = 0.5;    ///< mu_s while the sphere settles (no rolling/twisting)
  double settling_restitution = 0.1; ///< e_n, e_t while settling
  double settling_time = 5;          ///< maximum settling time [free-fall times]
  double resettling_time = 2;        ///< after carving [free-fall times of the body]
  std::function<void(const std::string &)> log; ///< progress messages (may be empty)
};

struct RubblePile {
  Particles particles;                ///< body frame, at rest
  double minimum_radius = 0;          ///< [m]
  double particle_density = 0;        ///< [kg m^-3]
  double packing_fraction = 0;        ///< particle volume / shape volume
  double mean_contact_number = 0;     ///< over all particles of the carved body
  unsigned settling_particles = 0;    ///< particles of the settled sphere
  double sphere_packing_fraction = 0; ///< interior (r < 0.6 R) of the settled sphere
  double sphere_contact_number = 0;   ///< interior of the settled sphere
  ContactScales scales;               ///< stiffness and time step for the carved body
  double build_seconds = 0;
};

/// Build a rubble pile for `shape`. Deterministic for a given seed and thread count.
RubblePile build_rubble_pile(const PileShape &shape, const RubblePileSettings &settings);

/// Settle `particles` (frame at rest, no primary) for at most `duration` [s] with global drag
/// rate `drag` [s^-1], stopping early once the kinetic energy is below `ke_tol` times the
/// gravitational binding estimate. Returns the contact list's mean contact number at the end.
double settle(Particles &particles, const ContactParameters &contact, const GravitySettings &g,
              unsigned gravity_refresh, double dt, double duration, double drag, double ke_tol,
              const std::function<void(const std::string &)> &log);

} // namespace roche::dem
