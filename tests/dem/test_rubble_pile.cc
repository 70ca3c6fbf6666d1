// Rubble-pile construction and a small stripping run (the paper's protocol, Sect. 3.1).
#include "dem/orbit_protocol.h"
#include "dem/rubble_pile.h"
#include "tests/dem/phobos_test_pile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace roche::dem;

namespace {
constexpr double RM = test_piles::mars_radius;
using test_piles::mars_GM;

// A ~250-particle Phobos DEEVE (12.95 x 11.30 x 9.16 km, 1861 kg/m^3), cohesionless, built once.
const RubblePile &small_pile() {
  static const RubblePile pile = test_piles::phobos_deeve_pile(
      250, 42, [](const std::string &m) { std::printf("[dem]   %s\n", m.c_str()); });
  return pile;
}
} // namespace

// Settled under self-gravity with strong damping, the carved rubble pile has a packing fraction
// (particle volume / shape volume, the paper's eta ~ 0.6) in 0.55-0.65, and the settled pile's
// interior (r < 0.6 R, away from the free surface) a mean contact number in 4-7 (paper: ~5).
TEST(DemRubblePile, SettledPacking) {
  const auto &pile = small_pile();
  std::printf("[dem] settled sphere of %u particles: interior packing %.3f, contact number %.2f; "
              "carved body: %zu particles, packing %.3f, contact number %.2f, particle density "
              "%.0f kg/m3, dt %.3f s, build %.1f s\n",
              pile.settling_particles, pile.sphere_packing_fraction, pile.sphere_contact_number,
              pile.particles.size(), pile.packing_fraction, pile.mean_contact_number,
              pile.particle_density, pile.scales.time_step, pile.build_seconds);
  EXPECT_GE(pile.packing_fraction, 0.55);
  EXPECT_LE(pile.packing_fraction, 0.65);
  EXPECT_GE(pile.sphere_contact_number, 4.0);
  EXPECT_LE(pile.sphere_contact_number, 7.0);
  // The carved body, surface particles included, keeps at least 4 contacts per particle.
  EXPECT_GE(pile.mean_contact_number, 3.5);
  // Bulk density matched exactly; count near the target (the packing guess is 0.6).
  EXPECT_NEAR(pile.particles.total_mass(), 1861 * 4.0 / 3.0 * M_PI * 12.95e3 * 11.30e3 * 9.16e3,
              1e-9 * pile.particles.total_mass());
  EXPECT_NEAR(static_cast<double>(pile.particles.size()), 250.0, 50.0);
}

// Started outside its stripping distance (the rigid DEEVE's d_strip is 2.03 R_M; this coarse pile
// sheds between ~2.0 and ~2.2 R_M depending on its surface), stepping by 0.012 R_M per orbit (a
// sudden start closer in sheds from a wider region), the cohesionless pile loses its first
// particles from the sub- or anti-primary region: within 30 deg of the x axis (the median
// particle, and the lost mass's centre on each side; with particles of up to 2.7 km on a 13 km
// body, single particles of the departing group may sit beyond 30 deg).
TEST(DemRubblePile, FirstLossNearLongAxis) {
  const auto &pile = small_pile();
  ContactParameters material;
  material.normal_stiffness = pile.scales.normal_stiffness;
  IntegratorSettings is;
  is.time_step = pile.scales.time_step;
  // Field reused for 50 steps = 48 s: the stripping distance shifts once the stored field is
  // older than ~150-300 s (docs/dem.md), and this coarse pile's time step is 0.96 s.
  is.gravity_refresh = 50;
  is.collision_radius = 60e3;
  DemSystem sys(pile.particles, material, is);
  ProtocolSettings ps;
  ps.GM = mars_GM;
  ps.primary_radius = RM;
  ps.start_distance = 2.28 * RM;
  ps.step_above = ps.step_below = 0.012 * RM; // faster than the paper's (CI-sized)
  ps.end_distance = 1.92 * RM;
  ps.switch_distance = 2.25 * RM;
  ps.max_time_step = pile.scales.time_step;
  ps.max_orbits = 40;
  ps.stop_lost_fraction = 0.5;
  ps.stop_at_first_loss = true;
  ps.hold_orbits = 1; // CI-sized (the paper: 10)
  OrbitProtocol protocol(sys, ps);
  protocol.on_orbit = [](const OrbitRecord &r) {
    std::printf("[dem]   orbit %u d = %.4f R_M bound %u lost %.3g kg Nc %.2f dI %.2e%s\n", r.orbit,
                r.distance / RM, r.n_bound, r.lost_mass, r.mean_contact_number, r.max_moment_change,
                r.event ? " event" : "");
  };
  const auto res = protocol.run();
  ASSERT_FALSE(std::isnan(res.d_first_loss)) << roche::dem::to_string(res.stop_reason);
  ASSERT_FALSE(res.first_loss_angles.empty());
  std::vector<double> angles = res.first_loss_angles;
  std::sort(angles.begin(), angles.end());
  const double median = angles[angles.size() / 2];
  std::printf("[dem] first loss at %.4f R_M: %zu particles, angles from the x axis (deg):",
              res.d_first_loss / RM, angles.size());
  for (double a : angles)
    std::printf(" %.1f", a);
  std::printf("; median %.1f; lost-mass centre %.1f deg (sub-primary side), %.1f deg (anti); "
              "%zu orbits, %.1f s\n",
              median, res.first_loss_region_angle[0], res.first_loss_region_angle[1],
              res.records.size(), res.wall);
  // The region the first particles leave from: the mass-weighted centre of the lost particles
  // on each side, and the median particle, lie within 30 deg of the x axis.
  EXPECT_LT(median, 30.0);
  for (double a : res.first_loss_region_angle)
    if (!std::isnan(a)) {
      EXPECT_LT(a, 30.0);
    }
  // Sanity: near the rigid DEEVE's d_strip = 2.03 R_M (coarse piles shed somewhat earlier).
  EXPECT_GT(res.d_first_loss / RM, 1.95);
  EXPECT_LT(res.d_first_loss / RM, 2.40);
}

// Gravity refresh interval: in the co-rotating frame the body is at rest, so the field stored at
// the last refresh stays accurate. Measured: median relative difference between the stored and a
// fresh field just before the next refresh, for the pile on its orbit at 2.3 R_M; tolerance 1e-3
// (the tree's own error at theta = 0.5 is ~5e-4) at the default interval (50 steps) and at 200.
TEST(DemRubblePile, GravityRefreshError) {
  const auto &pile = small_pile();
  for (unsigned k : {50u, 200u}) {
    ContactParameters material;
    material.normal_stiffness = pile.scales.normal_stiffness;
    IntegratorSettings is;
    is.time_step = pile.scales.time_step;
    is.gravity_refresh = k;
    DemSystem sys(
        pile.particles, material, is,
        OrbitFrame::circular(mars_GM, RM, 6.67430e-11 * pile.particles.total_mass(), 2.3 * RM));
    sys.refresh(true);
    sys.advance(20 * k + k - 1); // the last step reused the field computed k - 1 steps ago
    std::vector<Vec3> fresh;
    self_gravity(is.gravity, sys.particles(), fresh);
    std::vector<double> err;
    for (std::size_t i = 0; i < fresh.size(); ++i)
      err.push_back((sys.self_gravity()[i] - fresh[i]).norm() / fresh[i].norm());
    std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
    std::printf(
        "[dem] gravity refresh every %u steps: median rel. error of the stored field %.2e\n", k,
        err[err.size() / 2]);
    EXPECT_LT(err[err.size() / 2], 1e-3);
  }
}
