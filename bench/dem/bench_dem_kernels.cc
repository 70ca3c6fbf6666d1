// Kernel timings of the DEM step on a saved pile (bench_dem_phobos --save-pile), robust on a
// shared machine: each kernel is repeated and the minimum thread CPU time is kept, so time
// slices lost to other processes do not count. One thread. For the whole step in wall-clock
// time see bench_dem_phobos --time-steps.
//   bench_dem_kernels --load-pile FILE [--repeats R] [--distance D_RM] [--refresh-scan]
// --refresh-scan: instead, the error of the stored self-gravity field just before a refresh
// (k - 1 steps old) against a fresh evaluation, for refresh intervals k = 1 ... 1000, with the
// pile on its orbit at D_RM (default 2.76).
#include "base/constants.h"
#include "dem/gravity_tree.h"
#include "dem/integrator.h"
#include "dem/pile_io.h"
#include "dem/step_profile.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>

using namespace roche;

namespace {
double thread_cpu() {
  return dem::thread_cpu_seconds();
}

/// Minimum over `repeats` of the CPU time of f() [s].
double best_of(int repeats, const std::function<void()> &f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_cpu();
    f();
    best = std::min(best, thread_cpu() - t0);
  }
  return best;
}
} // namespace

int main(int argc, char **argv) {
  std::string file;
  int repeats = 5;
  double d_rm = 2.76;
  bool refresh_scan = false;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--refresh-scan")
      refresh_scan = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--refresh-scan") {
      --i;
      continue;
    }
    if (a == "--load-pile")
      file = argv[i + 1];
    else if (a == "--repeats")
      repeats = std::atoi(argv[i + 1]);
    else if (a == "--distance")
      d_rm = std::atof(argv[i + 1]);
  }
  if (file.empty()) {
    std::fprintf(stderr, "usage: bench_dem_kernels --load-pile FILE [--repeats R]\n");
    return 2;
  }
  omp_set_num_threads(1);
  auto pile = dem::read_pile(file);
  if (std::getenv("DEM_SORT")) { // experiment: particles in spatial (cell) order
    auto &q = pile.particles;
    std::vector<std::size_t> idx(q.size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      idx[i] = i;
    const double h = 2 * q.max_radius();
    auto key = [&](std::size_t i) {
      std::uint64_t k = 0;
      const std::int64_t c[3] = {static_cast<std::int64_t>(std::floor(q.x[i][0] / h)) + 1024,
                                 static_cast<std::int64_t>(std::floor(q.x[i][1] / h)) + 1024,
                                 static_cast<std::int64_t>(std::floor(q.x[i][2] / h)) + 1024};
      for (int b = 10; b >= 0; --b)
        for (int d = 0; d < 3; ++d)
          k = (k << 1) | ((c[d] >> b) & 1);
      return k;
    };
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return key(a) < key(b); });
    dem::Particles s;
    for (auto i : idx) {
      s.add(q.x[i], q.v[i], q.radius[i], q.mass[i]);
      s.w.back() = q.w[i];
      s.inertia.back() = q.inertia[i];
      s.alive.back() = q.alive[i];
    }
    q = s;
    std::printf("particles sorted along a Morton curve of cells of %.0f m\n", h);
  }
  const auto &p = pile.particles;
  const double n = static_cast<double>(p.size());
  std::printf("pile: %zu particles, dt %.3f s; minimum thread CPU time of %d repeats\n", p.size(),
              pile.scales.time_step, repeats);

  if (refresh_scan) {
    dem::ContactParameters material;
    material.normal_stiffness = pile.scales.normal_stiffness;
    for (unsigned k : {1u, 10u, 25u, 50u, 100u, 200u, 500u, 1000u}) {
      dem::IntegratorSettings is;
      is.time_step = pile.scales.time_step;
      is.gravity_refresh = k;
      is.gravity.G = constants::G;
      dem::DemSystem sys(pile.particles, material, is,
                         dem::OrbitFrame::circular(constants::mars_GM, constants::mars_mean_radius,
                                                   constants::G * p.total_mass(),
                                                   d_rm * constants::mars_mean_radius));
      const unsigned steps = std::max(2000u, 4 * k) / k * k + k - 1; // ends k - 1 after a refresh
      const double t0 = thread_cpu();
      sys.advance(steps);
      const double t = (thread_cpu() - t0) / steps;
      std::vector<dem::Vec3> fresh;
      dem::self_gravity(is.gravity, sys.particles(), fresh);
      std::vector<double> e;
      for (std::size_t i = 0; i < fresh.size(); ++i)
        if (sys.particles().alive[i])
          e.push_back((sys.self_gravity()[i] - fresh[i]).norm() / fresh[i].norm());
      std::sort(e.begin(), e.end());
      std::printf("refresh %4u: stored field %4u steps old: relative error median %.2e, 99 %% "
                  "%.2e, max %.2e; %.3f ms per step (%u steps)\n",
                  k, k - 1, e[e.size() / 2], e[e.size() * 99 / 100], e.back(), 1e3 * t, steps);
    }
    return 0;
  }

  // Gravity: tree build, per-particle and grouped walks, and their errors against direct sums.
  std::vector<dem::Vec3> ref, acc;
  dem::gravity_direct(p, constants::G, ref);
  const auto median_error = [&](const std::vector<dem::Vec3> &a) {
    std::vector<double> e(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      e[i] = (a[i] - ref[i]).norm() / ref[i].norm();
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return e[e.size() / 2];
  };
  for (double theta : {0.5, 0.7}) {
    dem::GravitySettings gs;
    gs.G = constants::G;
    gs.opening_angle = theta;
    dem::GravityTree tree(gs);
    const double tb = best_of(repeats, [&] { tree.build(p); });
    std::printf("theta %.1f: tree build %.2f ms (%zu nodes)\n", theta, 1e3 * tb, tree.n_nodes());
    for (unsigned g : {0u, 8u, 16u, 32u, 64u, 128u}) {
      gs.group_size = g;
      tree.configure(gs);
      tree.build(p);
      const double tw = best_of(repeats, [&] { tree.accelerations(p, acc); });
      std::printf("  walk %-12s %7.2f ms (%.3f us per particle), median rel. error vs direct "
                  "%.2e\n",
                  g ? ("group " + std::to_string(g)).c_str() : "per particle", 1e3 * tw,
                  1e6 * tw / n, median_error(acc));
    }
  }

  // Contacts: the pair loop and the sums per particle, on the pile at rest on its orbit.
  dem::ContactParameters material;
  material.normal_stiffness = pile.scales.normal_stiffness;
  dem::IntegratorSettings is;
  is.time_step = pile.scales.time_step;
  is.gravity_refresh = 1000000; // gravity timed above
  dem::DemSystem sys(pile.particles, material, is,
                     dem::OrbitFrame::circular(constants::mars_GM, constants::mars_mean_radius,
                                               constants::G * p.total_mass(),
                                               d_rm * constants::mars_mean_radius));
  sys.advance(20);
  dem::ContactList list(is.skin > 0 ? is.skin : 0.2 * p.min_radius());
  std::vector<std::uint8_t> include(p.size(), 1);
  const double tr = best_of(repeats, [&] { list.rebuild(sys.particles(), include); });
  std::vector<dem::Vec3> f(p.size()), t(p.size());
  const double tc = best_of(repeats, [&] {
    std::fill(f.begin(), f.end(), dem::Vec3::Zero());
    std::fill(t.begin(), t.end(), dem::Vec3::Zero());
    list.compute_pair_forces(material, sys.particles(), 0.0, f, t);
  });
  const double tg = best_of(repeats, [&] { list.gather(f, t); });
  std::printf("contacts: %zu candidates, %zu touching\n", list.n_candidates(), list.n_touching());
  std::printf("  list rebuild   %7.3f ms\n", 1e3 * tr);
  std::printf("  pair forces    %7.3f ms (%.1f ns per touching pair)\n", 1e3 * tc,
              1e9 * tc / static_cast<double>(list.n_touching()));
  std::printf("  sums           %7.3f ms\n", 1e3 * tg);
  // A whole step (gravity reused), for the rest: integration and neighbour checks.
  const double ts = best_of(repeats, [&] { sys.advance(10); }) / 10;
  std::printf("whole step without gravity: %.3f ms (%.3f us per particle)\n", 1e3 * ts,
              1e6 * ts / n);

  // Verlet skin: rebuilds against candidates, 1000 steps from the same state per skin.
  {
    std::vector<double> speed;
    for (const auto &v : sys.particles().v)
      speed.push_back(v.norm());
    std::sort(speed.begin(), speed.end());
    std::printf("speeds after 20 steps: median %.2e, 99 %% %.2e, max %.2e m/s\n",
                speed[speed.size() / 2], speed[speed.size() * 99 / 100], speed.back());
  }
  for (double skin : {0.1, 0.2, 0.4, 0.8}) {
    auto s2 = is;
    s2.skin = skin * p.min_radius();
    s2.gravity_refresh = 50;
    dem::DemSystem run(sys.particles(), material, s2, sys.frame());
    const double t0 = thread_cpu();
    run.advance(1000);
    const double t = (thread_cpu() - t0) / 1000;
    std::printf("skin %.1f r_min: %zu candidates, %llu rebuilds in 1000 steps, %.3f ms per step "
                "(neighbours %.3f ms)\n",
                skin, run.contacts().n_candidates(),
                static_cast<unsigned long long>(run.profile().rebuilds), 1e3 * t,
                1e3 * run.profile().neighbours / static_cast<double>(run.profile().steps));
  }
  return 0;
}
