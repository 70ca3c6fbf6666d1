// Benchmark: the paper's low-resolution Phobos (~5500 particles, real shape, cohesionless)
// through the full DEM protocol, without the CLI. Prints d_first_loss_RM, d_half_mass_RM and the
// wall time; with --hours H it stops after H hours and estimates the full protocol's wall time
// from the measured cost per simulated second (see phobos_dem.py for the same via `roche dem`).
//   bench_dem_phobos [--hours H] [--particles N] [--threads T] [--seed S] [--refresh K]
//                    [--time-steps K [--quick-build]] [--save-pile FILE] [--load-pile FILE]
// --time-steps K: after the build, time K steps of the body on its orbit at 2.76 R_M, print the
// per-phase profile and estimate the full protocol's wall time from the protocol's total step
// count (no protocol run). --quick-build shortens the settling (timing only: the pile is not
// fully settled). --save-pile / --load-pile keep the built pile (dem/pile_io.h), so repeated
// timings skip the construction. --refresh K: gravity refresh interval (default: the DEM
// section's default). --group G: tree-walk group size (0: one walk per particle).
#include "base/constants.h"
#include "dem/dem_parameters.h"
#include "dem/orbit_protocol.h"
#include "dem/pile_io.h"
#include "dem/rubble_pile.h"
#include "mesh/body_shape.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <string>

using namespace roche;

namespace {
/// FNV-1a hash of the particles' positions, velocities and spins: equal hashes mean bit-for-bit
/// equal states (used to check that an optimisation did not change the arithmetic, and that
/// runs with 1 and 2 threads agree).
std::uint64_t state_hash(const dem::Particles &p) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&](const dem::Vec3 &v) {
    const auto *b = reinterpret_cast<const unsigned char *>(v.data());
    for (std::size_t k = 0; k < 3 * sizeof(double); ++k)
      h = (h ^ b[k]) * 1099511628211ull;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    mix(p.x[i]);
    mix(p.v[i]);
    mix(p.w[i]);
  }
  return h;
}

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}
} // namespace

