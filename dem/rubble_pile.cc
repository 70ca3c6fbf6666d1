#include "dem/rubble_pile.h"

#include "base/errors.h"
#include "dem/diagnostics.h"
#include "dem/integrator.h"
#include "dem/size_distribution.h"
#include "dem/spatial_order.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace roche::dem {

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double four_thirds_pi = 4.0 / 3.0 * pi;

void say(const std::function<void(const std::string &)> &log, const std::string &s) {
  if (log)
    log(s);
}

double free_fall_time(double G, double density) {
  return std::sqrt(3 * pi / (32 * G * density));
}

/// Random sequential addition of spheres (largest first) into a sphere of radius R.
Particles random_loose_packing(std::vector<double> radii, double R, Random &rng) {
  std::sort(radii.begin(), radii.end(), std::greater<double>());
  const double rmax = radii.front();
  const double h = 2 * rmax;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  auto key = [](long long a, long long b, long long c) {
    const long long o = 1 << 20;
    return (std::uint64_t(a + o) << 42) | (std::uint64_t(b + o) << 21) | std::uint64_t(c + o);
  };
  Particles p;
  double allowed = R;
  for (double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 200 == 0)
        allowed *= 1.01; // jammed locally: give the last particles a little more room
      Vec3 x;
      do {
        x = Vec3(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
      } while (x.squaredNorm() > 1);
      x *= std::max(allowed - r, 0.0);
      const long long cx = (long long)std::floor(x[0] / h), cy = (long long)std::floor(x[1] / h),
                      cz = (long long)std::floor(x[2] / h);
      bool free = true;
      for (int dx = -1; dx <= 1 && free; ++dx)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dz = -1; dz <= 1 && free; ++dz) {
            auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
            if (it == grid.end())
              continue;
            for (auto j : it->second)
              if ((p.x[j] - x).squaredNorm() < (r + p.radius[j]) * (r + p.radius[j])) {
                free = false;
                break;
              }
          }
      if (!free)
        continue;
      grid[key(cx, cy, cz)].push_back(static_cast<std::uint32_t>(p.size()));
      p.add(x, Vec3::Zero(), r, 0.0);
      break;
    }
  }
  return p;
}

Vec3 centre_of_mass(const Particles &p) {
  Vec3 c = Vec3::Zero();
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.alive[i]) {
      c += p.mass[i] * p.x[i];
      m += p.mass[i];
    }
  return c / m;
}
} // namespace

PileShape PileShape::ellipsoid(double a, double b, double c) {
  PileShape s;
  s.semiaxes = {{a, b, c}};
  s.volume = four_thirds_pi * a * b * c;
  return s;
}

PileShape PileShape::from_surface(const mesh::TriangleSurface &surface, double volume) {
  PileShape s;
  s.surface = &surface;
  s.volume = volume;
  return s;
}

bool PileShape::contains(const Vec3 &x) const {
  if (surface)
    return mesh::contains(*surface, x);
  const double q = x[0] * x[0] / (semiaxes[0] * semiaxes[0]) +
                   x[1] * x[1] / (semiaxes[1] * semiaxes[1]) +
                   x[2] * x[2] / (semiaxes[2] * semiaxes[2]);
  return q < 1;
}

double PileShape::bounding_radius() const {
  if (surface) {
    double r = 0;
    for (const auto &v : surface->vertices)
      r = std::max(r, v.norm());
    return r;
  }
  return std::max({semiaxes[0], semiaxes[1], semiaxes[2]});
}

