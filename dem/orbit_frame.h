#pragma once
// The simulation frame. Its origin is the body's centre of mass on a circular orbit of radius d
// about the primary; its axes rotate with the mean motion n about z, x toward the primary (the
// co-orbiting frame of the paper's snapshots). The primary is a point mass fixed at P = (d,0,0).
// Per unit mass, exactly (no expansion of the tide; the tide is loads::point_mass_tide()):
//   a = GM1 [(P - x)/|P - x|^3 - P/|P|^3]  +  n^2 (x, y, 0)  -  2 n z^ x v,
// the primary's pull minus that on the origin, centrifugal and Coriolis terms. With
// n^2 = G (M1 + M2) / d^3 the frame rotates about the barycentre, so the origin is the centre of
// mass of a body on an exact two-body circular orbit (docs/theory.md §2.1). The primary is not
// perturbed by particles that leave the body (mass ratio ~1.7e-8 for Phobos). Particle spins
// are relative to the frame and obey dw/dt = torque / I - n z^ x w.
// Without a primary (has_primary = false) and n = 0 the frame is inertial (tests, settling).
#include "dem/particles.h"
#include "loads/point_mass_tide.h"

#include <cmath>

namespace roche::dem {

struct OrbitFrame {
  bool has_primary = false;
  double GM = 0;             ///< primary G M1 [m^3 s^-2]
  double primary_radius = 0; ///< [m]; particles entering it are removed
  double distance = 0;       ///< d [m]
  double omega = 0;          ///< frame rotation rate n about z [rad s^-1]

  /// Circular synchronous orbit at distance d: n^2 = (GM1 + G M2) / d^3.
  static OrbitFrame circular(double GM, double primary_radius, double body_GM, double d);

  Vec3 primary() const { return Vec3(distance, 0, 0); }
  double period() const; ///< 2 pi / n [s]
  /// Tide + centrifugal acceleration at x [m s^-2] (Coriolis is applied by the integrator).
  Vec3 acceleration(const Vec3 &x) const;
  /// Potential of acceleration() [m^2 s^-2] (the Jacobi effective potential, tide part only
  /// relative to the origin).
  double potential(const Vec3 &x) const;
  bool inside_primary(const Vec3 &x) const {
    return has_primary && (x - primary()).squaredNorm() < primary_radius * primary_radius;
  }
  /// Position and velocity relative to the primary in inertial axes momentarily aligned with
  /// the frame's: r = x - P, u = v + n z^ x (x - P).
  void to_primary_centred(const Vec3 &x, const Vec3 &v, Vec3 &r, Vec3 &u) const;
};

/// OrbitFrame::acceleration() for many points, inline: what does not depend on the point (n^2,
/// the primary's pull on the origin) is computed once. Bit-for-bit the same values.
class FrameField {
public:
  explicit FrameField(const OrbitFrame &f)
      : w2_(f.omega * f.omega)
      , GM_(f.GM)
      , has_primary_(f.has_primary)
      , P_(f.primary())
      , origin_pull_(f.has_primary ? Vec3(f.primary() / (f.distance * f.distance * f.distance))
                                   : Vec3::Zero()) {}
  Vec3 operator()(const Vec3 &x) const {
    Vec3 a(w2_ * x[0], w2_ * x[1], 0.0);
    if (has_primary_)
      a += loads::point_mass_tide(x, P_, GM_, origin_pull_);
    return a;
  }

private:
  double w2_, GM_;
  bool has_primary_;
  Vec3 P_, origin_pull_;
};

} // namespace roche::dem
