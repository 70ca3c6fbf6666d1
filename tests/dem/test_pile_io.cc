// A rubble pile written to disk reads back bit for bit, with its key; a pile whose key differs
// is not taken for the case's.
#include "dem/pile_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

using namespace roche::dem;

TEST(DemPileIo, RoundTripIsExact) {
  RubblePile pile;
  pile.minimum_radius = 321.64624227951089;
  pile.particle_density = 3027.9 + 1.0 / 3.0;
  pile.packing_fraction = 0.6146;
  pile.mean_contact_number = 4.36;
  pile.settling_particles = 15419;
  pile.scales.normal_stiffness = 1.0 / 7.0 * 1e9;
  pile.scales.time_step = 0.345266;
  for (int i = 0; i < 50; ++i) {
    pile.particles.add(Vec3(std::sin(i) * 1e4, std::cos(i) / 3.0, 1e-7 * i),
                       Vec3(1e-3 / (i + 1), 0, -0.0), 300 + i / 7.0, 1e12 / (i + 3.0));
    pile.particles.w.back() = Vec3(1e-5 * i, 0, 1.0 / 3.0);
  }
  pile.particles.alive[7] = 0;
  const auto file = std::filesystem::temp_directory_path() / "roche-test-pile.txt";
  const RubblePileSettings settings;
  const std::string key = pile_key(settings, "ellipsoid volume=1");
  write_pile(file, pile, key);
  std::string read_key;
  const RubblePile back = read_pile(file, &read_key);
  EXPECT_EQ(read_key, key);
  const auto &a = pile.particles, &b = back.particles;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.w.data(), b.w.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.alive, b.alive);
  EXPECT_EQ(back.minimum_radius, pile.minimum_radius);
  EXPECT_EQ(back.particle_density, pile.particle_density);
  EXPECT_EQ(back.scales.normal_stiffness, pile.scales.normal_stiffness);
  EXPECT_EQ(back.scales.time_step, pile.scales.time_step);
  EXPECT_EQ(back.settling_particles, pile.settling_particles);

  // Another seed is another pile.
  RubblePileSettings other = settings;
  other.seed = 2;
  EXPECT_TRUE(read_matching_pile(file, key).has_value());
  EXPECT_FALSE(read_matching_pile(file, pile_key(other, "ellipsoid volume=1")).has_value());
  EXPECT_FALSE(read_matching_pile(file, pile_key(settings, "ellipsoid volume=2")).has_value());
  std::filesystem::remove(file);
  EXPECT_FALSE(read_matching_pile(file, key).has_value());
}
