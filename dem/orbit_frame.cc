#include "dem/orbit_frame.h"

#include <cmath>

namespace roche::dem {

OrbitFrame OrbitFrame::circular(double GM, double primary_radius, double body_GM, double d) {
  OrbitFrame f;
  f.has_primary = true;
  f.GM = GM;
  f.primary_radius = primary_radius;
  f.distance = d;
  f.omega = std::sqrt((GM + body_GM) / (d * d * d));
  return f;
}

double OrbitFrame::period() const {
  return 2.0 * 3.14159265358979323846 / omega;
}

Vec3 OrbitFrame::acceleration(const Vec3 &x) const {
  Vec3 a(omega * omega * x[0], omega * omega * x[1], 0.0);
  if (has_primary)
    a += loads::point_mass_tide(x, primary(), GM, primary() / (distance * distance * distance));
  return a;
}

double OrbitFrame::potential(const Vec3 &x) const {
  double phi = -0.5 * omega * omega * (x[0] * x[0] + x[1] * x[1]);
  if (has_primary)
    phi += -GM / (primary() - x).norm() + GM * x[0] / (distance * distance);
  return phi;
}

void OrbitFrame::to_primary_centred(const Vec3 &x, const Vec3 &v, Vec3 &r, Vec3 &u) const {
  r = x - primary();
  u = v + Vec3(0, 0, omega).cross(r);
}

} // namespace roche::dem
