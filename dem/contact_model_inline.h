#pragma once
// The body of the contact law (dem/contact_model.h), inline so the neighbour list's loop over
// pairs can be optimised as one piece. Included by contact_model.h only.
#include "dem/contact_model.h"

#include <cmath>

namespace roche::dem {

namespace contact_detail {
/// Keep a stored spring vector in the current tangent plane (normal n) without changing its
/// length: the contact has rotated, the spring rotates with it.
inline void rotate_into_plane(Vec3 &s, const Vec3 &n) {
  const double len2 = s.squaredNorm();
  if (len2 == 0)
    return;
  s -= s.dot(n) * n;
  const double l2 = s.squaredNorm();
  if (l2 > 0)
    s *= std::sqrt(len2 / l2);
}

/// Cap a trial force/torque `trial` of a spring-dashpot at `limit`; on slip the spring is set
/// to hold exactly the capped value (spring = -capped / stiffness).
inline void coulomb_cap(Vec3 &trial, Vec3 &spring, double stiffness, double limit) {
  const double t = trial.norm();
  if (t > limit) {
    trial *= (t > 0 ? limit / t : 0.0);
    spring = -trial / stiffness;
  }
}
} // namespace contact_detail

template <class Kinematics>
PairForce contact_force_kernel(const ContactParameters &p, const PairCoefficients &c,
                               const Kinematics &k, ContactState &state, double dt) {
  using contact_detail::coulomb_cap;
  using contact_detail::rotate_into_plane;
  PairForce out;
  const Vec3 d = k.xj - k.xi;
  const double dist = d.norm();
  out.overlap = k.ri + k.rj - dist;
  if (out.overlap < 0 || dist == 0) {
    state.reset();
    return out;
  }
  out.touching = true;
  const Vec3 n = d / dist; // from i to j
  const double delta = out.overlap;

  // Lever arms to the common contact point, half-way through the overlap.
  const Vec3 li = (k.ri - 0.5 * delta) * n;
  const Vec3 lj = -(k.rj - 0.5 * delta) * n;
  // Velocity of i's contact point relative to j's: for the springs (u) and dashpots (ud).
  const Vec3 u = (k.vi + k.wi.cross(li)) - (k.vj + k.wj.cross(lj));
  const Vec3 ut = u - u.dot(n) * n;
  const Vec3 ud = (k.vdi + k.wdi.cross(li)) - (k.vdj + k.wdj.cross(lj));
  const double un = ud.dot(n); // > 0 approaching
  const Vec3 udt = ud - un * n;

  // Normal: spring + dashpot, plus cohesion pulling i toward j.
  const double elastic_normal = p.normal_stiffness * delta;
  Vec3 force = (-(elastic_normal + c.cn * un) + c.fc) * n;

  // Tangential spring-dashpot-slider.
  rotate_into_plane(state.tangential, n);
  state.tangential += ut * dt;
  Vec3 ft = -c.kt * state.tangential - c.ct * udt;
  coulomb_cap(ft, state.tangential, c.kt, p.static_friction * elastic_normal);
  force += ft;

  out.force_i = force;
  out.torque_i = li.cross(ft);
  out.torque_j = lj.cross(-ft);

  // Rolling and twisting: angular springs on the relative rotation, patch radius beta r_eff.
  const Vec3 wrel = k.wi - k.wj;
  const double wn = wrel.dot(n);
  const Vec3 wroll = wrel - wn * n;
  const Vec3 wdrel = k.wdi - k.wdj;
  const double wdn = wdrel.dot(n);
  const Vec3 wdroll = wdrel - wdn * n;

  if (p.rolling_friction > 0) {
    rotate_into_plane(state.rolling, n);
    state.rolling += wroll * dt;
    Vec3 mr = -c.kr * state.rolling - c.cr * wdroll;
    coulomb_cap(mr, state.rolling, c.kr, p.rolling_friction * elastic_normal * c.patch);
    out.torque_i += mr;
    out.torque_j -= mr;
  }
  if (p.twisting_friction > 0) {
    state.twisting += wn * dt;
    double mq = -c.kq * state.twisting - c.cq * wdn;
    const double limit = p.twisting_friction * elastic_normal * c.patch;
    if (std::abs(mq) > limit) {
      mq = std::copysign(limit, mq);
      state.twisting = -mq / c.kq;
    }
    out.torque_i += mq * n;
    out.torque_j -= mq * n;
  }
  return out;
}

} // namespace roche::dem
