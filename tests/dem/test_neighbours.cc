// Neighbour search and contact list: the cell search finds exactly the pairs of a brute-force
// search, in (i, j) order, whatever the thread count; the contact list's cached pair
// coefficients follow changes of the contact parameters.
#include "dem/broad_search.h"
#include "dem/contact_list.h"
#include "dem/size_distribution.h"

#include <gtest/gtest.h>

#include <omp.h>

using namespace roche::dem;

namespace {
// A loose ball of spheres with radii 1-3 (some overlapping, most apart), a few excluded.
Particles ball(unsigned n, std::uint64_t seed) {
  Random rng(seed);
  Particles p;
  const double R = 2.2 * std::cbrt(static_cast<double>(n));
  while (p.size() < n) {
    const Vec3 x(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (x.squaredNorm() > 1)
      continue;
    p.add(R * x, Vec3::Zero(), 1 + 2 * rng.uniform(), 1.0);
  }
  p.set_density(1.0);
  return p;
}

std::vector<Pair> brute_force(const Particles &p, const std::vector<std::uint8_t> &inc,
                              double factor, double extra) {
  std::vector<Pair> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (!inc[i] || !inc[j])
        continue;
      const double cut = factor * (p.radius[i] + p.radius[j]) + extra;
      if ((p.x[j] - p.x[i]).squaredNorm() < cut * cut)
        out.emplace_back(i, j);
    }
  return out;
}
} // namespace

// 3000 particles (above the threading thresholds), 5 % excluded, touching-pair search plus a
// skin, and the wider friends-of-friends search: the same pairs as brute force, with 1 and 2
// threads.
TEST(DemNeighbours, CellSearchMatchesBruteForce) {
  const int threads_before = omp_get_max_threads();
  const Particles p = ball(3000, 5);
  std::vector<std::uint8_t> inc(p.size(), 1);
  for (std::size_t i = 0; i < p.size(); i += 20)
    inc[i] = 0;
  for (const auto &[factor, extra] : {std::pair{1.0, 0.2}, std::pair{1.5, 0.0}}) {
    const auto ref = brute_force(p, inc, factor, extra);
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      const auto found = find_pairs(p.x, p.radius, inc, factor, extra);
      EXPECT_EQ(found, ref) << "factor " << factor << ", " << threads << " thread(s)";
    }
    std::printf("[dem] cell search, factor %.1f + %.1f: %zu pairs (brute force: %zu)\n", factor,
                extra, ref.size(), ref.size());
    EXPECT_GT(ref.size(), p.size() / 2); // the test means something
  }
  omp_set_num_threads(threads_before);
}

// The pair coefficients are cached per build; evaluating with other contact parameters (here
// a stiffer, more damped, cohesive law) must give exactly what a fresh list gives.
TEST(DemNeighbours, CachedCoefficientsFollowParameters) {
  Particles p;
  p.add(Vec3(0, 0, 0), Vec3(0.1, 0, 0), 1.0, 1.0);
  p.add(Vec3(1.99, 0.05, 0), Vec3(-0.1, 0.02, 0), 1.0, 1.0);
  p.w[0] = Vec3(0, 0, 0.01);
  p.set_density(1.0);
  std::vector<std::uint8_t> inc(2, 1);
  ContactParameters a;
  a.normal_stiffness = 1e3;
  ContactParameters b = a;
  b.normal_stiffness = 4e3;
  b.normal_restitution = 0.2;
  b.cohesion = 50;
  ContactList cached(0.1), fresh(0.1);
  cached.rebuild(p, inc);
  fresh.rebuild(p, inc);
  std::vector<Vec3> f1(2, Vec3::Zero()), t1(2, Vec3::Zero()), f2(2, Vec3::Zero()),
      t2(2, Vec3::Zero());
  cached.add_forces(a, p, 0.0, f1, t1); // caches the coefficients of a
  f1.assign(2, Vec3::Zero());
  t1.assign(2, Vec3::Zero());
  cached.add_forces(b, p, 0.0, f1, t1);
  fresh.add_forces(b, p, 0.0, f2, t2);
  ASSERT_EQ(cached.n_touching(), 1u);
  EXPECT_EQ(f1[0], f2[0]);
  EXPECT_EQ(f1[1], f2[1]);
  EXPECT_EQ(t1[0], t2[0]);
  // And the law itself agrees with the pairwise function of dem/contact_model.h.
  ContactState s;
  ContactParameters bp = b;
  bp.prepare();
  const auto direct =
      contact_force(bp,
                    make_kinematics(p.x[0], p.x[1], p.v[0], p.v[1], p.w[0], p.w[1], 1.0, 1.0,
                                    p.mass[0], p.mass[1], p.inertia[0], p.inertia[1]),
                    s, 0.0);
  EXPECT_EQ(direct.force_i, f2[0]);
  EXPECT_EQ(direct.torque_i, t2[0]);
}
