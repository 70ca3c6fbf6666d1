#include "dem/checkpoint.h"

#include "base/binary_archive.h"
#include "base/errors.h"
#include "base/printable.h"

#include <map>
#include <sstream>
#include <type_traits>

namespace roche::dem {

namespace {
constexpr const char *kind = "dem-checkpoint";
constexpr std::uint32_t kind_version = 1;
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are stored as doubles");

// One description of the layout, walked in both directions: `Save` puts each field into the
// archive, `Load` gets it back (so writing and reading cannot drift apart). Lists of structs are
// stored as one column per member.
class Save {
public:
  explicit Save(ArchiveWriter &w)
      : w_(w) {}
  template <class T>
  void value(const std::string &name, const T &v) {
    if constexpr (std::is_same_v<T, Vec3>)
      w_.put_array<double>(name, v.data(), 3);
    else
      w_.put(name, v);
  }
  void text(const std::string &name, const std::string &v) { w_.put_string(name, v); }
  void stop_reason(const std::string &name, StopReason v) { w_.put_string(name, to_string(v)); }
  template <class T>
  void array(const std::string &name, const std::vector<T> &v) {
    if constexpr (std::is_same_v<T, Vec3>)
      w_.put_array<double>(name, v.empty() ? nullptr : v.data()->data(), 3 * v.size());
    else
      w_.put_array(name, v);
  }
  /// Member `member(element)` of every element of `list`.
  template <class List, class Member>
  void column(const std::string &name, const List &list, Member member) {
    using T = std::decay_t<decltype(member(list.front()))>;
    std::vector<std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>> values;
    values.reserve(list.size());
    for (const auto &e : list)
      values.push_back(member(e));
    array(name, values);
  }

private:
  ArchiveWriter &w_;
};

class Load {
public:
  explicit Load(const ArchiveReader &r)
      : r_(r) {}
  template <class T>
  void value(const std::string &name, T &v) {
    if constexpr (std::is_same_v<T, Vec3>)
      r_.get_array<double>(name, v.data(), 3);
    else if constexpr (std::is_same_v<T, bool>)
      v = r_.get_flag(name);
    else
      v = r_.get<T>(name);
  }
  void text(const std::string &name, std::string &v) { v = r_.get_string(name); }
  void stop_reason(const std::string &name, StopReason &v) {
    if (!stop_reason_from_string(r_.get_string(name), v))
      r_.malformed("section '" + name + "' names no known stop reason");
  }
  template <class T>
  void array(const std::string &name, std::vector<T> &v) {
    if constexpr (std::is_same_v<T, Vec3>) {
      const auto d = r_.get_array<double>(name);
      if (d.size() % 3 != 0)
        r_.malformed("section '" + name + "' is not a list of vectors");
      v.resize(d.size() / 3);
      for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    } else {
      v = r_.get_array<T>(name);
    }
  }
  /// The list takes the column's length; every column of one list must have the same.
  template <class List, class Member>
  void column(const std::string &name, List &list, Member member) {
    using T = std::decay_t<decltype(member(list.front()))>;
    std::vector<std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>> values;
    array(name, values);
    if (lengths_.count(&list) && lengths_[&list] != values.size())
      r_.malformed("the columns of '" + name + "' have different lengths");
    lengths_[&list] = values.size();
    list.resize(values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
      member(list[i]) = static_cast<T>(values[i]);
  }
  [[noreturn]] void malformed(const std::string &what) const { r_.malformed(what); }

private:
  const ArchiveReader &r_;
  std::map<const void *, std::size_t> lengths_;
};

template <class A, class P>
void visit_particles(A &a, P &p) {
  a.array("particles/x", p.x);
  a.array("particles/v", p.v);
  a.array("particles/w", p.w);
  a.array("particles/radius", p.radius);
  a.array("particles/mass", p.mass);
  a.array("particles/inertia", p.inertia);
  a.array("particles/alive", p.alive);
}

template <class A, class C>
void visit_contacts(A &a, C &c) {
  a.value("contacts/built", c.built);
  a.column(
      "contacts/first", c.pairs, [](auto &pr) -> auto & { return pr.first; });
  a.column(
      "contacts/second", c.pairs, [](auto &pr) -> auto & { return pr.second; });
  a.column(
      "contacts/tangential", c.states, [](auto &s) -> auto & { return s.tangential; });
  a.column(
      "contacts/rolling", c.states, [](auto &s) -> auto & { return s.rolling; });
  a.column(
      "contacts/twisting", c.states, [](auto &s) -> auto & { return s.twisting; });
  a.array("contacts/overlaps", c.overlaps);
  a.array("contacts/x_at_build", c.x_at_build);
  a.array("contacts/include_at_build", c.include_at_build);
  a.value("contacts/n_rebuilds", c.n_rebuilds);
}

template <class A, class S>
void visit_system(A &a, S &s) {
  visit_particles(a, s.particles);
  visit_contacts(a, s.contacts);
  a.value("frame/has_primary", s.frame.has_primary);
  a.value("frame/GM", s.frame.GM);
  a.value("frame/primary_radius", s.frame.primary_radius);
  a.value("frame/distance", s.frame.distance);
  a.value("frame/omega", s.frame.omega);
  a.value("system/time_step", s.time_step);
  a.value("system/skin", s.skin);
  a.array("system/gravity", s.gravity);
  a.array("system/acc", s.acc);
  a.array("system/alpha", s.alpha);
  a.value("system/time", s.time);
  a.value("system/steps", s.steps);
  a.value("system/since_gravity", s.since_gravity);
  a.value("system/removed", s.removed);
  a.value("system/removed_mass", s.removed_mass);
  auto &p = s.profile;
  a.value("profile/neighbours", p.neighbours);
  a.value("profile/contacts", p.contacts);
  a.value("profile/gather", p.gather);
  a.value("profile/gravity_build", p.gravity_build);
  a.value("profile/gravity_walk", p.gravity_walk);
  a.value("profile/integration", p.integration);
  a.value("profile/steps", p.steps);
  a.value("profile/gravity_evaluations", p.gravity_evaluations);
  a.value("profile/rebuilds", p.rebuilds);
}

template <class A, class R>
void visit_records(A &a, R &r) {
#define ROCHE_RECORD_COLUMN(member)                                                                \
  a.column(                                                                                        \
      "records/" #member, r, [](auto &o) -> auto & { return o.member; })
  ROCHE_RECORD_COLUMN(orbit);
  ROCHE_RECORD_COLUMN(time);
  ROCHE_RECORD_COLUMN(distance);
  ROCHE_RECORD_COLUMN(period);
  ROCHE_RECORD_COLUMN(steps);
  ROCHE_RECORD_COLUMN(bound_mass);
  ROCHE_RECORD_COLUMN(lost_mass);
  ROCHE_RECORD_COLUMN(n_bound);
  ROCHE_RECORD_COLUMN(n_removed);
  ROCHE_RECORD_COLUMN(mean_contact_number);
  ROCHE_RECORD_COLUMN(moments);
  ROCHE_RECORD_COLUMN(max_moment_change);
  ROCHE_RECORD_COLUMN(event);
  ROCHE_RECORD_COLUMN(quiet);
  ROCHE_RECORD_COLUMN(shrink);
  ROCHE_RECORD_COLUMN(wall);
#undef ROCHE_RECORD_COLUMN
}

template <class A, class S>
void visit_protocol(A &a, S &s) {
  a.value("protocol/started", s.started);
  a.value("protocol/orbit", s.orbit);
  a.value("protocol/distance", s.distance);
  a.value("protocol/shrink", s.shrink);
  a.value("protocol/holding", s.holding);
  a.value("protocol/quiet", s.quiet);
  a.value("protocol/prev_moments", s.prev_moments);
  a.value("protocol/prev_bound", s.prev_bound);
  a.array("protocol/prev_member", s.prev_member);
  auto &res = s.result;
  visit_records(a, res.records);
  a.value("result/initial_mass", res.initial_mass);
  a.value("result/initial_particles", res.initial_particles);
  a.value("result/initial_contact_number", res.initial_contact_number);
  a.value("result/d_first_loss", res.d_first_loss);
  a.value("result/t_first_loss", res.t_first_loss);
  a.value("result/d_half_mass", res.d_half_mass);
  a.value("result/t_half_mass", res.t_half_mass);
  a.array("result/first_loss_angles", res.first_loss_angles);
  a.array("result/first_loss_positions", res.first_loss_positions);
  a.value("result/first_loss_region_angle_0", res.first_loss_region_angle[0]);
  a.value("result/first_loss_region_angle_1", res.first_loss_region_angle[1]);
  a.stop_reason("result/stop_reason", res.stop_reason);
  a.value("result/wall", res.wall);
}

template <class A, class P>
void visit_pile(A &a, P &p) {
  a.value("pile/minimum_radius", p.minimum_radius);
  a.value("pile/particle_density", p.particle_density);
  a.value("pile/packing_fraction", p.packing_fraction);
  a.value("pile/mean_contact_number", p.mean_contact_number);
  a.value("pile/settling_particles", p.settling_particles);
  a.value("pile/sphere_packing_fraction", p.sphere_packing_fraction);
  a.value("pile/sphere_contact_number", p.sphere_contact_number);
  a.value("pile/build_seconds", p.build_seconds);
  a.value("pile/central_pressure", p.scales.central_pressure);
  a.value("pile/reference_force", p.scales.reference_force);
  a.value("pile/normal_stiffness", p.scales.normal_stiffness);
  a.value("pile/contact_duration", p.scales.contact_duration);
  a.value("pile/time_step", p.scales.time_step);
}

template <class A, class C>
void visit_checkpoint(A &a, C &c) {
  a.text("physics_key", c.key);
  visit_pile(a, c.pile);
  visit_system(a, c.system);
  visit_protocol(a, c.protocol);
  a.column(
      "segments/wall", c.segments, [](auto &g) -> auto & { return g.wall; });
  a.column(
      "segments/orbits", c.segments, [](auto &g) -> auto & { return g.orbits; });
}

/// What DemSystem::restore() and OrbitProtocol::restore() need, checked here so that the
/// error names the file.
void check_consistent(const Checkpoint &c, const Load &load) {
  const auto &s = c.system;
  const auto &p = s.particles;
  const std::size_t n = p.x.size();
  if (n == 0 || p.v.size() != n || p.w.size() != n || p.radius.size() != n || p.mass.size() != n ||
      p.inertia.size() != n || p.alive.size() != n)
    load.malformed("the particle arrays differ in length");
  const auto &ct = s.contacts;
  if (s.gravity.size() != n || s.acc.size() != n || s.alpha.size() != n ||
      (ct.built && (ct.x_at_build.size() != n || ct.include_at_build.size() != n)) ||
      ct.pairs.size() != ct.states.size() || ct.pairs.size() != ct.overlaps.size() ||
      !(s.time_step > 0) || !(s.skin > 0))
    load.malformed("the system state is inconsistent");
  for (const auto &pr : ct.pairs)
    if (pr.first >= n || pr.second >= n || pr.first >= pr.second)
      load.malformed("a contact names a particle that does not exist");
  if (c.protocol.result.records.size() != c.protocol.orbit ||
      (c.protocol.started && c.protocol.prev_member.size() != n))
    load.malformed("the protocol state is inconsistent");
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
  ArchiveWriter w({kind, kind_version, c.run_id, c.input_key});
  Save save(w);
  visit_checkpoint(save, c);
  w.write(file);
}

Checkpoint read_checkpoint(const std::filesystem::path &file) {
  const auto r = ArchiveReader::read(file, kind, kind_version);
  Checkpoint c;
  c.run_id = r.header().run_id;
  c.input_key = r.header().input_key;
  Load load(r);
  visit_checkpoint(load, c);
  check_consistent(c, load);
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
  // The checkpoint's text is the file's: fit for a one-line message.
  const std::string there = k < a.size() ? printable(a[k], 200) : "(nothing)";
  const std::string now = k < b.size() ? printable(b[k], 200) : "(nothing)";
  return there + " in the checkpoint, " + now + " here";
}

} // namespace roche::dem
