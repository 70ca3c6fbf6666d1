#include "dem/checkpoint.h"

#include "base/errors.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <type_traits>

namespace roche::dem {

namespace {
constexpr char magic[] = "roche-dem-checkpoint 1\n";
constexpr char end_marker[] = "end of checkpoint";
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as doubles");

/// Appends plain values to a byte buffer.
class Writer {
public:
  template <class T>
  void put(const T &v) {
    static_assert(std::is_arithmetic_v<T>, "plain numbers only");
    raw(&v, sizeof(T));
  }
  void flag(bool b) { put<std::uint8_t>(b ? 1 : 0); }
  void vec3(const Vec3 &v) { raw(v.data(), sizeof(Vec3)); }
  void text(const std::string &s) {
    put<std::uint64_t>(s.size());
    raw(s.data(), s.size());
  }
  template <class T>
  void array(const std::vector<T> &v) {
    put<std::uint64_t>(v.size());
    raw(v.data(), v.size() * sizeof(T));
  }
  const std::string &bytes() const { return buf_; }

private:
  void raw(const void *p, std::size_t n) { buf_.append(static_cast<const char *>(p), n); }
  std::string buf_;
};

/// Reads them back; every read checks that the bytes are there.
class Reader {
public:
  Reader(std::string bytes, std::string file)
      : buf_(std::move(bytes))
      , file_(std::move(file)) {}
  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T>, "plain numbers only");
    T v;
    raw(&v, sizeof(T));
    return v;
  }
  bool flag() {
    const auto b = get<std::uint8_t>();
    if (b > 1)
      malformed();
    return b == 1;
  }
  Vec3 vec3() {
    Vec3 v;
    raw(v.data(), sizeof(Vec3));
    return v;
  }
  std::string text() {
    std::string s(count(1), '\0');
    raw(s.data(), s.size());
    return s;
  }
  template <class T>
  std::vector<T> array() {
    std::vector<T> v(count(sizeof(T)));
    raw(v.data(), v.size() * sizeof(T));
    return v;
  }
  /// A count of elements of `size` bytes, no more than the bytes left could hold (a corrupt
  /// count must not allocate gigabytes).
  std::size_t count(std::size_t size) {
    const auto n = get<std::uint64_t>();
    if (n > (buf_.size() - pos_) / size)
      truncated();
    return static_cast<std::size_t>(n);
  }
  bool at_end() const { return pos_ == buf_.size(); }
  [[noreturn]] void truncated() const {
    throw InputError("DEM: the checkpoint " + file_ + " is truncated or malformed");
  }
  [[noreturn]] void malformed() const { truncated(); }

private:
  void raw(void *p, std::size_t n) {
    if (n > buf_.size() - pos_)
      truncated();
    if (n > 0)
      std::memcpy(p, buf_.data() + pos_, n);
    pos_ += n;
  }
  std::string buf_;
  std::string file_;
  std::size_t pos_ = 0;
};

void put_particles(Writer &w, const Particles &p) {
  w.array(p.x);
  w.array(p.v);
  w.array(p.w);
  w.array(p.radius);
  w.array(p.mass);
  w.array(p.inertia);
  w.array(p.alive);
}

Particles get_particles(Reader &r) {
  Particles p;
  p.x = r.array<Vec3>();
  p.v = r.array<Vec3>();
  p.w = r.array<Vec3>();
  p.radius = r.array<double>();
  p.mass = r.array<double>();
  p.inertia = r.array<double>();
  p.alive = r.array<std::uint8_t>();
  const std::size_t n = p.x.size();
  if (n == 0 || p.v.size() != n || p.w.size() != n || p.radius.size() != n || p.mass.size() != n ||
      p.inertia.size() != n || p.alive.size() != n)
    r.malformed();
  return p;
}

void put_contacts(Writer &w, const ContactList::State &c) {
  w.flag(c.built);
  w.put<std::uint64_t>(c.pairs.size());
  for (std::size_t k = 0; k < c.pairs.size(); ++k) {
    w.put(c.pairs[k].first);
    w.put(c.pairs[k].second);
    const auto &s = c.states[k];
    w.vec3(s.tangential);
    w.vec3(s.rolling);
    w.put(s.twisting);
    w.put(c.overlaps[k]);
  }
  w.array(c.x_at_build);
  w.array(c.include_at_build);
  w.put<std::uint64_t>(c.n_rebuilds);
}

