#include "dem/integrator.h"

#include "base/errors.h"

#include <cmath>
#include <string>

namespace roche::dem {

namespace {
/// Rotate v about z by the angle whose cosine and sine are c, s.
inline void rotate_z(Vec3 &v, double c, double s) {
  const double x = c * v[0] - s * v[1];
  const double y = s * v[0] + c * v[1];
  v[0] = x;
  v[1] = y;
}

/// What a half kick of length h does besides adding h a: the exact Coriolis rotation of the
/// velocities (angle -2 n h) and of the spins (-n h), and the settling drag.
struct HalfKick {
  double h, cv, sv, cw, sw, damp;
  bool rotate;
  HalfKick(double omega, double h_, double drag)
      : h(h_)
      , cv(std::cos(-2 * omega * h_))
      , sv(std::sin(-2 * omega * h_))
      , cw(std::cos(-omega * h_))
      , sw(std::sin(-omega * h_))
      , damp(drag > 0 ? std::exp(-drag * h_) : 1.0)
      , rotate(omega != 0) {}
  void rotation(Vec3 &v, Vec3 &w) const {
    if (rotate) {
      rotate_z(v, cv, sv);
      rotate_z(w, cw, sw);
    }
  }
  void drag(Vec3 &v, Vec3 &w) const {
    if (damp != 1.0) {
      v *= damp;
      w *= damp;
    }
  }
};
} // namespace

DemSystem::DemSystem(Particles particles, ContactParameters contact, IntegratorSettings settings,
                     OrbitFrame frame)
    : p_(std::move(particles))
    , contact_(contact)
    , settings_(settings)
    , frame_(frame)
    , tree_(settings.gravity) {
  if (!(settings_.time_step > 0))
    throw InputError("DEM: time step must be > 0");
  if (settings_.gravity_refresh == 0)
    settings_.gravity_refresh = 1;
  if (!(settings_.skin > 0))
    settings_.skin = 0.2 * p_.min_radius();
  contacts_.set_skin(settings_.skin);
  refresh(false);
}

void DemSystem::refresh(bool keep_history) {
  if (!keep_history)
    contacts_.reset_history();
  contacts_.invalidate_coefficients();
  update_inverse_masses();
  compute_accelerations(true);
}

DemSystem::State DemSystem::state() const {
  State s;
  s.particles = p_;
  s.contacts = contacts_.state();
  s.frame = frame_;
  s.time_step = settings_.time_step;
  s.skin = settings_.skin;
  s.gravity = gravity_;
  s.acc = acc_;
  s.alpha = alpha_;
  s.time = time_;
  s.steps = steps_;
  s.since_gravity = since_gravity_;
  s.removed = removed_;
  s.removed_mass = removed_mass_;
  s.profile = profile_;
  return s;
}

void DemSystem::restore(State s) {
  const std::size_t n = s.particles.size();
  const auto &c = s.contacts;
  if (s.gravity.size() != n || s.acc.size() != n || s.alpha.size() != n ||
      c.states.size() != c.pairs.size() || c.overlaps.size() != c.pairs.size() ||
      (c.built && (c.x_at_build.size() != n || c.include_at_build.size() != n)))
    throw InputError("DEM: inconsistent system state (array sizes differ from the " +
                     std::to_string(n) + " particles)");
  for (const auto &pr : c.pairs)
    if (pr.first >= n || pr.second >= n)
      throw InputError("DEM: inconsistent system state (contact pair beyond the particles)");
  if (!(s.time_step > 0) || !(s.skin > 0))
    throw InputError("DEM: inconsistent system state (time step or skin not > 0)");
  p_ = std::move(s.particles);
  contacts_.restore(std::move(s.contacts));
  contacts_.set_skin(s.skin);
  frame_ = s.frame;
  settings_.time_step = s.time_step;
  settings_.skin = s.skin;
  gravity_ = std::move(s.gravity);
  acc_ = std::move(s.acc);
  alpha_ = std::move(s.alpha);
  time_ = s.time;
  steps_ = s.steps;
  since_gravity_ = s.since_gravity;
  removed_ = s.removed;
  removed_mass_ = s.removed_mass;
  profile_ = s.profile;
  update_inverse_masses();
}

void DemSystem::update_inverse_masses() {
  inv_mass_.resize(p_.size());
  inv_inertia_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / p_.inertia[i];
  }
}

void DemSystem::evaluate_gravity() {
  ++profile_.gravity_evaluations;
  if (settings_.gravity.method != GravityMethod::tree) {
    PhaseTimer t(profile_.gravity_walk);
    ::roche::dem::self_gravity(settings_.gravity, p_, gravity_);
    return;
  }
  {
    PhaseTimer t(profile_.gravity_build);
    tree_.configure(settings_.gravity);
    tree_.build(p_);
  }
  PhaseTimer t(profile_.gravity_walk);
  tree_.accelerations(p_, gravity_);
}

