// Depth below a surface (mesh/surface_distance.h) against closed forms: the unit cube, where the
// distance from an inside point is its distance to the nearest face, and a triangulated sphere,
// where it is R - |x| up to the chord error of the facets.
#include "mesh/surface_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using roche::mesh::SurfaceDistance;
using Corner = std::array<double, 3>;

namespace {

/// The 12 triangles of the cube [0, 1]^3.
std::vector<Corner> cube() {
  std::vector<Corner> c;
  for (unsigned axis = 0; axis < 3; ++axis)
    for (const double side : {0.0, 1.0}) {
      const unsigned u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto at = [&](double a, double b) {
        Corner p{};
        p[axis] = side;
        p[u] = a;
        p[v] = b;
        return p;
      };
      c.insert(c.end(), {at(0, 0), at(1, 0), at(1, 1), at(0, 0), at(1, 1), at(0, 1)});
    }
  return c;
}

/// A UV sphere of radius R with n latitude bands (corners on the sphere).
std::vector<Corner> sphere(double R, unsigned n) {
  std::vector<Corner> c;
  auto at = [&](unsigned i, unsigned j) {
    const double theta = M_PI * i / n, phi = M_PI * j / n;
    return Corner{R * std::sin(theta) * std::cos(phi), R * std::sin(theta) * std::sin(phi),
                  R * std::cos(theta)};
  };
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < 2 * n; ++j)
      c.insert(c.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1),
                         at(i, j + 1)});
  return c; // the pole bands hold degenerate triangles, which the tree skips
}

} // namespace

TEST(SurfaceDistance, CubeDepthIsTheDistanceToTheNearestFace) {
  const SurfaceDistance depth(cube());
  EXPECT_EQ(depth.n_triangles(), 12u);
  for (const Corner x : {Corner{0.5, 0.5, 0.5}, Corner{0.1, 0.6, 0.7}, Corner{0.9, 0.95, 0.3},
                         Corner{0.25, 0.02, 0.5}}) {
    const double exact = std::min({x[0], 1 - x[0], x[1], 1 - x[1], x[2], 1 - x[2]});
    EXPECT_NEAR(depth(x), exact, 1e-14);
  }
  // Outside: distance to the nearest corner.
  EXPECT_NEAR(depth({2, 2, 2}), std::sqrt(3.0), 1e-14);
}

TEST(SurfaceDistance, SphereDepthWithinTheChordError) {
  const double R = 10e3;
  const unsigned n = 64;
  const SurfaceDistance depth(sphere(R, n));
  // The facets lie inside the sphere by at most the sagitta R (1 - cos(pi / n)) ~ 12 m.
  const double chord_error = R * (1 - std::cos(M_PI / n));
  for (const double r : {0.0, 2e3, 5e3, 9e3, 9.9e3}) {
    const Corner x{r * 0.6, r * 0.0, r * 0.8};
    EXPECT_NEAR(depth(x), R - r, chord_error) << "at r = " << r;
  }
}