ContactList::State get_contacts(Reader &r) {
  ContactList::State c;
  c.built = r.flag();
  const std::size_t n = r.count(2 * sizeof(std::uint32_t) + 8 * sizeof(double));
  c.pairs.resize(n);
  c.states.resize(n);
  c.overlaps.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    c.pairs[k].first = r.get<std::uint32_t>();
    c.pairs[k].second = r.get<std::uint32_t>();
    auto &s = c.states[k];
    s.tangential = r.vec3();
    s.rolling = r.vec3();
    s.twisting = r.get<double>();
    c.overlaps[k] = r.get<double>();
  }
  c.x_at_build = r.array<Vec3>();
  c.include_at_build = r.array<std::uint8_t>();
  c.n_rebuilds = r.get<std::uint64_t>();
  return c;
}

void put_frame(Writer &w, const OrbitFrame &f) {
  w.flag(f.has_primary);
  w.put(f.GM);
  w.put(f.primary_radius);
  w.put(f.distance);
  w.put(f.omega);
}

OrbitFrame get_frame(Reader &r) {
  OrbitFrame f;
  f.has_primary = r.flag();
  f.GM = r.get<double>();
  f.primary_radius = r.get<double>();
  f.distance = r.get<double>();
  f.omega = r.get<double>();
  return f;
}

void put_profile(Writer &w, const StepProfile &p) {
  for (double v :
       {p.neighbours, p.contacts, p.gather, p.gravity_build, p.gravity_walk, p.integration})
    w.put(v);
  w.put(p.steps);
  w.put(p.gravity_evaluations);
  w.put(p.rebuilds);
}

StepProfile get_profile(Reader &r) {
  StepProfile p;
  for (double *v :
       {&p.neighbours, &p.contacts, &p.gather, &p.gravity_build, &p.gravity_walk, &p.integration})
    *v = r.get<double>();
  p.steps = r.get<std::uint64_t>();
  p.gravity_evaluations = r.get<std::uint64_t>();
  p.rebuilds = r.get<std::uint64_t>();
  return p;
}

void put_system(Writer &w, const DemSystem::State &s) {
  put_particles(w, s.particles);
  put_contacts(w, s.contacts);
  put_frame(w, s.frame);
  w.put(s.time_step);
  w.put(s.skin);
  w.array(s.gravity);
  w.array(s.acc);
  w.array(s.alpha);
  w.put(s.time);
  w.put(s.steps);
  w.put(s.since_gravity);
  w.put<std::uint64_t>(s.removed);
  w.put(s.removed_mass);
  put_profile(w, s.profile);
}

DemSystem::State get_system(Reader &r) {
  DemSystem::State s;
  s.particles = get_particles(r);
  s.contacts = get_contacts(r);
  s.frame = get_frame(r);
  s.time_step = r.get<double>();
  s.skin = r.get<double>();
  s.gravity = r.array<Vec3>();
  s.acc = r.array<Vec3>();
  s.alpha = r.array<Vec3>();
  s.time = r.get<double>();
  s.steps = r.get<std::uint64_t>();
  s.since_gravity = r.get<std::uint64_t>();
  s.removed = static_cast<std::size_t>(r.get<std::uint64_t>());
  s.removed_mass = r.get<double>();
  s.profile = get_profile(r);
  // What DemSystem::restore() needs, checked here so that the error names the file.
  const std::size_t n = s.particles.size();
  const auto &c = s.contacts;
  if (s.gravity.size() != n || s.acc.size() != n || s.alpha.size() != n ||
      (c.built && (c.x_at_build.size() != n || c.include_at_build.size() != n)) ||
      !(s.time_step > 0) || !(s.skin > 0))
    r.malformed();
  for (const auto &pr : c.pairs)
    if (pr.first >= n || pr.second >= n || pr.first >= pr.second)
      r.malformed();
  return s;
}

