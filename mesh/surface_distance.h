#pragma once
// Distance from points to a closed triangulated surface, for the depth of every quadrature point
// below the body's surface (the onset skin, docs/theory.md#d-yield). It runs on CGAL's AABB tree
// (exact nearest-triangle search in O(log N) per point); surface_distance.cc is, with
// surface_checks.cc, one of the two translation units that include CGAL, and this header has
// none of it.
#include <array>
#include <memory>
#include <vector>

namespace roche::mesh {

class SurfaceDistance {
public:
  /// `corners` holds three corners per triangle, in any orientation [m].
  explicit SurfaceDistance(const std::vector<std::array<double, 3>> &corners);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance &) = delete;
  SurfaceDistance &operator=(const SurfaceDistance &) = delete;

  /// Unsigned distance from `x` to the nearest triangle [m].
  double operator()(const std::array<double, 3> &x) const;
  std::size_t n_triangles() const;

private:
  struct Tree;
  std::unique_ptr<Tree> tree;
};

} // namespace roche::mesh
