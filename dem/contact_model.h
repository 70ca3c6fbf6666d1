#pragma once
// Soft-sphere contact law between two spheres (the SSDEM model of Schwartz et al. 2012 and
// Zhang et al. 2017 as described by Agrusa & Michel 2026, Sect. 3.1; own implementation):
//  * normal: linear spring k_n plus a linear dashpot whose coefficient follows from the normal
//    restitution coefficient (the dashpot is not clipped, so the contact ends at zero overlap
//    exactly as the closed-form restitution assumes);
//  * tangential: spring k_t (stored displacement, kept in the tangent plane) plus a dashpot from
//    the tangential restitution, capped by Coulomb static friction mu_s N;
//  * rolling and twisting: angular springs on the relative rotation of the pair, with dashpots,
//    capped at mu_r N beta r_eff and mu_t N beta r_eff (contact-patch radius beta r_eff);
//  * cohesion c (2 beta r_eff)^2 while the spheres touch (dem/cohesion.h).
// N is the elastic normal force k_n delta. The forces act at one common contact point, so the
// pair's linear and angular momentum are conserved exactly.
#include "dem/particles.h"

namespace roche::dem {

struct ContactParameters {
  double normal_stiffness = 0;                   ///< k_n [N m^-1]
  double tangential_stiffness_ratio = 2.0 / 7.0; ///< k_t / k_n (same period as the normal mode)
  double normal_restitution = 0.55;              ///< e_n in (0, 1]
  double tangential_restitution = 0.55;          ///< e_t in (0, 1]
  double static_friction = 1.0;                  ///< mu_s
  double rolling_friction = 1.05;                ///< mu_r
  double twisting_friction = 1.3;                ///< mu_t
  double shape_parameter = 0.5;                  ///< beta
  double cohesion = 0;                           ///< interparticle cohesion c [Pa]

  double tangential_stiffness() const { return tangential_stiffness_ratio * normal_stiffness; }
  /// Damping ratios from the restitution coefficients, cached by prepare() (the force loop
  /// would otherwise take two logarithms per contact and step).
  double normal_damping = -1, tangential_damping = -1;
  void prepare();
  /// Throws InputError naming the offending coefficient (the stiffness too if asked).
  void validate(bool check_stiffness = true) const;
};

/// Damping ratio zeta of a linear spring-dashpot whose restitution coefficient is e:
/// zeta = -ln e / sqrt(pi^2 + ln^2 e) (zero for e = 1).
double damping_ratio(double restitution);

/// Duration [s] of a head-on contact of a linear spring-dashpot pair with reduced mass mu [kg]:
/// pi / sqrt(k/mu (1 - zeta^2)).
double contact_duration(double stiffness, double reduced_mass, double restitution);

/// History of one contact: what the springs remember.
struct ContactState {
  Vec3 tangential = Vec3::Zero(); ///< tangential spring displacement [m]
  Vec3 rolling = Vec3::Zero();    ///< rolling spring angle (tangent-plane vector) [rad]
  double twisting = 0;            ///< twisting spring angle about the normal [rad]
  void reset() {
    tangential.setZero();
    rolling.setZero();
    twisting = 0;
  }
};

/// What one contact does to its two spheres i and j (forces on j are -force_i).
struct PairForce {
  Vec3 force_i = Vec3::Zero();
  Vec3 torque_i = Vec3::Zero();
  Vec3 torque_j = Vec3::Zero();
  double overlap = 0; ///< r_i + r_j - |x_j - x_i| [m]; negative when apart
  bool touching = false;
};

/// The kinematic state of the two spheres of a pair. The springs advance with v, w (the
/// half-step velocities of the leapfrog: exact increments of the relative displacement); the
/// dashpots use vd, wd (the velocities predicted at the force evaluation time).
struct PairKinematics {
  Vec3 xi, xj, vi, vj, wi, wj;
  double ri, rj, mi, mj, Ii, Ij;
  Vec3 vdi, vdj, wdi, wdj;
};

/// Kinematics whose dashpot velocities equal the spring velocities.
inline PairKinematics make_kinematics(const Vec3 &xi, const Vec3 &xj, const Vec3 &vi,
                                      const Vec3 &vj, const Vec3 &wi, const Vec3 &wj, double ri,
                                      double rj, double mi, double mj, double Ii, double Ij) {
  return PairKinematics{xi, xj, vi, vj, wi, wj, ri, rj, mi, mj, Ii, Ij, vi, vj, wi, wj};
}

/// The coefficients of the contact law that depend only on the two spheres and the parameters
/// (reduced masses, dashpot coefficients, contact-patch radius, angular stiffnesses, cohesive
/// force). The neighbour list computes them once per pair and build instead of every step (four
/// square roots and three divisions per contact and step); the values are bit-for-bit those the
/// law would compute itself, so results do not change.
struct PairCoefficients {
  double cn = 0;    ///< normal dashpot [N s m^-1]
  double kt = 0;    ///< tangential stiffness [N m^-1]
  double ct = 0;    ///< tangential dashpot [N s m^-1]
  double patch = 0; ///< contact-patch radius beta r_eff [m]
  double kr = 0;    ///< rolling stiffness [N m rad^-1]
  double kq = 0;    ///< twisting stiffness [N m rad^-1]
  double cr = 0;    ///< rolling dashpot [N m s rad^-1]
  double cq = 0;    ///< twisting dashpot [N m s rad^-1]
  double fc = 0;    ///< cohesive force [N]
};

/// `p` must have been prepare()d (damping ratios cached).
PairCoefficients pair_coefficients(const ContactParameters &p, double ri, double rj, double mi,
                                   double mj, double Ii, double Ij);

/// Evaluate the contact law for one pair over a time step dt [s], updating the spring history
/// `state` (reset when the spheres are apart). dt = 0 evaluates without advancing the springs.
PairForce contact_force(const ContactParameters &p, const PairKinematics &k, ContactState &state,
                        double dt);

/// The same with the pair's coefficients given: the body of the law, inline for the neighbour
/// list's hot loop. `Kinematics` has the members of PairKinematics (values or references: the
/// hot loop passes references, so nothing is copied).
template <class Kinematics>
PairForce contact_force_kernel(const ContactParameters &p, const PairCoefficients &c,
                               const Kinematics &k, ContactState &state, double dt);

/// Elastic energy stored in one contact [J] (normal, tangential, rolling and twisting springs).
double contact_elastic_energy(const ContactParameters &p, const PairKinematics &k,
                              const ContactState &state);

} // namespace roche::dem

#include "dem/contact_model_inline.h"