void put_record(Writer &w, const OrbitRecord &o) {
  w.put(o.orbit);
  w.put(o.time);
  w.put(o.distance);
  w.put(o.period);
  w.put(o.steps);
  w.put(o.bound_mass);
  w.put(o.lost_mass);
  w.put(o.n_bound);
  w.put(o.n_removed);
  w.put(o.mean_contact_number);
  w.vec3(o.moments);
  w.put(o.max_moment_change);
  w.flag(o.event);
  w.put(o.quiet);
  w.flag(o.shrink);
  w.put(o.wall);
}

OrbitRecord get_record(Reader &r) {
  OrbitRecord o;
  o.orbit = r.get<unsigned>();
  o.time = r.get<double>();
  o.distance = r.get<double>();
  o.period = r.get<double>();
  o.steps = r.get<unsigned>();
  o.bound_mass = r.get<double>();
  o.lost_mass = r.get<double>();
  o.n_bound = r.get<unsigned>();
  o.n_removed = r.get<unsigned>();
  o.mean_contact_number = r.get<double>();
  o.moments = r.vec3();
  o.max_moment_change = r.get<double>();
  o.event = r.flag();
  o.quiet = r.get<unsigned>();
  o.shrink = r.flag();
  o.wall = r.get<double>();
  return o;
}

void put_protocol(Writer &w, const ProtocolState &s) {
  w.flag(s.started);
  w.put(s.orbit);
  w.put(s.distance);
  w.flag(s.shrink);
  w.flag(s.holding);
  w.put(s.quiet);
  w.vec3(s.prev_moments);
  w.put(s.prev_bound);
  w.array(s.prev_member);
  const auto &res = s.result;
  w.put<std::uint64_t>(res.records.size());
  for (const auto &o : res.records)
    put_record(w, o);
  w.put(res.initial_mass);
  w.put(res.initial_particles);
  w.put(res.initial_contact_number);
  w.put(res.d_first_loss);
  w.put(res.t_first_loss);
  w.put(res.d_half_mass);
  w.put(res.t_half_mass);
  w.array(res.first_loss_angles);
  w.array(res.first_loss_positions);
  w.put(res.first_loss_region_angle[0]);
  w.put(res.first_loss_region_angle[1]);
  w.text(to_string(res.stop_reason));
  w.put(res.wall);
}

ProtocolState get_protocol(Reader &r) {
  ProtocolState s;
  s.started = r.flag();
  s.orbit = r.get<unsigned>();
  s.distance = r.get<double>();
  s.shrink = r.flag();
  s.holding = r.flag();
  s.quiet = r.get<unsigned>();
  s.prev_moments = r.vec3();
  s.prev_bound = r.get<unsigned>();
  s.prev_member = r.array<std::uint8_t>();
  auto &res = s.result;
  res.records.resize(r.count(sizeof(double)));
  for (auto &o : res.records)
    o = get_record(r);
  res.initial_mass = r.get<double>();
  res.initial_particles = r.get<unsigned>();
  res.initial_contact_number = r.get<double>();
  res.d_first_loss = r.get<double>();
  res.t_first_loss = r.get<double>();
  res.d_half_mass = r.get<double>();
  res.t_half_mass = r.get<double>();
  res.first_loss_angles = r.array<double>();
  res.first_loss_positions = r.array<Vec3>();
  res.first_loss_region_angle[0] = r.get<double>();
  res.first_loss_region_angle[1] = r.get<double>();
  if (!stop_reason_from_string(r.text(), res.stop_reason))
    r.malformed();
  res.wall = r.get<double>();
  if (res.records.size() != s.orbit)
    r.malformed();
  return s;
}

void put_pile(Writer &w, const RubblePile &p) {
  w.put(p.minimum_radius);
  w.put(p.particle_density);
  w.put(p.packing_fraction);
  w.put(p.mean_contact_number);
  w.put(p.settling_particles);
  w.put(p.sphere_packing_fraction);
  w.put(p.sphere_contact_number);
  w.put(p.build_seconds);
  const auto &c = p.scales;
  for (double v :
       {c.central_pressure, c.reference_force, c.normal_stiffness, c.contact_duration, c.time_step})
    w.put(v);
}