void DemSystem::compute_accelerations(bool force_gravity, double kick, bool prepared,
                                      bool rebuild) {
  const std::size_t n = p_.size();
  {
    PhaseTimer t(profile_.neighbours);
    if (!prepared) {
      collisional_.resize(n);
      const double rc2 = settings_.collision_radius * settings_.collision_radius;
      const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static) if (nn > 2048)
      for (long long i = 0; i < nn; ++i)
        collisional_[i] = p_.alive[i] && p_.x[i].squaredNorm() < rc2;
      rebuild = contacts_.needs_rebuild(p_, collisional_);
    }
    if (rebuild) {
      contacts_.rebuild(p_, collisional_);
      ++profile_.rebuilds;
    }
  }

  {
    PhaseTimer t(profile_.contacts);
    force_.assign(n, Vec3::Zero());
    torque_.assign(n, Vec3::Zero());
    if (force_gravity || acc_.size() != n) {
      contacts_.compute_pair_forces(contact_, p_, 0.0, force_, torque_);
    } else {
      // Dashpots see the velocities predicted at the end of the step, v(n+1/2) + dt/2 a(n)
      // (step() computes them in its drift loop).
      if (!prepared) {
        const double h = 0.5 * settings_.time_step;
        vpred_.resize(n);
        wpred_.resize(n);
        const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static) if (nn > 2048)
        for (long long i = 0; i < nn; ++i) {
          vpred_[i] = p_.v[i] + h * acc_[i];
          wpred_[i] = p_.w[i] + h * alpha_[i];
        }
      }
      contacts_.compute_pair_forces(contact_, p_, settings_.time_step, force_, torque_, &vpred_,
                                    &wpred_);
    }
  }
  {
    PhaseTimer t(profile_.gather);
    contacts_.gather(force_, torque_);
  }

  if (force_gravity || since_gravity_ + 1 >= settings_.gravity_refresh || gravity_.size() != n) {
    evaluate_gravity();
    since_gravity_ = 0;
  } else {
    ++since_gravity_;
  }
  PhaseTimer t(profile_.integration);
  if (inv_mass_.size() != n)
    update_inverse_masses();
  acc_.resize(n);
  alpha_.resize(n);
  const FrameField field(frame_);
  const HalfKick k(frame_.omega, kick, settings_.drag_rate);
  const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static) if (nn > 2048)
  for (long long i = 0; i < nn; ++i) {
    if (!p_.alive[i]) {
      acc_[i].setZero();
      alpha_[i].setZero();
      continue;
    }
    acc_[i] = force_[i] * inv_mass_[i] + gravity_[i] + field(p_.x[i]);
    alpha_[i] = torque_[i] * inv_inertia_[i];
    if (kick > 0) { // C then K: the second half of the step
      Vec3 &v = p_.v[i];
      Vec3 &w = p_.w[i];
      k.rotation(v, w);
      v += kick * acc_[i];
      w += kick * alpha_[i];
      k.drag(v, w);
    }
  }
}

void DemSystem::step() {
  const double dt = settings_.time_step;
  const std::size_t n = p_.size();
  const bool listed = contacts_.built_for(n) && acc_.size() == n;
  int moved = 0, entered = 0;
  {
    PhaseTimer t(profile_.integration);
    // One pass over the particles: K then C (the first half kick), the drift, entry into the
    // primary, the velocities the dashpots will see, v(n+1/2) + dt/2 a(n), the collision flag
    // and the neighbour list's rebuild test.
    const HalfKick k(frame_.omega, 0.5 * dt, settings_.drag_rate);
    const double rc2 = settings_.collision_radius * settings_.collision_radius;
    vpred_.resize(n);
    wpred_.resize(n);
    collisional_.resize(n);
    entered_.assign(n, 0);
    const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static) reduction(| : moved, entered) if (nn > 2048)
    for (long long i = 0; i < nn; ++i) {
      if (p_.alive[i]) {
        Vec3 &v = p_.v[i];
        Vec3 &w = p_.w[i];
        v += k.h * acc_[i];
        w += k.h * alpha_[i];
        k.rotation(v, w);
        k.drag(v, w);
        p_.x[i] += dt * v;
        if (frame_.inside_primary(p_.x[i])) {
          p_.alive[i] = 0;
          entered_[i] = 1;
          entered = 1;
        } else {
          vpred_[i] = v + k.h * acc_[i];
          wpred_[i] = w + k.h * alpha_[i];
        }
      }
      collisional_[i] = p_.alive[i] && p_.x[i].squaredNorm() < rc2;
      if (listed && contacts_.particle_moved(i, p_.x[i], collisional_[i]))
        moved = 1;
    }
    if (entered) // rare; summed in index order so the total does not depend on threads
      for (std::size_t i = 0; i < n; ++i)
        if (entered_[i]) {
          ++removed_;
          removed_mass_ += p_.mass[i];
        }
  }
  if (listed)
    compute_accelerations(false, 0.5 * dt, true, moved != 0);
  else
    compute_accelerations(false, 0.5 * dt);
  time_ += dt;
  ++steps_;
  ++profile_.steps;
}

void DemSystem::advance(std::size_t n_steps) {
  for (std::size_t s = 0; s < n_steps; ++s)
    step();
}

double DemSystem::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.alive[i])
      e += 0.5 * p_.mass[i] * p_.v[i].squaredNorm() + 0.5 * p_.inertia[i] * p_.w[i].squaredNorm();
  return e;
}

double DemSystem::elastic_energy() const {
  double e = 0;
  const auto &pairs = contacts_.pairs();
  const auto &states = contacts_.states();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto i = pairs[k].first, j = pairs[k].second;
    if (!p_.alive[i] || !p_.alive[j])
      continue;
    const auto kin =
        make_kinematics(p_.x[i], p_.x[j], p_.v[i], p_.v[j], p_.w[i], p_.w[j], p_.radius[i],
                        p_.radius[j], p_.mass[i], p_.mass[j], p_.inertia[i], p_.inertia[j]);
    e += contact_elastic_energy(contact_, kin, states[k]);
  }
  return e;
}

Vec3 DemSystem::momentum() const {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.alive[i])
      m += p_.mass[i] * p_.v[i];
  return m;
}

Vec3 DemSystem::angular_momentum() const {
  Vec3 l = Vec3::Zero();
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.alive[i])
      l += p_.mass[i] * p_.x[i].cross(p_.v[i]) + p_.inertia[i] * p_.w[i];
  return l;
}

} // namespace roche::dem