int main(int argc, char **argv) {
  double hours = 0;
  unsigned particles = 5500, threads = 0;
  std::uint64_t seed = 1;
  unsigned time_steps = 0;
  unsigned refresh = dem::DemParameters{}.gravity_refresh;
  unsigned group = dem::GravitySettings{}.group_size;
  bool quick = false;
  std::string save_pile, load_pile;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick-build") {
      quick = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_dem_phobos: %s needs a value\n", a.c_str());
      return 2;
    }
    const char *value = argv[++i];
    if (a == "--time-steps")
      time_steps = static_cast<unsigned>(std::atoi(value));
    else if (a == "--hours")
      hours = std::atof(value);
    else if (a == "--particles")
      particles = static_cast<unsigned>(std::atoi(value));
    else if (a == "--threads")
      threads = static_cast<unsigned>(std::atoi(value));
    else if (a == "--seed")
      seed = static_cast<std::uint64_t>(std::atoll(value));
    else if (a == "--refresh")
      refresh = static_cast<unsigned>(std::atoi(value));
    else if (a == "--group")
      group = static_cast<unsigned>(std::atoi(value));
    else if (a == "--save-pile")
      save_pile = value;
    else if (a == "--load-pile")
      load_pile = value;
    else {
      std::fprintf(stderr, "bench_dem_phobos: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (threads > 0)
    omp_set_num_threads(static_cast<int>(threads));
  const auto t0 = std::chrono::steady_clock::now();
  const double RM = constants::mars_mean_radius;

  // Phobos from stellarium-data in its principal-axis frame (ShapeParameters defaults).
  const mesh::BodyShape shape = mesh::load_body_shape(mesh::ShapeParameters{});
  dem::RubblePileSettings s;
  s.particle_count = particles;
  s.bulk_density = constants::phobos_density;
  s.seed = seed;
  s.log = [](const std::string &m) { std::cout << m << std::endl; };
  if (quick) {
    s.settling_time = 1.5;
    s.resettling_time = 0.3;
  }
  const auto pile =
      load_pile.empty()
          ? dem::build_rubble_pile(dem::PileShape::from_surface(shape.surface, shape.volume()), s)
          : dem::read_pile(load_pile);
  if (!save_pile.empty())
    dem::write_pile(save_pile, pile);

  dem::ContactParameters material;
  material.normal_stiffness = pile.scales.normal_stiffness;
  dem::IntegratorSettings is;
  is.time_step = pile.scales.time_step;
  is.gravity_refresh = refresh;
  is.gravity.G = constants::G;
  is.gravity.group_size = group;
  is.collision_radius = 4 * dem::PileShape::from_surface(shape.surface, 1).bounding_radius();
  dem::DemSystem sys(pile.particles, material, is);
  // Total steps of the protocol from 2.76 R_M to the paper's disruption at 2.09 R_M, plus ten
  // holds of ten orbits (several shedding events, as in the paper).
  double total_steps = 0;
  unsigned total_orbits = 0;
  {
    double d = 2.76;
    auto steps_at = [&](double dd) {
      const double P = 2 * M_PI * std::sqrt(std::pow(dd * RM, 3) / constants::mars_GM);
      return std::ceil(P / pile.scales.time_step);
    };
    while (d >= 2.09) {
      total_steps += steps_at(d);
      d -= (d > 2.25 + 1e-9 ? 24.6 : 12.3) / (RM / 1e3);
      ++total_orbits;
    }
    total_steps += 100 * steps_at(2.09);
    total_orbits += 100;
  }
  if (time_steps > 0) {
    sys.set_frame(dem::OrbitFrame::circular(
        constants::mars_GM, RM, constants::G * sys.particles().total_mass(), 2.76 * RM));
    sys.refresh(true);
    sys.advance(std::min(is.gravity_refresh, 200u)); // warm-up
    sys.reset_profile();
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = cpu_seconds();
    sys.advance(time_steps);
    const double per_step =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / time_steps;
    const double cpu_per_step = (cpu_seconds() - c1) / time_steps;
    std::printf("\ntiming: %zu particles (packing %.3f, Nc %.2f), %d threads, dt %.3f s: %.3f ms "
                "per step (%zu contacts, %zu list rebuilds)\n",
                pile.particles.size(), pile.packing_fraction, pile.mean_contact_number,
                omp_get_max_threads(), pile.scales.time_step, 1e3 * per_step,
                sys.contacts().n_touching(), sys.contacts().n_rebuilds());
    std::printf("  %.3f us per particle and step (wall), %.3f us (CPU, all threads), gravity "
                "refresh %u, %zu candidate pairs, state hash %016llx\n",
                1e6 * per_step / static_cast<double>(pile.particles.size()),
                1e6 * cpu_per_step / static_cast<double>(pile.particles.size()), is.gravity_refresh,
                sys.contacts().n_candidates(),
                static_cast<unsigned long long>(state_hash(sys.particles())));
    std::printf("%s", sys.profile().table().c_str());
    std::printf("  estimate for the full protocol (%u orbits incl. 100 held, %.3g steps): %.1f h "
                "+ build %.0f s\n",
                total_orbits, total_steps, total_steps * per_step / 3600, pile.build_seconds);
    return 0;
  }
  dem::ProtocolSettings ps;
  ps.GM = constants::mars_GM;
  ps.primary_radius = RM;
  ps.start_distance = 2.76 * RM;
  ps.end_distance = 1.8 * RM;
  ps.switch_distance = 2.25 * RM;
  ps.max_time_step = pile.scales.time_step;
  if (hours > 0)
    ps.wall_limit = hours * 3600;
  dem::OrbitProtocol protocol(sys, ps);
  protocol.on_orbit = [&](const dem::OrbitRecord &r) {
    std::printf("orbit %4u d = %.4f R_M bound %u lost %.4f Nc %.3f dI %.1e%s (%.0f s)\n", r.orbit,
                r.distance / RM, r.n_bound, r.lost_mass / (r.lost_mass + r.bound_mass),
                r.mean_contact_number, r.max_moment_change, r.event ? " hold" : "", r.wall);
    std::fflush(stdout);
  };
  const auto res = protocol.run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("\nbenchmark: Phobos DEM, %zu particles (packing %.3f, Nc %.2f), %d threads\n",
              pile.particles.size(), pile.packing_fraction, pile.mean_contact_number,
              omp_get_max_threads());
  std::printf("  d_first_loss_RM = %.4f\n  d_half_mass_RM  = %.4f\n", res.d_first_loss / RM,
              res.d_half_mass / RM);
  std::printf("  wall time = %.0f s (build %.0f s, protocol %.0f s), stop: %s\n", wall,
              pile.build_seconds, res.wall, dem::to_string(res.stop_reason).c_str());
  if (!res.records.empty()) {
    std::uint64_t steps = 0;
    for (const auto &r : res.records)
      steps += r.steps;
    const double per_step = res.wall / static_cast<double>(steps);
    std::printf("  measured %.3f ms per step over %zu orbits; estimate for the full protocol "
                "(%u orbits incl. 100 held): %.1f h + build\n",
                1e3 * per_step, res.records.size(), total_orbits, total_steps * per_step / 3600);
  }
  std::printf("%s", sys.profile().table().c_str());
  return 0;
}
