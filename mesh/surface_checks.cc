// The one translation unit that includes CGAL (see surface_checks.h). The surface becomes a
// CGAL::Surface_mesh with the same vertex and face numbering (vertices and faces are added in
// order), so CGAL's face indices are Roche's triangle indices. The tests use exact predicates on
// double coordinates (Epick); the point named in a message, built from the intersection of two
// faces, uses exact constructions (Epeck), which rounded ones can fail to build.
#include "mesh/surface_checks.h"

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace roche::mesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using Mesh = CGAL::Surface_mesh<Point3>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Vec2 = Eigen::Vector2d;

Point3 point3(const Vec3 &x) {
  return Point3(x[0], x[1], x[2]);
}

Mesh to_mesh(const TriangleSurface &surface) {
  Mesh mesh;
  mesh.reserve(surface.n_vertices(), 3 * surface.n_triangles() / 2 + 3, surface.n_triangles());
  for (const Vec3 &x : surface.vertices)
    mesh.add_vertex(point3(x));
  for (std::size_t f = 0; f < surface.n_triangles(); ++f) {
    const auto &t = surface.triangles[f];
    if (mesh.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]),
                      Mesh::Vertex_index(t[2])) == Mesh::null_face())
      throw std::logic_error("surface checks: triangle " + std::to_string(f) +
                             " does not fit a manifold, consistently oriented surface (the "
                             "caller checks edges and orientation first)");
  }
  return mesh;
}

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using ToExact = CGAL::Cartesian_converter<Kernel, Exact>;

/// The nearest double; + 0.0 makes an exact zero print as "0", not "-0".
double to_double(const Exact::FT &x) {
  return CGAL::to_double(x) + 0.0;
}
Vec3 vec3(const Exact::Point_3 &p) {
  return Vec3(to_double(p.x()), to_double(p.y()), to_double(p.z()));
}
Vec2 vec2(const Exact::Point_2 &p) {
  return Vec2(to_double(p.x()), to_double(p.y()));
}

/// The centre of what CGAL::intersection() of two triangles returns: a point, a segment, a
/// triangle or a polygon, in 3-D (Vector = Vec3) or in a plane's coordinates (Vec2).
template <typename Vector>
struct CentreOf : boost::static_visitor<Vector> {
  using Point = std::conditional_t<std::is_same_v<Vector, Vec3>, Exact::Point_3, Exact::Point_2>;
  using Segment =
      std::conditional_t<std::is_same_v<Vector, Vec3>, Exact::Segment_3, Exact::Segment_2>;
  using Triangle =
      std::conditional_t<std::is_same_v<Vector, Vec3>, Exact::Triangle_3, Exact::Triangle_2>;
  Vector operator()(const Point &p) const {
    if constexpr (std::is_same_v<Vector, Vec3>)
      return vec3(p);
    else
      return vec2(p);
  }
  Vector operator()(const Segment &s) const {
    return 0.5 * ((*this)(s.source()) + (*this)(s.target()));
  }
  Vector operator()(const Triangle &t) const {
    return ((*this)(t[0]) + (*this)(t[1]) + (*this)(t[2])) / 3.0;
  }
  Vector operator()(const std::vector<Point> &polygon) const {
    Vector sum = Vector::Zero();
    for (const Point &p : polygon)
      sum += (*this)(p);
    return sum / static_cast<double>(std::max<std::size_t>(1, polygon.size()));
  }
};

/// A point of the intersection of two triangles that are known to meet (3-D, or 2-D in a
/// plane's coordinates).
template <typename Vector, typename Triangle>
Vector contact_point(const Triangle &p, const Triangle &q) {
  const ToExact to_exact;
  const auto a = to_exact(p), b = to_exact(q);
  const CentreOf<Vector> centre;
  if (const auto result = CGAL::intersection(a, b))
    return boost::apply_visitor(centre, *result);
  return 0.5 * (centre(a) + centre(b)); // not reached: they meet
}

/// Orthonormal coordinates in the plane through `origin` with unit normal `normal`.
struct PlaneFrame {
  Vec3 origin, u, w;
  PlaneFrame(const Vec3 &origin_, const Vec3 &normal)
      : origin(origin_) {
    // Start from the coordinate axis least aligned with the normal.
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(normal[k]) < std::abs(normal[axis]))
        axis = k;
    u = normal.cross(Vec3::Unit(axis)).normalized();
    w = normal.cross(u);
  }
  Point2 operator()(const Vec3 &x) const {
    const Vec3 r = x - origin;
    return Point2(r.dot(u), r.dot(w));
  }
  Vec3 back(const Vec2 &x) const { return origin + x[0] * u + x[1] * w; }
};

