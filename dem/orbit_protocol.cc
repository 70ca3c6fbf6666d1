#include "dem/orbit_protocol.h"

#include "base/errors.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace roche::dem {

std::vector<Vec3> net_accelerations(const DemSystem &system) {
  const auto &p = system.particles();
  const auto &g = system.self_gravity();
  std::vector<Vec3> a(p.size(), Vec3::Zero());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.alive[i])
      a[i] = (i < g.size() ? g[i] : Vec3::Zero()) + system.frame().acceleration(p.x[i]);
  return a;
}

OrbitProtocol::OrbitProtocol(DemSystem &system, const ProtocolSettings &settings)
    : sys_(system)
    , s_(settings) {
  if (!(s_.start_distance > s_.primary_radius))
    throw InputError("DEM/Start distance (primary radii) must be > 1");
  if (!(s_.end_distance < s_.start_distance))
    throw InputError("DEM/End distance (primary radii) must be < the start distance");
  if (!(s_.step_above > 0 && s_.step_below > 0))
    throw InputError("DEM: orbit steps must be > 0");
  if (!(s_.max_time_step > 0))
    throw InputError("DEM: time step must be > 0");
}

void OrbitProtocol::place_on_orbit(double d, const Clump &clump, bool first) {
  auto &p = sys_.particles();
  const OrbitFrame old = sys_.frame();
  const OrbitFrame next = OrbitFrame::circular(s_.GM, s_.primary_radius, s_.G * clump.mass, d);
  const Vec3 zhat(0, 0, 1);
  double extent = 0, rmax = 0;
  for (auto i : clump.members) {
    extent = std::max(extent, (p.x[i] - clump.centre_of_mass).norm());
    rmax = std::max(rmax, p.radius[i]);
  }
  const double near = extent + std::max(s_.step_above, s_.step_below) + 4 * rmax;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.alive[i])
      continue;
    const Vec3 r = p.x[i] - clump.centre_of_mass;
    if (clump.is_member[i]) {
      p.x[i] = r;
      p.v[i] -= clump.velocity + clump.angular_velocity.cross(r);
      p.w[i] -= clump.angular_velocity;
    } else if (first || r.norm() < near) {
      p.x[i] = r;
      p.v[i] -= clump.velocity;
    } else {
      // Keep the state relative to the primary.
      Vec3 rp, u;
      old.to_primary_centred(p.x[i], p.v[i], rp, u);
      p.x[i] = rp + next.primary();
      p.v[i] = u - next.omega * zhat.cross(rp);
      p.w[i] += (old.omega - next.omega) * zhat;
    }
  }
  sys_.set_frame(next);
  const double period = next.period();
  auto &is = sys_.settings();
  is.time_step = period / std::ceil(period / s_.max_time_step);
  sys_.refresh(true);
}

void OrbitProtocol::restore(ProtocolState state) {
  if (state.started && state.prev_member.size() != sys_.particles().size())
    throw InputError("DEM: the protocol state has " + std::to_string(state.prev_member.size()) +
                     " particles, the system " + std::to_string(sys_.particles().size()));
  st_ = std::move(state);
}

void OrbitProtocol::start() {
  auto &p = sys_.particles();
  auto &res = st_.result;
  st_.distance = s_.start_distance;
  place_on_orbit(st_.distance, largest_clump(p, s_.linking_factor), true);
  const Clump clump = largest_clump(p, s_.linking_factor);
  res.initial_mass = clump.mass;
  res.initial_particles = static_cast<unsigned>(clump.members.size());
  res.initial_contact_number = mean_contact_number(sys_.contacts(), clump.is_member);
  st_.prev_moments = clump.principal_moments;
  st_.prev_bound = static_cast<unsigned>(clump.members.size());
  st_.prev_member = clump.is_member;
  st_.quiet = s_.hold_orbits;
  st_.holding = false;
  st_.shrink = false;
  st_.started = true;
}

void OrbitProtocol::record_first_loss(const std::vector<Vec3> &x_start,
                                      const std::vector<std::uint8_t> &before,
                                      const std::vector<std::uint8_t> &after) {
  const auto &p = sys_.particles();
  auto &res = st_.result;
  Vec3 centre[2] = {Vec3::Zero(), Vec3::Zero()};
  double mass[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i)
    if (before[i] && !after[i]) {
      const Vec3 &x = x_start[i];
      res.first_loss_angles.push_back(std::acos(std::min(1.0, std::abs(x[0]) / x.norm())) * 180.0 /
                                      3.14159265358979323846);
      res.first_loss_positions.push_back(x);
      const int side = x[0] >= 0 ? 0 : 1;
      centre[side] += p.mass[i] * x;
      mass[side] += p.mass[i];
    }
  for (int side = 0; side < 2; ++side)
    if (mass[side] > 0) {
      const Vec3 c = centre[side] / mass[side];
      res.first_loss_region_angle[side] =
          std::acos(std::min(1.0, std::abs(c[0]) / c.norm())) * 180.0 / 3.14159265358979323846;
    }
}

