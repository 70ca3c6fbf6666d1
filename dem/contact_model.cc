#include "dem/contact_model.h"

#include "base/errors.h"
#include "dem/cohesion.h"

#include <cmath>
#include <string>

namespace roche::dem {

namespace {
constexpr double pi = 3.14159265358979323846;
} // namespace

void ContactParameters::validate(bool check_stiffness) const {
  auto in_unit = [](double e) { return e > 0 && e <= 1; };
  if (check_stiffness && !(normal_stiffness > 0))
    throw InputError("DEM: normal stiffness must be > 0");
  if (!in_unit(normal_restitution))
    throw InputError("DEM/Normal restitution must lie in (0, 1]");
  if (!in_unit(tangential_restitution))
    throw InputError("DEM/Tangential restitution must lie in (0, 1]");
  if (!(static_friction >= 0))
    throw InputError("DEM/Static friction must be >= 0");
  if (!(rolling_friction >= 0))
    throw InputError("DEM/Rolling friction must be >= 0");
  if (!(twisting_friction >= 0))
    throw InputError("DEM/Twisting friction must be >= 0");
  if (!(shape_parameter > 0 && shape_parameter <= 1))
    throw InputError("DEM/Shape parameter must lie in (0, 1]");
  if (!(cohesion >= 0))
    throw InputError("DEM/Interparticle cohesion (Pa) must be >= 0");
}

void ContactParameters::prepare() {
  normal_damping = damping_ratio(normal_restitution);
  tangential_damping = damping_ratio(tangential_restitution);
}

double damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return -l / std::sqrt(pi * pi + l * l);
}

double contact_duration(double stiffness, double reduced_mass, double restitution) {
  const double z = damping_ratio(restitution);
  return pi / std::sqrt(stiffness / reduced_mass * (1 - z * z));
}

PairCoefficients pair_coefficients(const ContactParameters &p, double ri, double rj, double mi,
                                   double mj, double Ii, double Ij) {
  PairCoefficients c;
  const double mu = mi * mj / (mi + mj);
  const double kn = p.normal_stiffness;
  const double zn = p.normal_damping >= 0 ? p.normal_damping : damping_ratio(p.normal_restitution);
  const double zt =
      p.tangential_damping >= 0 ? p.tangential_damping : damping_ratio(p.tangential_restitution);
  c.cn = 2.0 * zn * std::sqrt(mu * kn);
  c.fc = cohesive_force(p.cohesion, p.shape_parameter, ri, rj);
  // Effective tangential mass of two solid spheres: 2 mu / 7.
  c.kt = p.tangential_stiffness();
  c.ct = 2.0 * zt * std::sqrt(c.kt * 2.0 * mu / 7.0);
  c.patch = p.shape_parameter * effective_radius(ri, rj);
  c.kr = c.kt * c.patch * c.patch;
  c.kq = 0.5 * c.kt * c.patch * c.patch;
  const double I_red = Ii * Ij / (Ii + Ij);
  c.cr = 2.0 * zt * std::sqrt(c.kr * I_red);
  c.cq = 2.0 * zt * std::sqrt(c.kq * I_red);
  return c;
}

PairForce contact_force(const ContactParameters &p, const PairKinematics &k, ContactState &state,
                        double dt) {
  const PairCoefficients c = pair_coefficients(p, k.ri, k.rj, k.mi, k.mj, k.Ii, k.Ij);
  return contact_force_kernel(p, c, k, state, dt);
}

double contact_elastic_energy(const ContactParameters &p, const PairKinematics &k,
                              const ContactState &state) {
  const double delta = k.ri + k.rj - (k.xj - k.xi).norm();
  if (delta < 0)
    return 0;
  const double kt = p.tangential_stiffness();
  const double patch = p.shape_parameter * effective_radius(k.ri, k.rj);
  const double kr = kt * patch * patch, kq = 0.5 * kt * patch * patch;
  return 0.5 * p.normal_stiffness * delta * delta + 0.5 * kt * state.tangential.squaredNorm() +
         0.5 * kr * state.rolling.squaredNorm() + 0.5 * kq * state.twisting * state.twisting;
}

} // namespace roche::dem
