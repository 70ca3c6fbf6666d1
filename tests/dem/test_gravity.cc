// Self-gravity: Barnes-Hut tree against direct summation; momentum conservation of an isolated
// spinning, self-gravitating, frictional pile (direct gravity, full contact model).
#include "dem/gravity.h"
#include "dem/gravity_tree.h"
#include "dem/integrator.h"
#include "dem/size_distribution.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace roche::dem;

namespace {
Particles random_ball(unsigned n, double R, std::uint64_t seed) {
  Random rng(seed);
  Particles p;
  while (p.size() < n) {
    const Vec3 x(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (x.squaredNorm() > 1)
      continue;
    const double r = 0.01 * R * (1 + 2 * rng.uniform());
    p.add(R * x, Vec3::Zero(), r, 0.0);
  }
  p.set_density(2000);
  return p;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
} // namespace

// Median relative force error of the tree below 1e-3 at opening angle 0.5 with quadrupoles
// (reference: direct summation with the same softened pair law).
TEST(DemGravity, TreeMatchesDirectSum) {
  const Particles p = random_ball(3000, 10e3, 7);
  std::vector<Vec3> ref;
  gravity_direct(p, 6.67430e-11, ref);
  for (int order : {0, 2})
    for (double theta : {0.3, 0.5, 0.7}) {
      GravitySettings gs;
      gs.opening_angle = theta;
      gs.multipole_order = order;
      GravityTree tree(gs);
      tree.build(p);
      std::vector<Vec3> acc;
      tree.accelerations(p, acc);
      std::vector<double> err(p.size());
      for (std::size_t i = 0; i < p.size(); ++i)
        err[i] = (acc[i] - ref[i]).norm() / ref[i].norm();
      const double med = median(err);
      std::printf("[dem] tree order %d theta %.1f: median rel. error %.2e, max %.2e\n", order,
                  theta, med, *std::max_element(err.begin(), err.end()));
      if (order == 2 && theta == 0.5) {
        EXPECT_LT(med, 1e-3);
      }
    }
}

// The grouped walk (the default: one walk per group of <= 32 particles, criterion applied to the
// group's nearest point) is conservative: its median and largest errors are below the
// per-particle walk's at the same opening angle (measured on this ball: median 2.3e-4 against
// 5.7e-4 at theta = 0.5), and its result does not depend on the thread count.
TEST(DemGravity, GroupedWalkIsConservative) {
  const int threads_before = omp_get_max_threads();
  const Particles p = random_ball(3000, 10e3, 7);
  std::vector<Vec3> ref;
  gravity_direct(p, 6.67430e-11, ref);
  const auto errors = [&](const std::vector<Vec3> &acc) {
    std::vector<double> e(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      e[i] = (acc[i] - ref[i]).norm() / ref[i].norm();
    return std::pair{median(e), *std::max_element(e.begin(), e.end())};
  };
  for (double theta : {0.5, 0.7}) {
    GravitySettings gs;
    gs.opening_angle = theta;
    GravityTree tree(gs);
    tree.build(p);
    std::vector<Vec3> grouped, single, grouped1;
    tree.accelerations(p, grouped);
    tree.accelerations_per_particle(p, single);
    const auto [mg, xg] = errors(grouped);
    const auto [ms, xs] = errors(single);
    std::printf("[dem] theta %.1f: grouped walk median %.2e max %.2e; per particle median %.2e "
                "max %.2e\n",
                theta, mg, xg, ms, xs);
    EXPECT_LT(mg, ms);
    EXPECT_LT(xg, xs);
    omp_set_num_threads(1);
    tree.accelerations(p, grouped1);
    omp_set_num_threads(threads_before);
    EXPECT_EQ(std::memcmp(grouped.data(), grouped1.data(), grouped.size() * sizeof(Vec3)), 0);
  }
}

// Uniform sphere: the direct sum reproduces the interior field G M r / R^3 (2 % for 3000
// particles, shot noise) — a check of the pair law itself.
TEST(DemGravity, DirectSumOfUniformBall) {
  const Particles p = random_ball(3000, 10e3, 11);
  std::vector<Vec3> acc;
  gravity_direct(p, 6.67430e-11, acc);
  const double M = p.total_mass();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.x[i].norm();
    if (r < 4e3 || r > 8e3)
      continue;
    const double expected = 6.67430e-11 * M * r / 1e12;
    num += -acc[i].dot(p.x[i]) / r;
    den += expected;
  }
  EXPECT_NEAR(num / den, 1.0, 0.02);
}

// An isolated, spinning, collapsing pile with friction, rolling and twisting resistance and
// damping: total linear and angular momentum (orbital + spin) are conserved to round-off
// (tolerance 1e-9 relative), since every contact acts at one point with opposite forces and
// opposite resistance torques, and direct gravity is pairwise antisymmetric.
TEST(DemGravity, SpinningPileConservesMomentum) {
  Particles p;
  Random rng(3);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const Vec3 x(2.05 * i, 2.05 * j, 2.05 * k);
        if (x.norm() > 6.2)
          continue;
        p.add(x, Vec3::Zero(), 0.9 + 0.1 * rng.uniform(), 1.0);
      }
  p.set_density(1.0 / (4.0 / 3.0 * 3.14159265358979323846));
  const double omega = 0.2;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.v[i] = Vec3(0, 0, omega).cross(p.x[i]) + 0.01 * Vec3(rng.uniform(), rng.uniform(), 0);
  ContactParameters c;
  c.normal_stiffness = 1e4;
  IntegratorSettings is;
  is.time_step = contact_duration(c.normal_stiffness, 0.3, c.normal_restitution) / 30;
  is.gravity.method = GravityMethod::direct;
  is.gravity.G = 1.0;
  DemSystem sys(p, c, is);
  const Vec3 L0 = sys.angular_momentum(), P0 = sys.momentum();
  double scale_p = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    scale_p += p.mass[i] * p.v[i].norm();
  sys.advance(4000);
  const double dL = (sys.angular_momentum() - L0).norm() / L0.norm();
  const double dP = (sys.momentum() - P0).norm() / scale_p;
  std::printf("[dem] spinning pile of %zu: %zu contacts at the end, |dL|/|L| = %.2e, |dP| / sum "
              "m|v| = %.2e after 4000 steps\n",
              p.size(), sys.contacts().n_touching(), dL, dP);
  EXPECT_GT(sys.contacts().n_touching(), p.size());
  EXPECT_LT(dL, 1e-9);
  EXPECT_LT(dP, 1e-9);
}
