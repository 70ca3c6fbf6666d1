#include "dem/contact_list.h"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace roche::dem {

bool ContactList::needs_rebuild(const Particles &p,
                                const std::vector<std::uint8_t> &include) const {
  if (!built_ || x_at_build_.size() != p.size())
    return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const long long n = static_cast<long long>(p.size());
  int moved = 0;
#pragma omp parallel for reduction(| : moved) if (n > 2048)
  for (long long i = 0; i < n; ++i) {
    const bool inc = include[i] && p.alive[i];
    if (inc != static_cast<bool>(include_at_build_[i]))
      moved |= 1;
    else if (inc && (p.x[i] - x_at_build_[i]).squaredNorm() > limit2)
      moved |= 1;
  }
  return moved != 0;
}

void ContactList::rebuild(const Particles &p, const std::vector<std::uint8_t> &include) {
  std::vector<std::uint8_t> inc(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    inc[i] = include[i] && p.alive[i];
  auto fresh = find_pairs(p.x, p.radius, inc, 1.0, skin_);

  // Carry the history of persisting pairs over (both lists are sorted by (i, j)).
  std::vector<ContactState> states(fresh.size());
  std::size_t o = 0;
  for (std::size_t k = 0; k < fresh.size(); ++k) {
    while (o < pairs_.size() && pairs_[o] < fresh[k])
      ++o;
    if (o < pairs_.size() && pairs_[o] == fresh[k])
      states[k] = states_[o];
  }
  pairs_ = std::move(fresh);
  states_ = std::move(states);
  overlap_.assign(pairs_.size(), -1.0);
  block_force_.clear();
  block_torque_.clear();

  coefficients_valid_ = false;
  x_at_build_ = p.x;
  include_at_build_ = inc;
  built_ = true;
  ++n_rebuilds_;
}

ContactList::State ContactList::state() const {
  return State{built_, pairs_, states_, overlap_, x_at_build_, include_at_build_, n_rebuilds_};
}

void ContactList::restore(State s) {
  built_ = s.built;
  pairs_ = std::move(s.pairs);
  states_ = std::move(s.states);
  overlap_ = std::move(s.overlaps);
  x_at_build_ = std::move(s.x_at_build);
  include_at_build_ = std::move(s.include_at_build);
  n_rebuilds_ = s.n_rebuilds;
  block_force_.clear();
  block_torque_.clear();
  coefficients_valid_ = false;
}

void ContactList::reset_history() {
  for (auto &s : states_)
    s.reset();
}

void ContactList::add_forces(const ContactParameters &cp, const Particles &p, double dt,
                             std::vector<Vec3> &force, std::vector<Vec3> &torque,
                             const std::vector<Vec3> *vd, const std::vector<Vec3> *wd) {
  compute_pair_forces(cp, p, dt, force, torque, vd, wd);
  gather(force, torque);
}

namespace {
/// Whether two parameter sets give the same pair coefficients.
bool same_coefficients(const ContactParameters &a, const ContactParameters &b) {
  return a.normal_stiffness == b.normal_stiffness &&
         a.tangential_stiffness_ratio == b.tangential_stiffness_ratio &&
         a.normal_restitution == b.normal_restitution &&
         a.tangential_restitution == b.tangential_restitution &&
         a.shape_parameter == b.shape_parameter && a.cohesion == b.cohesion;
}

/// The kinematics of a pair as references into the particle arrays (nothing copied).
struct PairRefs {
  const Vec3 &xi, &xj, &vi, &vj, &wi, &wj;
  double ri, rj;
  const Vec3 &vdi, &vdj, &wdi, &wdj;
};
} // namespace

void ContactList::update_coefficients(const ContactParameters &cp, const Particles &p) {
  if (coefficients_valid_ && coefficients_.size() == pairs_.size() &&
      same_coefficients(cp, coefficient_parameters_))
    return;
  coefficients_.resize(pairs_.size());
  const long long np = static_cast<long long>(pairs_.size());
#pragma omp parallel for schedule(static) if (np > 2048)
  for (long long k = 0; k < np; ++k) {
    const auto i = pairs_[k].first, j = pairs_[k].second;
    coefficients_[k] = pair_coefficients(cp, p.radius[i], p.radius[j], p.mass[i], p.mass[j],
                                         p.inertia[i], p.inertia[j]);
  }
  coefficient_parameters_ = cp;
  coefficients_valid_ = true;
}

void ContactList::compute_pair_forces(const ContactParameters &cp, const Particles &p, double dt,
                                      std::vector<Vec3> &force, std::vector<Vec3> &torque,
                                      const std::vector<Vec3> *vd, const std::vector<Vec3> *wd) {
  const auto &VD = vd ? *vd : p.v;
  const auto &WD = wd ? *wd : p.w;
  ContactParameters cpp = cp;
  cpp.prepare();
  update_coefficients(cpp, p);
  const long long np = static_cast<long long>(pairs_.size());
  const std::size_t n = p.size();
#ifdef _OPENMP
  const int threads = std::min(omp_get_max_threads(), n_blocks);
#else
  const int threads = 1;
#endif
  // A thread takes whole blocks of pairs; each block adds its pairs, in order, into its own
  // buffers. The sums do not depend on how blocks are shared among threads.
#pragma omp parallel for schedule(static, 1) num_threads(threads) if (np > 2048)
  for (int b = 0; b < n_blocks; ++b) {
    auto &F = b == 0 ? force : block_force_;
    auto &T = b == 0 ? torque : block_torque_;
    if (b > 0) {
      F.assign(n, Vec3::Zero());
      T.assign(n, Vec3::Zero());
    }
    const long long k0 = np * b / n_blocks, k1 = np * (b + 1) / n_blocks;
    for (long long k = k0; k < k1; ++k) {
      const auto i = pairs_[k].first, j = pairs_[k].second;
      if (!p.alive[i] || !p.alive[j]) {
        overlap_[k] = -1;
        states_[k].reset();
        continue;
      }
      const double sum = p.radius[i] + p.radius[j];
      const double d2 = (p.x[j] - p.x[i]).squaredNorm();
      if (d2 > sum * sum) { // apart: the common case among candidates
        overlap_[k] = sum - std::sqrt(d2);
        states_[k].reset();
        continue;
      }
      const PairRefs kin{p.x[i],      p.x[j],      p.v[i], p.v[j], p.w[i], p.w[j],
                         p.radius[i], p.radius[j], VD[i],  VD[j],  WD[i],  WD[j]};
      const PairForce r = contact_force_kernel(cpp, coefficients_[k], kin, states_[k], dt);
      overlap_[k] = r.overlap;
      if (!r.touching)
        continue;
      F[i] += r.force_i;
      T[i] += r.torque_i;
      F[j] -= r.force_i;
      T[j] += r.torque_j;
    }
  }
}

void ContactList::gather(std::vector<Vec3> &force, std::vector<Vec3> &torque) const {
  static_assert(n_blocks == 2, "one buffer holds the second block");
  if (block_force_.size() != force.size())
    return; // no forces evaluated since the last rebuild
  const long long n = static_cast<long long>(force.size());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (long long i = 0; i < n; ++i) {
    force[i] += block_force_[i];
    torque[i] += block_torque_[i];
  }
}

std::size_t ContactList::n_touching() const {
  return static_cast<std::size_t>(
      std::count_if(overlap_.begin(), overlap_.end(), [](double d) { return d >= 0; }));
}

} // namespace roche::dem
