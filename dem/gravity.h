#pragma once
// Self-gravity among the particles. Two spheres that do not overlap attract exactly like point
// masses, so the pair law is Newtonian beyond s = r_i + r_j and softened inside it (the field
// inside a uniform sphere of radius s: G m r / s^3), which removes the singularity of
// overlapping particles without changing any non-overlapping pair: "softened at the particle
// radius". Direct summation is the reference; the Barnes-Hut octree (dem/gravity_tree.h) is
// the fast method.
#include "dem/particles.h"

#include <cmath>
#include <string>
#include <vector>

namespace roche::dem {

enum class GravityMethod { tree, direct, none };

struct GravitySettings {
  GravityMethod method = GravityMethod::tree;
  double opening_angle = 0.5; ///< Barnes-Hut theta: a cell of size b is accepted at distance
                              ///< r when b < theta r
  int multipole_order = 2;    ///< 0: monopole, 2: monopole + quadrupole
  /// Tree walk: one walk per group of at most this many particles (a tree node), with the
  /// opening criterion applied to the group's nearest point (conservative: every member sees
  /// cells at least as far as the per-particle walk would require); 0: one walk per particle.
  unsigned group_size = 32;
  double G = 6.67430e-11; ///< CODATA 2018, as base/constants.h
};

/// Softened pair acceleration factor: a_i = G m_j f(r, s) (x_j - x_i).
inline double softened_factor(double r2, double s) {
  const double s2 = s * s;
  if (r2 >= s2) {
    const double r = std::sqrt(r2);
    return 1.0 / (r2 * r);
  }
  return 1.0 / (s2 * s);
}

/// Softened pair potential per unit G m_i m_j: -1/r beyond s, -(3 s^2 - r^2)/(2 s^3) inside.
inline double softened_potential(double r2, double s) {
  if (r2 >= s * s)
    return -1.0 / std::sqrt(r2);
  return -(3 * s * s - r2) / (2 * s * s * s);
}

/// Accelerations of all alive particles by direct O(N^2) summation (dead particles get 0).
void gravity_direct(const Particles &p, double G, std::vector<Vec3> &acc);

/// Gravitational potential energy of the alive particles [J] (direct, softened).
double gravitational_energy(const Particles &p, double G);

/// Accelerations by the method of `settings` (none: zero).
void self_gravity(const GravitySettings &settings, const Particles &p, std::vector<Vec3> &acc);

std::string to_string(GravityMethod m);

} // namespace roche::dem