double settle(Particles &particles, const ContactParameters &contact, const GravitySettings &g,
              unsigned gravity_refresh, double dt, double duration, double drag, double ke_tol,
              const std::function<void(const std::string &)> &log) {
  IntegratorSettings is;
  is.time_step = dt;
  is.gravity_refresh = gravity_refresh;
  is.gravity = g;
  is.drag_rate = drag;
  DemSystem sys(std::move(particles), contact, is);
  const double M = sys.particles().total_mass();
  const double V = sys.particles().total_volume() / 0.6;
  const double R = std::cbrt(V / four_thirds_pi);
  const double binding = 0.6 * g.G * M * M / R;
  const auto chunk = static_cast<std::size_t>(std::max(1.0, std::ceil(0.05 * duration / dt)));
  double t = 0;
  while (t < duration) {
    sys.advance(chunk);
    t += chunk * dt;
    const double ke = sys.kinetic_energy();
    if (log) {
      std::ostringstream s;
      s << "  settling t = " << t << " s, KE / |W| = " << ke / binding
        << ", contacts per particle = "
        << 2.0 * sys.contacts().n_touching() / static_cast<double>(sys.particles().n_alive());
      log(s.str());
    }
    if (t > 0.3 * duration && ke < ke_tol * binding)
      break;
  }
  particles = sys.particles();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.v[i].setZero();
    particles.w[i].setZero();
  }
  return 2.0 * sys.contacts().n_touching() / static_cast<double>(particles.n_alive());
}