ProtocolResult OrbitProtocol::run() {
  const auto t0 = std::chrono::steady_clock::now();
  auto segment = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto &res = st_.result;
  const double wall_before = res.wall; // earlier segments
  auto wall = [&] { return wall_before + segment(); };
  auto &p = sys_.particles();
  res.stop_reason = StopReason::none; // a stop at the wall-clock or orbit limit is not final
  if (!st_.started)
    start();

  double last_checkpoint = 0; // segment time
  for (;;) {
    // Between two orbits: the state a checkpoint holds.
    if (st_.orbit > 0) {
      const bool out_of_time = segment() > s_.wall_limit;
      const bool last = st_.orbit >= s_.max_orbits;
      if (on_checkpoint &&
          (out_of_time || last || segment() - last_checkpoint >= s_.checkpoint_interval)) {
        res.wall = wall();
        on_checkpoint();
        last_checkpoint = segment();
      }
      if (out_of_time) {
        res.stop_reason = StopReason::wall_clock_limit;
        break;
      }
      if (last) {
        res.stop_reason = StopReason::maximum_orbits;
        break;
      }
    }
    // The clump as the last orbit ended (a pure function of the particles, so a resumed run
    // finds the same one).
    Clump clump = largest_clump(p, s_.linking_factor);
    if (st_.shrink) {
      st_.holding = false;
      const double d = st_.distance;
      const double next = d - (d > s_.switch_distance + 1e-9 ? s_.step_above : s_.step_below);
      if (next < s_.end_distance) {
        res.stop_reason = StopReason::end_distance;
        break;
      }
      st_.distance = next;
      st_.shrink = false;
      place_on_orbit(next, clump, false);
      clump = largest_clump(p, s_.linking_factor);
    }
    const double d = st_.distance;
    const unsigned orbit = st_.orbit + 1;

    // Positions relative to the body at the start of the orbit (where lost particles came from).
    const std::vector<Vec3> x_start = [&] {
      std::vector<Vec3> xs(p.size());
      for (std::size_t i = 0; i < p.size(); ++i)
        xs[i] = p.x[i] - clump.centre_of_mass;
      return xs;
    }();
    const double period = sys_.frame().period();
    const auto steps = static_cast<unsigned>(std::llround(period / sys_.settings().time_step));
    const bool searching = std::isnan(res.d_first_loss);
    const unsigned checks = searching ? std::max(1u, s_.loss_checks_per_orbit) : 1u;
    bool lost_now = false;
    for (unsigned c = 0; c < checks; ++c) {
      const unsigned from = steps * c / checks, to = steps * (c + 1) / checks;
      sys_.advance(to - from);
      if (!searching || lost_now || c + 1 == checks)
        continue;
      const Clump now = largest_clump(p, s_.linking_factor);
      if (now.members.size() < st_.prev_bound) {
        lost_now = true;
        record_first_loss(x_start, st_.prev_member, now.is_member);
      }
    }

    clump = largest_clump(p, s_.linking_factor);
    OrbitRecord rec;
    rec.orbit = orbit;
    rec.time = sys_.time();
    rec.distance = d;
    rec.period = period;
    rec.steps = steps;
    rec.bound_mass = clump.mass;
    rec.lost_mass = res.initial_mass - clump.mass;
    rec.n_bound = static_cast<unsigned>(clump.members.size());
    rec.n_removed = static_cast<unsigned>(sys_.n_removed());
    rec.mean_contact_number = mean_contact_number(sys_.contacts(), clump.is_member);
    rec.moments = clump.principal_moments;
    for (int k = 0; k < 3; ++k)
      rec.max_moment_change =
          std::max(rec.max_moment_change, std::abs(rec.moments[k] / st_.prev_moments[k] - 1));
    rec.event = rec.n_bound != st_.prev_bound || rec.max_moment_change > s_.inertia_change;
    if (rec.event) {
      st_.quiet = 0;
      st_.holding = true;
    } else {
      ++st_.quiet;
    }
    rec.quiet = st_.quiet;

    const bool first_loss = std::isnan(res.d_first_loss) && rec.n_bound < res.initial_particles;
    if (first_loss) {
      res.d_first_loss = d;
      res.t_first_loss = rec.time;
      if (res.first_loss_angles.empty())
        record_first_loss(x_start, st_.prev_member, clump.is_member);
    }
    const bool disrupted = rec.lost_mass >= s_.stop_lost_fraction * res.initial_mass;
    const bool can_shrink = !st_.holding || st_.quiet >= s_.hold_orbits;
    rec.shrink = !disrupted && can_shrink;
    rec.wall = wall();
    res.records.push_back(rec);
    res.wall = rec.wall;
    st_.orbit = orbit;
    if (on_orbit)
      on_orbit(rec);
    if (first_loss && on_snapshot)
      on_snapshot("first_loss", sys_, clump);
    if (disrupted) {
      res.d_half_mass = d;
      res.t_half_mass = rec.time;
      res.stop_reason = StopReason::half_mass_lost;
      if (on_snapshot)
        on_snapshot("disruption", sys_, clump);
      break;
    }
    if (first_loss && s_.stop_at_first_loss) {
      res.stop_reason = StopReason::first_loss;
      break;
    }
    st_.prev_moments = rec.moments;
    st_.prev_bound = rec.n_bound;
    st_.prev_member = clump.is_member;
    st_.shrink = rec.shrink;
  }
  res.wall = wall();
  return res;
}

} // namespace roche::dem
