#pragma once
// Geometric checks of a triangulated surface with exact predicates: closedness, enclosed volume,
// outward orientation and self-intersecting face pairs. They run on CGAL's Polygon Mesh
// Processing (Exact_predicates_inexact_constructions_kernel); surface_checks.cc is the one
// translation unit that includes CGAL (it compiles slowly), this header has none of it.
//
// Exact predicates decide every contact of faces exactly: touching counts, a gap of any width
// does not. Two cases that rounding makes undecidable are decided with a length tolerance
// instead: faces that lie in one plane to within it (their overlap is decided in that plane),
// and neighbours across an edge folded flat onto each other (dihedral angle ~0).
#include "mesh/triangle_surface.h"

#include <array>
#include <cstddef>
#include <vector>

namespace roche::mesh {

/// What the exact checks say of a surface (vertex indices merged, each edge used by at most two
/// faces in opposite directions).
struct SurfaceGeometry {
  bool closed = false;           ///< every edge has two faces (CGAL::is_closed)
  double volume = 0;             ///< signed enclosed volume (PMP::volume), > 0 if outward
  bool outward_oriented = false; ///< PMP::is_outward_oriented (closed surfaces only)
};
SurfaceGeometry surface_geometry(const TriangleSurface &surface);

/// One intersecting pair of faces of a surface.
struct SelfIntersection {
  enum class Kind {
    crossing,         ///< no shared vertex
    at_shared_vertex, ///< one shared vertex, the faces meet elsewhere too
    fold              ///< shared edge, folded onto each other
  };
  std::size_t face_a = 0, face_b = 0; ///< triangle indices, face_a < face_b
  Kind kind = Kind::crossing;
  std::array<unsigned, 2> shared{0, 0}; ///< the shared vertex (at_shared_vertex) or edge (fold)
  Vec3 point = Vec3::Zero();            ///< a point where they meet
};

/// Every pair of faces of `surface` (vertex indices merged, each edge used by at most two faces
/// in opposite directions) that meet other than along their shared vertex or edge, sorted by
/// (face_a, face_b): PMP::self_intersections (exact), and, with `tolerance` (a length, e.g. 1e-9
/// of the bounding-box diagonal), overlapping faces that lie in one plane to within it and
/// folded neighbours (triangles_fold_at_shared_edge()).
std::vector<SelfIntersection> find_self_intersections(const TriangleSurface &surface,
                                                      double tolerance);

/// Triangles (a, b, c) and (b, a, d) share edge a-b: does the second fold back onto the first
/// (dihedral angle ~0: d within `tolerance` of the plane of (a, b, c), or c of (b, a, d), with c
/// and d on the same side of the edge), so that their interiors overlap? `point`: one of the
/// overlap.
bool triangles_fold_at_shared_edge(const Vec3 &a, const Vec3 &b, const Vec3 &c, const Vec3 &d,
                                   double tolerance, Vec3 *point = nullptr);

} // namespace roche::mesh
