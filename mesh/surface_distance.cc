// CGAL's AABB tree over the triangles (see surface_distance.h). Distances are constructions, so
// the simple Cartesian kernel on doubles is enough: a depth is needed to metres, not exactly.
#include "mesh/surface_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <stdexcept>

namespace roche::mesh {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 point(const std::array<double, 3> &x) {
  return {x[0], x[1], x[2]};
}
} // namespace

struct SurfaceDistance::Tree {
  std::vector<Triangle> triangles; // the tree refers to them: they live as long as it does
  AabbTree tree;
};

SurfaceDistance::SurfaceDistance(const std::vector<std::array<double, 3>> &corners)
    : tree(std::make_unique<Tree>()) {
  if (corners.empty() || corners.size() % 3 != 0)
    throw std::invalid_argument("SurfaceDistance needs three corners per triangle");
  tree->triangles.reserve(corners.size() / 3);
  for (std::size_t i = 0; i < corners.size(); i += 3) {
    const Triangle t(point(corners[i]), point(corners[i + 1]), point(corners[i + 2]));
    if (!t.is_degenerate())
      tree->triangles.push_back(t);
  }
  tree->tree.insert(tree->triangles.begin(), tree->triangles.end());
  tree->tree.accelerate_distance_queries();
}

SurfaceDistance::~SurfaceDistance() = default;

double SurfaceDistance::operator()(const std::array<double, 3> &x) const {
  return std::sqrt(tree->tree.squared_distance(point(x)));
}

std::size_t SurfaceDistance::n_triangles() const {
  return tree->triangles.size();
}

} // namespace roche::mesh