Vec3 unit_normal(const Vec3 &a, const Vec3 &b, const Vec3 &c) {
  const Vec3 n = (b - a).cross(c - a);
  const double length = n.norm();
  return length > 0 ? Vec3(n / length) : Vec3::Zero();
}

/// Faces f and g share n_shared vertices: at (ia[k], ib[k]) in their vertex lists.
struct SharedVertices {
  int n = 0;
  int in_f[3] = {0, 0, 0}, in_g[3] = {0, 0, 0};
  SharedVertices(const std::array<unsigned, 3> &s, const std::array<unsigned, 3> &t) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (s[a] == t[b]) {
          in_f[n] = a;
          in_g[n] = b;
          ++n;
        }
  }
};

class SelfIntersectionSearch {
public:
  SelfIntersectionSearch(const TriangleSurface &surface, double tolerance)
      : x_(surface.vertices)
      , faces_(surface.triangles)
      , tolerance_(tolerance) {
    normals_.reserve(faces_.size());
    for (const auto &t : faces_)
      normals_.push_back(unit_normal(x_[t[0]], x_[t[1]], x_[t[2]]));
  }

  /// The pair (f, g), f < g, if they meet; `exact`: PMP found it, else the tolerance tests
  /// decide (coplanar overlap, fold).
  void consider(std::size_t f, std::size_t g, bool exact) {
    if (f == g)
      return;
    if (f > g)
      std::swap(f, g);
    if (found_.count({f, g}))
      return;
    const auto &s = faces_[f], &t = faces_[g];
    const SharedVertices shared(s, t);
    SelfIntersection hit;
    hit.face_a = f;
    hit.face_b = g;
    bool meet = exact;
    if (shared.n == 2) {
      hit.kind = SelfIntersection::Kind::fold;
      // The shared edge as face f runs it, f's third vertex, g's third vertex.
      const int missing_f = 3 - shared.in_f[0] - shared.in_f[1],
                missing_g = 3 - shared.in_g[0] - shared.in_g[1];
      const unsigned ea = s[(missing_f + 1) % 3], eb = s[(missing_f + 2) % 3];
      hit.shared = {std::min(ea, eb), std::max(ea, eb)};
      // Exactly folded pairs (PMP) get the same point as nearly folded ones.
      const bool folded = triangles_fold_at_shared_edge(
          x_[ea], x_[eb], x_[s[missing_f]], x_[t[missing_g]],
          exact ? std::numeric_limits<double>::infinity() : tolerance_, &hit.point);
      meet = meet || folded;
      if (exact && !folded)
        hit.point = contact_point<Vec3>(triangle(f), triangle(g));
    } else if (shared.n == 3) {
      if (exact) // the same three vertices twice
        hit.point = contact_point<Vec3>(triangle(f), triangle(g));
    } else {
      if (shared.n == 1) {
        hit.kind = SelfIntersection::Kind::at_shared_vertex;
        hit.shared = {s[shared.in_f[0]], s[shared.in_f[0]]};
      }
      if (exact)
        hit.point = contact_point<Vec3>(triangle(f), triangle(g));
      else
        meet = coplanar_overlap(f, g, shared, &hit.point);
    }
    if (meet)
      found_.emplace(std::make_pair(f, g), hit);
  }

  std::vector<SelfIntersection> result() const {
    std::vector<SelfIntersection> hits;
    hits.reserve(found_.size());
    for (const auto &entry : found_)
      hits.push_back(entry.second);
    return hits;
  }

private:
  Kernel::Triangle_3 triangle(std::size_t f) const {
    const auto &t = faces_[f];
    return {point3(x_[t[0]]), point3(x_[t[1]]), point3(x_[t[2]])};
  }