RubblePile get_pile(Reader &r) {
  RubblePile p;
  p.minimum_radius = r.get<double>();
  p.particle_density = r.get<double>();
  p.packing_fraction = r.get<double>();
  p.mean_contact_number = r.get<double>();
  p.settling_particles = r.get<unsigned>();
  p.sphere_packing_fraction = r.get<double>();
  p.sphere_contact_number = r.get<double>();
  p.build_seconds = r.get<double>();
  auto &c = p.scales;
  for (double *v : {&c.central_pressure, &c.reference_force, &c.normal_stiffness,
                    &c.contact_duration, &c.time_step})
    *v = r.get<double>();
  return p;
}

std::vector<std::string> fields(const std::string &key) {
  std::vector<std::string> out;
  std::istringstream in(key);
  for (std::string f; in >> f;)
    out.push_back(f);
  return out;
}
} // namespace

void write_checkpoint(const std::filesystem::path &file, const Checkpoint &c) {
  Writer w;
  for (const char *p = magic; *p; ++p)
    w.put(*p);
  w.text(c.key);
  put_pile(w, c.pile);
  put_system(w, c.system);
  put_protocol(w, c.protocol);
  w.put<std::uint64_t>(c.segments.size());
  for (const auto &s : c.segments) {
    w.put(s.wall);
    w.put(s.orbits);
  }
  w.text(end_marker);
  // Next to the target, then renamed: a kill while writing leaves the previous checkpoint.
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    out.flush();
    if (!out)
      throw InputError("DEM: cannot write the checkpoint " + tmp);
  }
  std::filesystem::rename(tmp, file);
}

Checkpoint read_checkpoint(const std::filesystem::path &file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError("DEM: cannot read the checkpoint " + file.string());
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t m = sizeof(magic) - 1;
  if (bytes.compare(0, m, magic) != 0)
    throw InputError("DEM: " + file.string() + " is not a DEM checkpoint (or of another version)");
  Reader r(bytes.substr(m), file.string());
  Checkpoint c;
  c.key = r.text();
  c.pile = get_pile(r);
  c.system = get_system(r);
  c.protocol = get_protocol(r);
  c.segments.resize(r.count(sizeof(double) + sizeof(unsigned)));
  for (auto &s : c.segments) {
    s.wall = r.get<double>();
    s.orbits = r.get<unsigned>();
  }
  if (r.text() != end_marker || !r.at_end())
    r.malformed();
  if (c.protocol.started && c.protocol.prev_member.size() != c.system.particles.size())
    r.malformed();
  return c;
}

std::string checkpoint_key(const std::string &pile_key, const ProtocolSettings &p,
                           const IntegratorSettings &i) {
  std::ostringstream k;
  k.precision(17);
  k << pile_key << " GM=" << p.GM << " R1=" << p.primary_radius << " G=" << p.G
    << " d0=" << p.start_distance << " d_end=" << p.end_distance
    << " d_switch=" << p.switch_distance << " step_above=" << p.step_above
    << " step_below=" << p.step_below << " hold=" << p.hold_orbits
    << " moment_change=" << p.inertia_change << " lost_fraction=" << p.stop_lost_fraction
    << " linking=" << p.linking_factor << " loss_checks=" << p.loss_checks_per_orbit
    << " stop_at_first_loss=" << p.stop_at_first_loss
    << " run_gravity=" << to_string(i.gravity.method) << "/" << i.gravity.opening_angle << "/"
    << i.gravity.multipole_order << "/" << i.gravity.group_size << "/" << i.gravity.G
    << " gravity_refresh=" << i.gravity_refresh << " collision_radius=" << i.collision_radius
    << " skin=" << i.skin << " drag=" << i.drag_rate;
  std::string out = k.str();
  for (auto &ch : out)
    if (ch == '\n')
      ch = ' ';
  return out;
}

std::string key_mismatch(const std::string &in_checkpoint, const std::string &here) {
  if (in_checkpoint == here)
    return "";
  const auto a = fields(in_checkpoint), b = fields(here);
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k])
    ++k;
  if (k == a.size() && k == b.size())
    return "the keys differ in spacing only";
  const std::string there = k < a.size() ? a[k] : "(nothing)";
  const std::string now = k < b.size() ? b[k] : "(nothing)";
  return there + " in the checkpoint, " + now + " here";
}

} // namespace roche::dem