RubblePile build_rubble_pile(const PileShape &shape, const RubblePileSettings &s) {
  const auto start = std::chrono::steady_clock::now();
  if (!(shape.volume > 0))
    throw InputError("DEM: the body volume must be > 0");
  if (!(s.size_ratio >= 1))
    throw InputError("DEM/Size ratio must be >= 1");
  if (s.minimum_radius <= 0 && s.particle_count < 10)
    throw InputError("DEM/Particle count must be >= 10 (or give Minimum radius (m))");
  if (!(s.bulk_density > 0))
    throw InputError("DEM: bulk density must be > 0");
  s.material.validate(false);

  RubblePile pile;
  const double guess_packing = 0.6;
  pile.minimum_radius =
      s.minimum_radius > 0
          ? s.minimum_radius
          : SizeDistribution::minimum_radius_for_count(s.particle_count, shape.volume,
                                                       guess_packing, s.size_ratio, s.size_index);
  const SizeDistribution sizes{pile.minimum_radius, s.size_ratio, s.size_index};
  const double rmax = sizes.maximum_radius();

  // Enough particles for a settled sphere (packing <= 0.64) that encloses the shape with a
  // margin of 1.5 largest radii.
  const double R_needed = shape.bounding_radius() + 1.5 * rmax;
  const double volume_needed = 0.64 * four_thirds_pi * std::pow(R_needed, 3);
  Random rng(s.seed);
  std::vector<double> radii;
  double volume = 0;
  while (volume < volume_needed) {
    const double r = sizes.sample(rng.uniform());
    radii.push_back(r);
    volume += four_thirds_pi * r * r * r;
  }
  const double R0 = std::cbrt(volume / (s.initial_packing * four_thirds_pi));
  {
    std::ostringstream m;
    m << "rubble pile: r_min = " << pile.minimum_radius << " m, r_max = " << rmax << " m, "
      << radii.size() << " particles for the settling sphere (R0 = " << R0 << " m)";
    say(s.log, m.str());
  }
  Particles p = random_loose_packing(radii, R0, rng);
  sort_spatially(p, 2 * rmax);
  const double rho_p0 = s.bulk_density / guess_packing;
  p.set_density(rho_p0);
  pile.settling_particles = static_cast<unsigned>(p.size());

  // Settling scales: the sphere's own overburden pressure (its bulk density ~ rho_p0 * 0.6).
  ContactScaleInputs csi;
  csi.bulk_density = s.bulk_density;
  csi.body_volume = volume / guess_packing;
  csi.max_overlap = s.max_overlap;
  csi.steps_per_contact = s.steps_per_contact;
  csi.normal_restitution = s.settling_restitution;
  csi.G = s.gravity.G;
  const ContactScales settle_scales = contact_scales(p, csi);
  ContactParameters settling = s.material;
  settling.normal_stiffness = settle_scales.normal_stiffness;
  settling.static_friction = s.settling_friction;
  settling.rolling_friction = 0;
  settling.twisting_friction = 0;
  settling.cohesion = 0;
  settling.normal_restitution = s.settling_restitution;
  settling.tangential_restitution = s.settling_restitution;
  const double tff = free_fall_time(s.gravity.G, rho_p0 * s.initial_packing);
  settle(p, settling, s.gravity, s.gravity_refresh, settle_scales.time_step, s.settling_time * tff,
         1.0 / tff, 1e-6, s.log);

  // Interior of the settled sphere: packing fraction and contact number.
  {
    const Vec3 c = centre_of_mass(p);
    double Rp = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      Rp = std::max(Rp, (p.x[i] - c).norm());
    const double Rin = 0.6 * Rp;
    IntegratorSettings is;
    is.time_step = settle_scales.time_step;
    is.gravity.method = GravityMethod::none;
    DemSystem probe(p, settling, is);
    const auto nc = contact_numbers(probe.contacts(), p.size());
    double vin = 0, ncin = 0;
    unsigned nin = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if ((p.x[i] - c).norm() < Rin) {
        vin += four_thirds_pi * std::pow(p.radius[i], 3);
        ncin += nc[i];
        ++nin;
      }
    pile.sphere_packing_fraction = vin / (four_thirds_pi * Rin * Rin * Rin);
    pile.sphere_contact_number = nin ? ncin / nin : 0;
    std::ostringstream m;
    m << "settled sphere: radius " << Rp << " m, interior packing " << pile.sphere_packing_fraction
      << ", interior contact number " << pile.sphere_contact_number;
    say(s.log, m.str());
  }

  // Carve.
  const Vec3 c = centre_of_mass(p);
  std::vector<std::uint8_t> keep(p.size(), 0);
  const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long long i = 0; i < n; ++i)
    keep[i] = shape.contains(p.x[i] - c);
  Particles body;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (keep[i])
      body.add(p.x[i] - c, Vec3::Zero(), p.radius[i], 0.0);
  if (body.size() < 2)
    throw ComputationError("DEM: carving left fewer than two particles");
  sort_spatially(body, 2 * rmax); // the settled order, once more (the sphere has collapsed)
  pile.particle_density = s.bulk_density * shape.volume / body.total_volume();
  body.set_density(pile.particle_density);

  // Onto the pile's own principal axes (x least moment, z greatest), signs closest to the
  // shape's axes.
  {
    std::vector<std::uint8_t> all(body.size(), 1);
    const Clump cl = clump_properties(body, all);
    Mat3 axes = cl.principal_axes;
    for (int k = 0; k < 2; ++k)
      if (axes(k, k) < 0)
        axes.col(k) *= -1;
    axes.col(2) = axes.col(0).cross(axes.col(1));
    for (std::size_t i = 0; i < body.size(); ++i)
      body.x[i] = axes.transpose() * (body.x[i] - cl.centre_of_mass);
  }

  // Re-settle the carved body with the material's friction.
  ContactScaleInputs bi = csi;
  bi.body_volume = shape.volume;
  bi.normal_restitution = s.material.normal_restitution;
  bi.cohesion = s.material.cohesion;
  bi.shape_parameter = s.material.shape_parameter;
  pile.scales = contact_scales(body, bi);
  ContactParameters resettle = s.material;
  resettle.normal_stiffness = pile.scales.normal_stiffness;
  resettle.normal_restitution = s.settling_restitution;
  resettle.tangential_restitution = s.settling_restitution;
  const double tff_body = free_fall_time(s.gravity.G, s.bulk_density);
  pile.mean_contact_number =
      settle(body, resettle, s.gravity, s.gravity_refresh, pile.scales.time_step,
             s.resettling_time * tff_body, 1.0 / tff_body, 1e-7, s.log);
  const Vec3 c2 = centre_of_mass(body);
  for (auto &x : body.x)
    x -= c2;
  pile.packing_fraction = body.total_volume() / shape.volume;
  pile.particles = std::move(body);
  pile.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream m;
  m << "carved body: " << pile.particles.size() << " particles, packing " << pile.packing_fraction
    << ", mean contact number " << pile.mean_contact_number << ", particle density "
    << pile.particle_density << " kg/m3, dt " << pile.scales.time_step << " s";
  say(s.log, m.str());
  return pile;
}

} // namespace roche::dem
