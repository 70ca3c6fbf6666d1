#include "dem/pile_io.h"

#include "base/errors.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace roche::dem {

namespace {
constexpr const char *magic = "roche-dem-pile 1";
}

std::string pile_key(const RubblePileSettings &s, const std::string &shape) {
  std::ostringstream k;
  k.precision(17);
  const auto &m = s.material;
  k << "shape=" << shape << " count=" << s.particle_count << " rmin=" << s.minimum_radius
    << " ratio=" << s.size_ratio << " index=" << s.size_index << " rho=" << s.bulk_density
    << " seed=" << s.seed << " en=" << m.normal_restitution << " et=" << m.tangential_restitution
    << " mus=" << m.static_friction << " mur=" << m.rolling_friction
    << " mut=" << m.twisting_friction << " beta=" << m.shape_parameter << " c=" << m.cohesion
    << " overlap=" << s.max_overlap << " steps=" << s.steps_per_contact
    << " gravity=" << to_string(s.gravity.method) << "/" << s.gravity.opening_angle << "/"
    << s.gravity.multipole_order << "/" << s.gravity.group_size << " refresh=" << s.gravity_refresh
    << " packing=" << s.initial_packing << " settle=" << s.settling_friction << "/"
    << s.settling_restitution << "/" << s.settling_time << "/" << s.resettling_time;
  std::string out = k.str();
  for (auto &ch : out)
    if (ch == '\n')
      ch = ' ';
  return out;
}

std::optional<RubblePile> read_matching_pile(const std::filesystem::path &file,
                                             const std::string &key) {
  if (!std::filesystem::exists(file))
    return std::nullopt;
  std::string found;
  RubblePile pile = read_pile(file, &found);
  if (found != key)
    return std::nullopt;
  return pile;
}

void write_pile(const std::filesystem::path &file, const RubblePile &pile, const std::string &key) {
  std::ostringstream s;
  s.precision(17);
  s << magic << "\n" << key << "\n";
  s << pile.minimum_radius << " " << pile.particle_density << " " << pile.packing_fraction << " "
    << pile.mean_contact_number << " " << pile.settling_particles << " "
    << pile.sphere_packing_fraction << " " << pile.sphere_contact_number << " "
    << pile.build_seconds << "\n";
  const auto &c = pile.scales;
  s << c.central_pressure << " " << c.reference_force << " " << c.normal_stiffness << " "
    << c.contact_duration << " " << c.time_step << "\n";
  const auto &p = pile.particles;
  s << p.size() << "\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << p.x[i][0] << " " << p.x[i][1] << " " << p.x[i][2] << " " << p.v[i][0] << " " << p.v[i][1]
      << " " << p.v[i][2] << " " << p.w[i][0] << " " << p.w[i][1] << " " << p.w[i][2] << " "
      << p.radius[i] << " " << p.mass[i] << " " << p.inertia[i] << " " << int(p.alive[i]) << "\n";
  // Write next to the target and rename: a reader never sees half a pile.
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << s.str();
    if (!out)
      throw InputError("DEM: cannot write the pile file " + tmp);
  }
  std::filesystem::rename(tmp, file);
}

RubblePile read_pile(const std::filesystem::path &file, std::string *key) {
  std::ifstream in(file);
  if (!in)
    throw InputError("DEM: cannot read the pile file " + file.string());
  std::string line;
  std::getline(in, line);
  if (line != magic)
    throw InputError("DEM: " + file.string() + " is not a DEM pile file");
  std::getline(in, line);
  if (key)
    *key = line;
  RubblePile pile;
  auto &c = pile.scales;
  std::size_t n = 0;
  in >> pile.minimum_radius >> pile.particle_density >> pile.packing_fraction >>
      pile.mean_contact_number >> pile.settling_particles >> pile.sphere_packing_fraction >>
      pile.sphere_contact_number >> pile.build_seconds;
  in >> c.central_pressure >> c.reference_force >> c.normal_stiffness >> c.contact_duration >>
      c.time_step;
  in >> n;
  if (in && !(pile.minimum_radius > 0 && pile.particle_density > 0 && c.normal_stiffness > 0 &&
              c.time_step > 0))
    throw InputError("DEM: the pile file " + file.string() +
                     " is malformed: its minimum radius, particle density, stiffness and time "
                     "step must be positive");
  auto &p = pile.particles;
  for (std::size_t i = 0; i < n && in; ++i) {
    Vec3 x, v, w;
    double r, m, I;
    int alive;
    in >> x[0] >> x[1] >> x[2] >> v[0] >> v[1] >> v[2] >> w[0] >> w[1] >> w[2] >> r >> m >> I >>
        alive;
    if (!in)
      break;
    // A pile whose key matches is used as it is: a particle without size or mass would divide
    // by zero in the contact law (found by fuzzing, docs/developing.md#fuzzing).
    if (!(r > 0) || !(m > 0) || !(I > 0) || (alive != 0 && alive != 1))
      throw InputError("DEM: the pile file " + file.string() + " is malformed: particle " +
                       std::to_string(i + 1) + " has radius " + std::to_string(r) + ", mass " +
                       std::to_string(m) + ", inertia " + std::to_string(I) + ", alive " +
                       std::to_string(alive));
    p.add(x, v, r, m);
    p.w.back() = w;
    p.inertia.back() = I;
    p.alive.back() = static_cast<std::uint8_t>(alive);
  }
  if (!in || p.size() != n || n < 2)
    throw InputError("DEM: the pile file " + file.string() + " is truncated or malformed");
  return pile;
}

} // namespace roche::dem
