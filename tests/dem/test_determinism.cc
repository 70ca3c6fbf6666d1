// Determinism: a run gives bit-for-bit the same particles with 1 and 2 threads (every sum has a
// fixed order), with the grouped tree walk, the contact list, the per-pair sums and the fused
// integration loops all above their threading thresholds; and the per-phase profile accounts
// for the steps and gravity evaluations made.
#include "dem/integrator.h"
#include "dem/size_distribution.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>

using namespace roche::dem;

namespace {
// 3000 spheres in a ball, many of them overlapping, drifting slowly.
Particles packed_ball(std::uint64_t seed) {
  Random rng(seed);
  Particles p;
  while (p.size() < 3000) {
    const Vec3 x(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (x.squaredNorm() > 1)
      continue;
    p.add(32.0 * x, 0.01 * Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, 0), 1.2 + rng.uniform(),
          0.0);
  }
  p.set_density(1000);
  return p;
}

bool same_bits(const std::vector<Vec3> &a, const std::vector<Vec3> &b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}
} // namespace

TEST(DemDeterminism, OneAndTwoThreadsAgreeBitForBit) {
  const int threads_before = omp_get_max_threads();
  ContactParameters c;
  c.normal_stiffness = 5e3;
  IntegratorSettings is;
  const Particles start = packed_ball(9);
  is.time_step =
      contact_duration(c.normal_stiffness, 0.5 * start.min_mass(), c.normal_restitution) / 30;
  is.gravity_refresh = 7;
  is.gravity.G = 1e-7; // a fraction of the contact forces
  const OrbitFrame frame = OrbitFrame::circular(1e3, 1.0, 0.0, 500.0);
  std::vector<Vec3> x[2], v[2], w[2];
  StepProfile profile;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    DemSystem sys(start, c, is, frame);
    sys.advance(60);
    x[threads - 1] = sys.particles().x;
    v[threads - 1] = sys.particles().v;
    w[threads - 1] = sys.particles().w;
    profile = sys.profile();
    ASSERT_GT(sys.contacts().n_touching(), 1000u);
  }
  omp_set_num_threads(threads_before);
  EXPECT_TRUE(same_bits(x[0], x[1]));
  EXPECT_TRUE(same_bits(v[0], v[1]));
  EXPECT_TRUE(same_bits(w[0], w[1]));
  // 60 steps (the constructor's evaluation is not a step); gravity at construction and then
  // every 7th evaluation: 1 + floor(60 / 7) = 9.
  EXPECT_EQ(profile.steps, 60u);
  EXPECT_EQ(profile.gravity_evaluations, 9u);
  EXPECT_GT(profile.contacts, 0.0);
  EXPECT_GT(profile.gravity_walk, 0.0);
  EXPECT_NEAR(profile.total(),
              profile.neighbours + profile.contacts + profile.gather + profile.gravity_build +
                  profile.gravity_walk + profile.integration,
              1e-12);
  std::printf("[dem] determinism run profile (2 threads):\n%s", profile.table().c_str());
}