  /// Faces f and g (no shared edge) lying in one plane to within the tolerance: do they overlap
  /// there (beyond their shared vertex, if any)? Decided with exact 2-D predicates on the
  /// faces projected into that plane.
  bool coplanar_overlap(std::size_t f, std::size_t g, const SharedVertices &shared,
                        Vec3 *point) const {
    const auto &s = faces_[f], &t = faces_[g];
    const Vec3 &mp = normals_[f], &mq = normals_[g];
    if (mp.isZero() || mq.isZero())
      return false; // degenerate: the validation rejects these before
    bool p_in_q_plane = true, q_in_p_plane = true;
    for (int k = 0; k < 3; ++k) {
      p_in_q_plane = p_in_q_plane && std::abs(mq.dot(x_[s[k]] - x_[t[0]])) <= tolerance_;
      q_in_p_plane = q_in_p_plane && std::abs(mp.dot(x_[t[k]] - x_[s[0]])) <= tolerance_;
    }
    if (!p_in_q_plane && !q_in_p_plane)
      return false;
    const PlaneFrame frame = p_in_q_plane ? PlaneFrame(x_[t[0]], mq) : PlaneFrame(x_[s[0]], mp);
    const Kernel::Triangle_2 p(frame(x_[s[0]]), frame(x_[s[1]]), frame(x_[s[2]])),
        q(frame(x_[t[0]]), frame(x_[t[1]]), frame(x_[t[2]]));
    if (p.is_degenerate() || q.is_degenerate())
      return false;
    bool meet;
    if (shared.n == 0)
      meet = CGAL::do_intersect(p, q);
    else {
      // As PMP does in 3-D: the wedges at the shared vertex overlap iff the edge opposite it of
      // one face meets the other face.
      const int a = shared.in_f[0], b = shared.in_g[0];
      meet = CGAL::do_intersect(p, Kernel::Segment_2(q[(b + 1) % 3], q[(b + 2) % 3])) ||
             CGAL::do_intersect(q, Kernel::Segment_2(p[(a + 1) % 3], p[(a + 2) % 3]));
    }
    if (meet && point) {
      *point = frame.back(contact_point<Vec2>(p, q));
    }
    return meet;
  }

  const std::vector<Vec3> &x_;
  const std::vector<std::array<unsigned, 3>> &faces_;
  double tolerance_;
  std::vector<Vec3> normals_; ///< unit normals of the faces (zero if degenerate)
  std::map<std::pair<std::size_t, std::size_t>, SelfIntersection> found_;
};

} // namespace

SurfaceGeometry surface_geometry(const TriangleSurface &surface) {
  const Mesh mesh = to_mesh(surface);
  SurfaceGeometry g;
  g.closed = CGAL::is_closed(mesh);
  if (g.closed && !mesh.is_empty()) {
    g.volume = PMP::volume(mesh);
    g.outward_oriented = PMP::is_outward_oriented(mesh);
  }
  return g;
}

std::vector<SelfIntersection> find_self_intersections(const TriangleSurface &surface,
                                                      double tolerance) {
  SelfIntersectionSearch search(surface, tolerance);
  if (surface.n_triangles() < 2)
    return search.result();
  const Mesh mesh = to_mesh(surface);

  // 1. Exact: PMP's box search and predicates.
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  for (const auto &[f, g] : pairs)
    search.consider(f.idx(), g.idx(), true);

  // 2. Tolerance: faces whose boxes, grown by the tolerance, overlap are tested for a coplanar
  // overlap or a fold.
  using Box =
      CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t,
                                                CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
  std::vector<Box> boxes;
  boxes.reserve(surface.n_triangles());
  for (std::size_t f = 0; f < surface.n_triangles(); ++f) {
    const auto &t = surface.triangles[f];
    Vec3 lo = surface.vertices[t[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(surface.vertices[t[k]]);
      hi = hi.cwiseMax(surface.vertices[t[k]]);
    }
    lo.array() -= tolerance;
    hi.array() += tolerance;
    boxes.emplace_back(CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]), f);
  }
  std::vector<const Box *> box_pointers;
  box_pointers.reserve(boxes.size());
  for (const Box &b : boxes)
    box_pointers.push_back(&b);
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
      box_pointers.begin(), box_pointers.end(),
      [&](const Box *a, const Box *b) { search.consider(a->info(), b->info(), false); },
      std::ptrdiff_t(2000)); // PMP's cutoff: below it, boxes are scanned instead of split
  return search.result();
}

bool triangles_fold_at_shared_edge(const Vec3 &a, const Vec3 &b, const Vec3 &c, const Vec3 &d,
                                   double tolerance, Vec3 *point) {
  const Vec3 e = b - a;
  const double length = e.norm();
  if (!(length > 0))
    return false;
  const Vec3 edge = e / length;
  // Components of c - a and d - a perpendicular to the edge: the two half-planes.
  const Vec3 uc = (c - a) - edge * edge.dot(c - a), ud = (d - a) - edge * edge.dot(d - a);
  const double lc = uc.norm(), ld = ud.norm();
  if (!(lc > 0 && ld > 0) || !(uc.dot(ud) > 0))
    return false; // on opposite sides of the edge: dihedral angle above 90 degrees
  // Distance of the nearer apex from the other's plane: min(|uc|, |ud|) sin(dihedral).
  const double sine = (uc / lc).cross(ud / ld).norm();
  if (std::min(lc, ld) * sine > tolerance)
    return false;
  if (point)
    *point = a + 0.5 * e + (lc < ld ? uc : ud) / 3;
  return true;
}

} // namespace roche::mesh
