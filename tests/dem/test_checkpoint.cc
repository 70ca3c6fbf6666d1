// Checkpoints (dem/checkpoint.h): a protocol run stopped between two orbits, written to disk,
// read back into a fresh system and protocol and finished gives bit for bit the records and the
// final particles of the run that was never stopped; a truncated or foreign file is refused with
// an InputError naming it, and the key names the input that differs.
#include "base/errors.h"
#include "dem/checkpoint.h"
#include "dem/rubble_pile.h"
#include "tests/dem/phobos_test_pile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

using namespace roche::dem;

namespace {
constexpr double RM = test_piles::mars_radius;
using test_piles::mars_GM;

// A ~150-particle Phobos DEEVE, cohesionless, built once per process.
const RubblePile &small_pile() {
  static const RubblePile pile = test_piles::phobos_deeve_pile(150, 3);
  return pile;
}

ContactParameters material() {
  ContactParameters m;
  m.normal_stiffness = small_pile().scales.normal_stiffness;
  return m;
}

IntegratorSettings integrator() {
  IntegratorSettings is;
  is.time_step = small_pile().scales.time_step;
  is.gravity_refresh = 50; // not a divisor of the orbit's steps: a refresh is pending at a stop
  is.collision_radius = 60e3;
  return is;
}

// A shortened protocol from 2.4 R_M in steps of 0.08 R_M (CI-sized): a held orbit after the
// sudden start, shrinks, the first loss (searched 20 times per orbit before it), a held orbit
// and the disruption, in five orbits.
ProtocolSettings protocol_settings() {
  ProtocolSettings ps;
  ps.GM = mars_GM;
  ps.primary_radius = RM;
  ps.start_distance = 2.4 * RM;
  ps.step_above = ps.step_below = 0.08 * RM;
  ps.end_distance = 1.5 * RM;
  ps.switch_distance = 2.25 * RM;
  ps.max_time_step = small_pile().scales.time_step;
  ps.hold_orbits = 1;
  return ps;
}

bool same_bits(const std::vector<Vec3> &a, const std::vector<Vec3> &b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

bool same_double(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0; // NaN == NaN here
}

std::filesystem::path temp_file(const std::string &name) {
  return std::filesystem::temp_directory_path() /
         ("roche-test-" + std::to_string(::getpid()) + "-" + name);
}

Checkpoint make_checkpoint(const DemSystem &sys, const OrbitProtocol &protocol) {
  Checkpoint c;
  c.key = "test key=1";
  c.pile = small_pile();
  c.pile.particles = Particles{};
  c.system = sys.state();
  c.protocol = protocol.state();
  c.segments = {{12.5, protocol.state().orbit}};
  return c;
}
} // namespace

// Run A goes through the protocol uninterrupted, writing a checkpoint after every orbit (the
// writing must not disturb it). Run B stops after two orbits (the orbit limit: on_checkpoint is
// called there); a fresh system and protocol restored from B's checkpoint file finish the run,
// and another pair restored from A's checkpoint after its first loss (first-loss data, held
// orbit) does too. Records, first-loss data, counters and final particles equal A's bit for bit.
TEST(DemCheckpoint, ResumedRunEqualsUninterruptedRun) {
  const auto &pile = small_pile();
  ProtocolSettings ps = protocol_settings();
  auto file = [](unsigned orbit) { return temp_file("checkpoint-" + std::to_string(orbit)); };

  DemSystem sys_a(pile.particles, material(), integrator());
  ProtocolSettings ps_a = ps;
  ps_a.checkpoint_interval = 0; // after every orbit
  OrbitProtocol a(sys_a, ps_a);
  std::vector<unsigned> written_a;
  a.on_checkpoint = [&] {
    write_checkpoint(file(a.state().orbit), make_checkpoint(sys_a, a));
    written_a.push_back(a.state().orbit);
  };
  const ProtocolResult ra = a.run();
  unsigned first_loss_orbit = 0;
  for (const auto &r : ra.records) {
    std::printf("[dem]   A: orbit %u d = %.4f R_M bound %u dI %.2e%s%s\n", r.orbit, r.distance / RM,
                r.n_bound, r.max_moment_change, r.event ? " event" : "", r.shrink ? " shrink" : "");
    if (!first_loss_orbit && r.n_bound < ra.initial_particles)
      first_loss_orbit = r.orbit;
  }
  const auto n = static_cast<unsigned>(ra.records.size());
  std::printf("[dem]   A: %s after %u orbits, first loss in orbit %u\n",
              roche::dem::to_string(ra.stop_reason).c_str(), n, first_loss_orbit);
  // The run must cross the interesting boundaries: a shrink pending before the first loss, and
  // the first loss itself before the last orbit.
  ASSERT_GE(first_loss_orbit, 3u);
  ASSERT_LT(first_loss_orbit, n);
  ASSERT_EQ(written_a.size(), n - 1); // between every two orbits, not after the last
  const std::uintmax_t bytes = std::filesystem::file_size(file(first_loss_orbit));

  struct Split {
    std::string name;
    std::filesystem::path checkpoint;
    unsigned orbit;
  };
  std::vector<Split> splits;
  std::size_t pairs = 0;
  {
    const unsigned k = 2;
    DemSystem sys_b(pile.particles, material(), integrator());
    ProtocolSettings ps_b = ps;
    ps_b.max_orbits = k;
    OrbitProtocol b(sys_b, ps_b);
    unsigned written = 0;
    b.on_checkpoint = [&] {
      write_checkpoint(temp_file("checkpoint-b"), make_checkpoint(sys_b, b));
      ++written;
    };
    const auto rb = b.run();
    EXPECT_EQ(rb.stop_reason, roche::dem::StopReason::maximum_orbits);
    EXPECT_EQ(written, 1u);
    ASSERT_EQ(rb.records.size(), k);
    splits.push_back({"stopped after orbit 2", temp_file("checkpoint-b"), k});
  }
  splits.push_back(
      {"A's checkpoint after the first loss", file(first_loss_orbit), first_loss_orbit});

  for (const auto &split : splits) {
    SCOPED_TRACE(split.name);
    // A fresh process would do this: the system from the checkpoint's particles, then restored.
    Checkpoint c = read_checkpoint(split.checkpoint);
    EXPECT_EQ(c.key, "test key=1");
    EXPECT_EQ(c.protocol.orbit, split.orbit);
    ASSERT_EQ(c.segments.size(), 1u);
    EXPECT_EQ(c.segments[0].wall, 12.5);
    EXPECT_EQ(c.pile.scales.time_step, pile.scales.time_step);
    const double wall_before = c.protocol.result.wall;
    if (split.orbit == first_loss_orbit)
      pairs = c.system.contacts.pairs.size();
    DemSystem sys_c(c.system.particles, material(), integrator());
    sys_c.restore(std::move(c.system));
    OrbitProtocol resumed(sys_c, ps);
    resumed.restore(std::move(c.protocol));
    const ProtocolResult rc = resumed.run();

    ASSERT_EQ(rc.records.size(), ra.records.size());
    for (std::size_t i = 0; i < ra.records.size(); ++i) {
      const auto &x = ra.records[i], &y = rc.records[i];
      SCOPED_TRACE("orbit " + std::to_string(i + 1));
      EXPECT_EQ(x.orbit, y.orbit);
      EXPECT_EQ(x.time, y.time);
      EXPECT_EQ(x.distance, y.distance);
      EXPECT_EQ(x.steps, y.steps);
      EXPECT_EQ(x.bound_mass, y.bound_mass);
      EXPECT_EQ(x.lost_mass, y.lost_mass);
      EXPECT_EQ(x.n_bound, y.n_bound);
      EXPECT_EQ(x.mean_contact_number, y.mean_contact_number);
      EXPECT_TRUE(x.moments == y.moments);
      EXPECT_EQ(x.max_moment_change, y.max_moment_change);
      EXPECT_EQ(x.event, y.event);
      EXPECT_EQ(x.quiet, y.quiet);
      EXPECT_EQ(x.shrink, y.shrink);
    }
    EXPECT_EQ(rc.stop_reason, ra.stop_reason);
    EXPECT_TRUE(same_double(rc.d_first_loss, ra.d_first_loss));
    EXPECT_TRUE(same_double(rc.t_first_loss, ra.t_first_loss));
    EXPECT_TRUE(same_double(rc.d_half_mass, ra.d_half_mass));
    EXPECT_EQ(rc.first_loss_angles, ra.first_loss_angles);
    EXPECT_TRUE(same_double(rc.first_loss_region_angle[0], ra.first_loss_region_angle[0]));
    EXPECT_TRUE(same_double(rc.first_loss_region_angle[1], ra.first_loss_region_angle[1]));
    EXPECT_EQ(rc.initial_mass, ra.initial_mass);
    const auto &pa = sys_a.particles(), &pc = sys_c.particles();
    EXPECT_TRUE(same_bits(pa.x, pc.x));
    EXPECT_TRUE(same_bits(pa.v, pc.v));
    EXPECT_TRUE(same_bits(pa.w, pc.w));
    EXPECT_EQ(pa.alive, pc.alive);
    EXPECT_EQ(sys_a.time(), sys_c.time());
    EXPECT_EQ(sys_a.n_steps(), sys_c.n_steps());
    EXPECT_EQ(sys_a.profile().steps, sys_c.profile().steps);
    EXPECT_EQ(sys_a.profile().gravity_evaluations, sys_c.profile().gravity_evaluations);
    EXPECT_EQ(sys_a.contacts().n_rebuilds(), sys_c.contacts().n_rebuilds());
    // The protocol's wall time goes on from the stopped run's.
    EXPECT_GE(rc.wall, wall_before);
  }
  std::printf("[dem] checkpoint of %zu particles, %zu candidate pairs: %ju bytes\n",
              pile.particles.size(), pairs, bytes);
  for (unsigned k : written_a)
    std::filesystem::remove(file(k));
  std::filesystem::remove(temp_file("checkpoint-b"));
}

// A checkpoint cut short, one with a byte of garbage appended, a file that is no checkpoint and
// a missing file each give an InputError that names the file.
TEST(DemCheckpoint, MalformedFileIsRefused) {
  Particles p;
  for (int i = 0; i < 20; ++i)
    p.add(Vec3(2.1 * (i % 5), 2.1 * ((i / 5) % 2), 2.1 * (i / 10)), Vec3::Zero(), 1.0, 1.0);
  ContactParameters m;
  m.normal_stiffness = 1e3;
  IntegratorSettings is;
  is.time_step = 1e-3;
  DemSystem sys(p, m, is);
  sys.advance(3);
  Checkpoint c;
  c.key = "k=1";
  c.system = sys.state();
  c.protocol.prev_member.assign(p.size(), 1);
  const auto good = temp_file("good.bin");
  write_checkpoint(good, c);
  ASSERT_FALSE(std::filesystem::exists(good.string() + ".tmp"));
  const Checkpoint back = read_checkpoint(good);
  EXPECT_TRUE(same_bits(back.system.particles.x, sys.particles().x));
  EXPECT_EQ(back.system.contacts.pairs, c.system.contacts.pairs);
  EXPECT_EQ(back.system.steps, 3u);

  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto bad = temp_file("bad.bin");
  auto expect_refused = [&](const std::string &content, const std::string &what) {
    {
      std::ofstream out(bad, std::ios::binary | std::ios::trunc);
      out << content;
    }
    try {
      read_checkpoint(bad);
      ADD_FAILURE() << what << ": read without an error";
    } catch (const roche::InputError &e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(bad.string()), std::string::npos) << what << ": " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
    }
  };
  for (std::size_t cut : {bytes.size() / 2, bytes.size() - 1, std::size_t(30)})
    expect_refused(bytes.substr(0, cut), "cut at " + std::to_string(cut) + " bytes");
  expect_refused(bytes + "x", "trailing byte");
  expect_refused("roche-dem-pile 1\nsomething else\n", "not a checkpoint");
  std::filesystem::remove(bad);
  EXPECT_THROW(read_checkpoint(bad), roche::InputError);
  std::filesystem::remove(good);
}

