#pragma once
// Self-intersections of a closed triangulated surface: pairs of faces whose interiors meet
// although the surface should only join them along their shared vertices and edges. The pair
// tests are exact up to a length tolerance (callers pass a fraction of the shape's size); the
// search buckets the faces' bounding boxes in a uniform grid, so a 30 000-face model is checked
// in a few tens of milliseconds.
#include "mesh/triangle_surface.h"

#include <array>
#include <cstddef>
#include <vector>

namespace roche::mesh {

using Triangle = std::array<Vec3, 3>;

/// Do the closed triangles p and q (no shared vertex) meet? Contact closer than `tolerance`
/// counts: touching is intersecting. Non-coplanar pairs: the two segments in which each triangle
/// meets the other's plane must overlap on the planes' common line (interval-overlap test on the
/// signed vertex distances); pairs within `tolerance` of one plane: 2-D edge-crossing and
/// containment tests in that plane; a point found in the overlap is confirmed to lie within
/// `tolerance` of both triangles. `point` (optional) receives a point of the intersection.
bool triangles_intersect(const Triangle &p, const Triangle &q, double tolerance,
                         Vec3 *point = nullptr);

/// Triangles p and q share their first vertex, p[0] == q[0], and no other: do they meet anywhere
/// farther than `tolerance` from it (within `tolerance` of both)? Non-adjacent faces of a fan,
/// or faces crossing through a common corner: the segments in which each meets the other's plane
/// leave v the same way; coplanar pairs: the edge opposite v of one meets the other.
bool triangles_cross_beyond_shared_vertex(const Triangle &p, const Triangle &q, double tolerance,
                                          Vec3 *point = nullptr);

/// Triangles (a, b, c) and (b, a, d) share edge a-b: does the second fold back onto the first
/// (dihedral angle ~0: d within `tolerance` of the plane of (a, b, c), or c of (b, a, d), with c
/// and d on the same side of the edge), so that their interiors overlap?
bool triangles_fold_at_shared_edge(const Vec3 &a, const Vec3 &b, const Vec3 &c, const Vec3 &d,
                                   double tolerance, Vec3 *point = nullptr);

/// One intersecting pair of faces of a surface.
struct SelfIntersection {
  enum class Kind {
    crossing,         ///< no shared vertex
    at_shared_vertex, ///< one shared vertex, the interiors meet elsewhere
    fold              ///< shared edge, folded onto each other
  };
  std::size_t face_a = 0, face_b = 0; ///< triangle indices, face_a < face_b
  Kind kind = Kind::crossing;
  std::array<unsigned, 2> shared{0, 0}; ///< the shared vertex (at_shared_vertex) or edge (fold)
  Vec3 point = Vec3::Zero();            ///< a point where they meet
};

/// Every pair of faces of `surface` (closed and manifold, vertex indices already merged) that
/// meet other than along their shared vertices or edge, within `tolerance` (a length, e.g. 1e-9
/// of the bounding-box diagonal), sorted by (face_a, face_b).
std::vector<SelfIntersection> find_self_intersections(const TriangleSurface &surface,
                                                      double tolerance);

} // namespace roche::mesh