// The key follows what changes the results (here the gravity refresh interval and the start
// distance), not the safety stops (orbit and wall-clock limits, checkpoint interval), and a
// mismatch names the field.
TEST(DemCheckpoint, KeyNamesTheInputThatDiffers) {
  const std::string pile = "shape=ellipsoid count=150 seed=3";
  ProtocolSettings ps;
  ps.start_distance = 2.76 * RM;
  IntegratorSettings is;
  is.gravity_refresh = 200;
  const std::string key = checkpoint_key(pile, ps, is);
  ProtocolSettings limits = ps;
  limits.max_orbits = 3;
  limits.wall_limit = 60;
  limits.checkpoint_interval = 1;
  EXPECT_EQ(checkpoint_key(pile, limits, is), key);
  EXPECT_EQ(key_mismatch(key, key), "");
  IntegratorSettings other = is;
  other.gravity_refresh = 100;
  EXPECT_EQ(key_mismatch(key, checkpoint_key(pile, ps, other)),
            "gravity_refresh=200 in the checkpoint, gravity_refresh=100 here");
  ProtocolSettings closer = ps;
  closer.start_distance = 2.5 * RM;
  EXPECT_NE(key_mismatch(key, checkpoint_key(pile, closer, is)).find("d0="), std::string::npos);
  EXPECT_NE(key_mismatch(key, checkpoint_key("shape=ellipsoid count=150 seed=4", ps, is))
                .find("seed=3 in the checkpoint, seed=4 here"),
            std::string::npos);
}
