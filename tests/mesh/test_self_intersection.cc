// Self-intersection detection (CGAL's exact predicates, mesh/surface_checks.h): pairs of faces on
// hand-made configurations, each searched as a two-face surface (crossing, disjoint, touching at
// a shared vertex only, coplanar overlapping and disjoint, folds), the whole-surface search on
// valid closed surfaces (icosphere, ellipsoid, a non-convex star-shaped body, the 31 158-face
// Phobos model: no false positive) and on a closed surface with a vertex pushed through the far
// side (found, the right faces named), a randomized comparison of the pair search with two
// independent brute-force references, and the exact volume and orientation of closed surfaces.
#include "base/errors.h"
#include "mesh/analytic_shapes.h"
#include "mesh/shape_reader.h"
#include "mesh/surface_checks.h"
#include "mesh/surface_validation.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>
#include <regex>
#include <set>
#include <sstream>

using namespace roche::mesh;

namespace {

const std::filesystem::path data_dir = std::filesystem::path(ROCHE_SOURCE_DIR) / "tests/mesh/data";

// Pair tests on unit-size triangles: faces within 1e-9 of one plane are coplanar, neighbours
// folded to within 1e-9 fold.
constexpr double tol = 1e-9;

using Triangle = std::array<Vec3, 3>;

Triangle tri(const Vec3 &a, const Vec3 &b, const Vec3 &c) {
  return {a, b, c};
}

// The unit right triangle in z = 0.
const Triangle base = tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});

/// Do faces p and q (no shared vertex) meet? The two-face surface searched as a whole surface is;
/// `at`: the point reported.
bool pair_intersects(const Triangle &p, const Triangle &q, double tolerance, Vec3 *at = nullptr) {
  TriangleSurface s;
  s.vertices = {p[0], p[1], p[2], q[0], q[1], q[2]};
  s.triangles = {{0, 1, 2}, {3, 4, 5}};
  const auto found = find_self_intersections(s, tolerance);
  if (found.empty())
    return false;
  EXPECT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, SelfIntersection::Kind::crossing);
  if (at)
    *at = found[0].point;
  return true;
}

/// Faces p and q share their first vertex, p[0] == q[0] (one vertex of the two-face surface):
/// do they meet anywhere else?
bool pair_crosses_beyond_shared_vertex(const Triangle &p, const Triangle &q, double tolerance,
                                       Vec3 *at = nullptr) {
  TriangleSurface s;
  s.vertices = {p[0], p[1], p[2], q[1], q[2]};
  s.triangles = {{0, 1, 2}, {0, 3, 4}};
  const auto found = find_self_intersections(s, tolerance);
  if (found.empty())
    return false;
  EXPECT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, SelfIntersection::Kind::at_shared_vertex);
  EXPECT_EQ(found[0].shared[0], 0u);
  if (at)
    *at = found[0].point;
  return true;
}

// ---- Brute-force references (independent of the tested interval-overlap / 2-D code) ----------

/// Separating-axis test of two closed triangles: the largest gap between their projections over
/// the complete set of candidate axes (both normals, the nine edge-edge cross products and the
/// six in-plane edge normals, which cover coplanar pairs). > 0: apart; <= 0: they meet.
/// `coplanar`: only the in-plane axes (complete for coplanar pairs, whose gap along the normal
/// is 0 to rounding and would leave every overlapping pair undecided).
double separating_gap(const Triangle &p, const Triangle &q, bool coplanar = false) {
  const Vec3 np = (p[1] - p[0]).cross(p[2] - p[0]), nq = (q[1] - q[0]).cross(q[2] - q[0]);
  std::vector<Vec3> axes;
  if (!coplanar)
    axes = {np, nq};
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = p[(i + 1) % 3] - p[i];
    axes.push_back(np.cross(e));
    for (int j = 0; j < 3 && !coplanar; ++j)
      axes.push_back(e.cross(q[(j + 1) % 3] - q[j]));
  }
  for (int j = 0; j < 3; ++j)
    axes.push_back(nq.cross(q[(j + 1) % 3] - q[j]));
  double gap = -std::numeric_limits<double>::max();
  for (const Vec3 &axis : axes) {
    if (axis.norm() < 1e-9)
      continue;
    const Vec3 a = axis.normalized();
    double p_lo = 1e300, p_hi = -1e300, q_lo = 1e300, q_hi = -1e300;
    for (int k = 0; k < 3; ++k) {
      p_lo = std::min(p_lo, a.dot(p[k]));
      p_hi = std::max(p_hi, a.dot(p[k]));
      q_lo = std::min(q_lo, a.dot(q[k]));
      q_hi = std::max(q_hi, a.dot(q[k]));
    }
    gap = std::max(gap, std::max(q_lo - p_hi, p_lo - q_hi));
  }
  return gap;
}

/// Segment s0-s1 against triangle t by solving s0 + l (s1 - s0) = t0 + b (t1 - t0) + c (t2 - t0)
/// (Cramer's rule). Returns -1 when the segment is parallel to the plane (no answer), else 0/1.
int segment_hits_triangle(const Vec3 &s0, const Vec3 &s1, const Triangle &t) {
  Eigen::Matrix3d m;
  m.col(0) = s0 - s1;
  m.col(1) = t[1] - t[0];
  m.col(2) = t[2] - t[0];
  const double det = m.determinant();
  if (std::abs(det) < 1e-12)
    return -1;
  const Vec3 r = s0 - t[0];
  auto solve = [&](int column) {
    Eigen::Matrix3d mk = m;
    mk.col(column) = r;
    return mk.determinant() / det;
  };
  const double l = solve(0), b = solve(1), c = solve(2);
  return l >= 0 && l <= 1 && b >= 0 && c >= 0 && b + c <= 1;
}

/// Non-coplanar triangles meet iff an edge of one hits the other. -1: undecided (parallel edge).
int edges_hit(const Triangle &p, const Triangle &q) {
  bool hit = false;
  for (int pass = 0; pass < 2; ++pass) {
    const Triangle &a = pass ? q : p, &b = pass ? p : q;
    for (int k = 0; k < 3; ++k) {
      const int h = segment_hits_triangle(a[k], a[(k + 1) % 3], b);
      if (h < 0)
        return -1;
      hit = hit || h == 1;
    }
  }
  return hit;
}

Eigen::Matrix3d random_rotation(std::mt19937 &rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

std::string obj_of(const TriangleSurface &s) {
  std::ostringstream out;
  out.precision(17);
  out << "# test surface\n";
  for (const auto &v : s.vertices)
    out << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto &t : s.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return out.str();
}

double diagonal(const TriangleSurface &s) {
  Vec3 lo = s.vertices[0], hi = lo;
  for (const auto &v : s.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).norm();
}

} // namespace

// ---- Pairs without a shared vertex -------------------------------------------------------------

TEST(SelfIntersection, CrossingTrianglesIntersect) {
  Vec3 at;
  // A vertical triangle in the plane y = 0.25 cutting through the base: on the common line the
  // base spans x in [0, 0.75] and the other [0.2, 2): overlap [0.2, 0.75].
  EXPECT_TRUE(pair_intersects(base, tri({0.2, 0.25, -1}, {0.2, 0.25, 1}, {2, 0.25, 0}), tol, &at));
  EXPECT_NEAR(at[1], 0.25, 1e-12);
  EXPECT_NEAR(at[2], 0, 1e-12);
  EXPECT_GE(at[0], 0.2 - 1e-12);
  EXPECT_LE(at[0], 0.75 + 1e-12);
  // One edge piercing the interior (no vertex of either inside the other).
  EXPECT_TRUE(pair_intersects(base, tri({0.3, 0.3, -1}, {0.3, 0.3, 1}, {-1, -1, 0.5}), tol));
  // Two links of a chain: each triangle pierces the other through one edge.
  EXPECT_TRUE(pair_intersects(tri({-1, 0, 0}, {1, 0, 0}, {0, 2, 0}),
                              tri({0, 1, -1}, {0, 1, 1}, {0, -1, 0}), tol, &at));
  EXPECT_NEAR(at[0], 0, 1e-12);
  // A vertex touching the interior, and an edge lying across the interior: contact counts.
  EXPECT_TRUE(pair_intersects(base, tri({0.2, 0.2, 0}, {0.2, 0.2, 1}, {0.5, 0.1, 1}), tol));
  EXPECT_TRUE(pair_intersects(base, tri({-1, 0.3, 0}, {2, 0.3, 0}, {0.5, 0.3, 1}), tol));
  // Exact predicates: touching is decided exactly, the tolerance is for coplanar faces only. A
  // vertex on the base (above) meets it; 0.1 tol and 10 tol above the base are gaps.
  EXPECT_FALSE(
      pair_intersects(base, tri({0.2, 0.2, 0.1 * tol}, {0.2, 0.2, 1}, {0.5, 0.1, 1}), tol));
  EXPECT_FALSE(pair_intersects(base, tri({0.2, 0.2, 10 * tol}, {0.2, 0.2, 1}, {0.5, 0.1, 1}), tol));
  // The same near-touching face lying in the base's plane (to within 0.1 tol) overlaps it.
  EXPECT_TRUE(pair_intersects(
      base, tri({0.2, 0.2, 0.1 * tol}, {0.6, 0.2, 0.1 * tol}, {0.2, 0.6, 0.1 * tol}), tol));
}

TEST(SelfIntersection, DisjointTrianglesDoNotIntersect) {
  // Parallel, 0.1 above.
  EXPECT_FALSE(pair_intersects(base, tri({0, 0, 0.1}, {1, 0, 0.1}, {0, 1, 0.1}), tol));
  // Each crosses the other's plane, but the sections are apart on the common line: the base
  // spans x in [0, 0.75] at y = 0.25, the other [0.9, 2).
  EXPECT_FALSE(pair_intersects(base, tri({0.9, 0.25, -1}, {0.9, 0.25, 1}, {2, 0.25, 0}), tol));
  // Crossing the base's plane outside the base, over its hypotenuse.
  EXPECT_FALSE(pair_intersects(base, tri({0.6, 0.6, -1}, {0.6, 0.6, 1}, {2, 2, 0}), tol));
  // Overlapping bounding boxes, no contact.
  EXPECT_FALSE(pair_intersects(base, tri({0.9, 0.9, -0.5}, {0.9, 0.9, 0.5}, {0.3, 0.9, 0.5}), tol));
}

TEST(SelfIntersection, CoplanarOverlappingTrianglesIntersect) {
  Vec3 at;
  // Star of David: no vertex of either inside the other, six edge crossings.
  const Triangle up = tri({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0});
  const Triangle down = tri({0, 0.6, 0}, {0.5, -0.3, 0}, {1, 0.6, 0});
  EXPECT_TRUE(pair_intersects(up, down, tol, &at));
  EXPECT_NEAR(at[2], 0, 1e-15);
  // One inside the other; edges overlapping along a segment; a vertex on an edge.
  EXPECT_TRUE(pair_intersects(base, tri({0.1, 0.1, 0}, {0.3, 0.1, 0}, {0.1, 0.3, 0}), tol, &at));
  EXPECT_TRUE(pair_intersects(base, tri({0.2, 0, 0}, {0.8, 0, 0}, {0.5, -1, 0}), tol));
  EXPECT_TRUE(pair_intersects(base, tri({0.5, 0, 0}, {1, -1, 0}, {0, -1, 0}), tol));
  // Coplanar to rounding after a rotation and a shift.
  std::mt19937 rng(7);
  const Eigen::Matrix3d r = random_rotation(rng);
  const Vec3 shift(3, -2, 5);
  auto moved = [&](const Triangle &t) {
    return tri(r * t[0] + shift, r * t[1] + shift, r * t[2] + shift);
  };
  EXPECT_TRUE(pair_intersects(moved(up), moved(down), tol));
}

TEST(SelfIntersection, CoplanarDisjointTrianglesDoNotIntersect) {
  // Beyond the hypotenuse x + y = 1 (the nearest vertex has x + y = 1.2), boxes overlapping.
  EXPECT_FALSE(pair_intersects(base, tri({0.6, 0.6, 0}, {1.5, 0.6, 0}, {0.6, 1.5, 0}), tol));
  // Beside the base, 1e-6 apart.
  EXPECT_FALSE(pair_intersects(base, tri({-1e-6, 0, 0}, {-1e-6, 1, 0}, {-1, 0.5, 0}), tol));
  std::mt19937 rng(11);
  const Eigen::Matrix3d r = random_rotation(rng);
  EXPECT_FALSE(pair_intersects(
      tri(r * base[0], r * base[1], r * base[2]),
      tri(r * Vec3(0.6, 0.6, 0), r * Vec3(1.5, 0.6, 0), r * Vec3(0.6, 1.5, 0)), tol));
}

// ---- Pairs sharing one vertex ------------------------------------------------------------------

TEST(SelfIntersection, TouchingAtASharedVertexOnlyIsValid) {
  const Vec3 o(0, 0, 0);
  // Cube corner: faces of different sides meeting only at the corner (one edge of the second
  // lies in the first's plane).
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, {1, 0, 0}, {1, 1, 0}),
                                                 tri(o, {0, 1, 1}, {0, 0, 1}), tol));
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, {1, 0, 0}, {1, 1, 0}),
                                                 tri(o, {1, 0, 1}, {0, 0, 1}), tol));
  // Flat fan: wedges [0, 60] and [120, 180] degrees of one plane.
  auto at_angle = [](double degrees) {
    return Vec3(std::cos(degrees * M_PI / 180), std::sin(degrees * M_PI / 180), 0);
  };
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, at_angle(0), at_angle(60)),
                                                 tri(o, at_angle(120), at_angle(180)), tol));
  // Wedges touching along a ray only in opposite directions (a straight line through o).
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, at_angle(0), at_angle(60)),
                                                 tri(o, at_angle(180), at_angle(240)), tol));
  // Saddle: opposite faces of a monkey-saddle-like fan, one up, one down.
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, {1, 0, 0.5}, {0, 1, -0.5}),
                                                 tri(o, {-1, 0, 0.5}, {0, -1, -0.5}), tol));
  // Non-adjacent faces of a sharp cone (spike) at o.
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, {0.1, 0, -1}, {0, 0.1, -1}),
                                                 tri(o, {-0.1, 0, -1}, {0, -0.1, -1}), tol));
}

TEST(SelfIntersection, CrossingThroughASharedVertexIsFound) {
  const Vec3 o(0, 0, 0);
  Vec3 at;
  // The second's plane x = y cuts the base along o-(0.5, 0.5, 0); the second meets z = 0 along
  // o-(1, 1, 0): they overlap on o-(0.5, 0.5, 0).
  EXPECT_TRUE(pair_crosses_beyond_shared_vertex(tri(o, {1, 0, 0}, {0, 1, 0}),
                                                tri(o, {1, 1, 1}, {1, 1, -1}), tol, &at));
  EXPECT_NEAR(at[0], at[1], 1e-12);
  EXPECT_GT(at[0], 0.1);
  EXPECT_LT(at[0], 0.5);
  // Same planes, the second turned the other way: it meets z = 0 along o-(-1, -1, 0), apart.
  EXPECT_FALSE(pair_crosses_beyond_shared_vertex(tri(o, {1, 0, 0}, {0, 1, 0}),
                                                 tri(o, {-1, -1, 1}, {-1, -1, -1}), tol));
  // Coplanar overlapping wedges [0, 60] and [30, 90] degrees, and one wedge inside the other.
  auto at_angle = [](double degrees, double r = 1) {
    return Vec3(r * std::cos(degrees * M_PI / 180), r * std::sin(degrees * M_PI / 180), 0);
  };
  EXPECT_TRUE(pair_crosses_beyond_shared_vertex(tri(o, at_angle(0), at_angle(60)),
                                                tri(o, at_angle(30), at_angle(90)), tol));
  EXPECT_TRUE(pair_crosses_beyond_shared_vertex(tri(o, at_angle(0), at_angle(60)),
                                                tri(o, at_angle(20, 3), at_angle(40, 3)), tol));
  // Edges along the same ray from o (overlapping along it).
  EXPECT_TRUE(pair_crosses_beyond_shared_vertex(tri(o, at_angle(0), at_angle(60)),
                                                tri(o, at_angle(300), at_angle(0, 2)), tol));
}

// ---- Pairs sharing an edge ---------------------------------------------------------------------

TEST(SelfIntersection, FoldAtASharedEdge) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.3, 1, 0);
  // Folded flat onto the first (dihedral 0): found.
  EXPECT_TRUE(triangles_fold_at_shared_edge(a, b, c, {0.6, 0.4, 0}, tol));
  EXPECT_TRUE(triangles_fold_at_shared_edge(a, b, c, {0.6, 0.4, 1e-11}, tol)); // within 1e-9
  // Flat continuation (dihedral 180), a right angle, a sharp 0.1-degree crease: valid.
  EXPECT_FALSE(triangles_fold_at_shared_edge(a, b, c, {0.6, -0.4, 0}, tol));
  EXPECT_FALSE(triangles_fold_at_shared_edge(a, b, c, {0.6, 0, 1}, tol));
  const double crease = 0.1 * M_PI / 180;
  EXPECT_FALSE(
      triangles_fold_at_shared_edge(a, b, c, {0.6, std::cos(crease), std::sin(crease)}, tol));
}

// ---- Whole surfaces ----------------------------------------------------------------------------

TEST(SelfIntersection, ValidClosedSurfacesHaveNone) {
  for (unsigned n : {1u, 3u, 5u}) {
    const TriangleSurface s = icosphere(n);
    EXPECT_TRUE(find_self_intersections(s, 1e-9 * diagonal(s)).empty()) << "icosphere " << n;
  }
  const TriangleSurface e = ellipsoid_surface({13e3, 11e3, 9e3}, 5);
  EXPECT_TRUE(find_self_intersections(e, 1e-9 * diagonal(e)).empty());
  // Star-shaped but far from convex (radius 0.3 to 1.7 at random vertices): still embedded.
  TriangleSurface star = icosphere(4);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> radius(0.3, 1.7);
  for (auto &v : star.vertices)
    v *= radius(rng);
  EXPECT_TRUE(find_self_intersections(star, 1e-9 * diagonal(star)).empty());
  // Through validate_surface: the OBJ of the star passes.
  EXPECT_NO_THROW(validate_surface(parse_obj(obj_of(star), "star.obj"), 1e3));
}

TEST(SelfIntersection, PhobosModelHasNone) {
  const RawSurface raw = read_shape_file("/usr/share/stellarium/models/m1phobos.obj.gz");
  const TriangleSurface s = validate_surface(raw, 1.0); // file units (km)
  ASSERT_EQ(s.n_triangles(), 31158u);
  EXPECT_TRUE(find_self_intersections(s, 1e-9 * diagonal(s)).empty());
  // CGAL's interval filters switch the rounding mode; it must be back to nearest afterwards
  // (every later computation relies on it).
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(SelfIntersection, VertexPushedThroughTheFarSideIsFound) {
  // Icosphere (1280 faces); vertex 0 moved from u to -1.2 u: its fan of spikes runs through the
  // body and out through the faces about -u.
  TriangleSurface s = icosphere(3);
  const Vec3 u = s.vertices[0];
  s.vertices[0] = -1.2 * u;
  const auto found = find_self_intersections(s, 1e-9 * diagonal(s));
  ASSERT_FALSE(found.empty());
  auto has_pushed_vertex = [&](std::size_t f) {
    const auto &t = s.triangles[f];
    return t[0] == 0 || t[1] == 0 || t[2] == 0;
  };
  auto on_far_side = [&](std::size_t f) {
    for (unsigned v : s.triangles[f])
      if (v != 0 && !(s.vertices[v].dot(u) < 0))
        return false;
    return true;
  };
  for (const auto &hit : found) {
    SCOPED_TRACE(std::to_string(hit.face_a) + " " + std::to_string(hit.face_b));
    EXPECT_EQ(hit.kind, SelfIntersection::Kind::crossing);
    EXPECT_LT(hit.face_a, hit.face_b);
    // One of the pushed vertex's faces against a face of the far side, met near -u.
    EXPECT_TRUE((has_pushed_vertex(hit.face_a) && on_far_side(hit.face_b)) ||
                (has_pushed_vertex(hit.face_b) && on_far_side(hit.face_a)));
    EXPECT_LT((hit.point + u).norm(), 0.35);
  }
  // Through the validation: one line naming the first pair as "face N (line L)".
  const RawSurface raw = parse_obj(obj_of(s), "pushed.obj");
  try {
    validate_surface(raw, 1e3);
    ADD_FAILURE() << "no error";
  } catch (const roche::InputError &e) {
    const std::string message = e.what();
    std::ostringstream expected;
    expected << "pushed.obj: self-intersecting surface: " << raw.face_location(found[0].face_a)
             << " crosses " << raw.face_location(found[0].face_b) << " near (";
    EXPECT_EQ(message.find(expected.str()), 0u) << message;
    EXPECT_TRUE(std::regex_search(message, std::regex("\\) km \\(and [0-9]+ more intersecting")))
        << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
    // OBJ line of face f: the comment, the vertices, then faces in order.
    EXPECT_EQ(raw.face_location(found[0].face_a),
              "face " + std::to_string(found[0].face_a + 1) + " (line " +
                  std::to_string(found[0].face_a + 2 + s.n_vertices()) + ")");
  }
}

TEST(SelfIntersection, FaceFoldedOntoItsNeighbourIsFound) {
  // Icosphere (320 faces); vertex 0 moved into the plane of the face g across the far edge of
  // one of its faces f0, onto g's side of that edge: f0 folds onto g (dihedral angle 0).
  TriangleSurface s = icosphere(2);
  std::size_t f0 = 0;
  while (std::find(s.triangles[f0].begin(), s.triangles[f0].end(), 0u) == s.triangles[f0].end())
    ++f0;
  const auto &t = s.triangles[f0];
  const int k = static_cast<int>(std::find(t.begin(), t.end(), 0u) - t.begin());
  const unsigned ea = t[(k + 1) % 3], eb = t[(k + 2) % 3];
  // The neighbour across edge ea-eb and its third vertex.
  std::size_t g = 0;
  unsigned third = 0;
  for (std::size_t f = 0; f < s.n_triangles(); ++f) {
    if (f == f0)
      continue;
    const auto &r = s.triangles[f];
    if (std::count(r.begin(), r.end(), ea) && std::count(r.begin(), r.end(), eb)) {
      g = f;
      for (unsigned v : r)
        if (v != ea && v != eb)
          third = v;
    }
  }
  // Vertex 0 halfway between the edge's midpoint and g's third vertex: inside g.
  s.vertices[0] = 0.5 * (0.5 * (s.vertices[ea] + s.vertices[eb]) + s.vertices[third]);
  const auto found = find_self_intersections(s, 1e-9 * diagonal(s));
  ASSERT_FALSE(found.empty());
  bool fold_found = false;
  for (const auto &hit : found)
    if (hit.kind == SelfIntersection::Kind::fold && std::min(f0, g) == hit.face_a &&
        std::max(f0, g) == hit.face_b) {
      fold_found = true;
      EXPECT_EQ(hit.shared[0], std::min(ea, eb));
      EXPECT_EQ(hit.shared[1], std::max(ea, eb));
    }
  EXPECT_TRUE(fold_found);
  const RawSurface raw = parse_obj(obj_of(s), "folded.obj");
  try {
    validate_surface(raw, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const roche::InputError &e) {
    EXPECT_TRUE(std::regex_search(
        e.what(), std::regex("folded\\.obj: self-intersecting surface: face [0-9]+ \\(line "
                             "[0-9]+\\) (crosses|folds onto) face [0-9]+ \\(line [0-9]+\\).* m")))
        << e.what();
  }
}

TEST(SelfIntersection, SelfIntersectingFileIsRejected) {
  // tests/mesh/data/self_intersecting.obj, also run through `roche mesh` (CMakeLists.txt).
  try {
    validate_surface(read_shape_file(data_dir / "self_intersecting.obj"), 1e3);
    ADD_FAILURE() << "no error";
  } catch (const roche::InputError &e) {
    const std::string message = e.what();
    EXPECT_TRUE(
        std::regex_search(message, std::regex("self_intersecting\\.obj: self-intersecting surface: "
                                              "face 1 \\(line 11\\) crosses face 3 \\(line 13\\) "
                                              "near \\([0-9.]+, 3.33333, 0\\) km \\(and 5 more "
                                              "intersecting face pairs\\)$")))
        << message;
  }
}

TEST(SelfIntersection, NonConvexPolygonIsNamed) {
  // A 10 km cube whose top quad 5 9 7 8 has its vertex 9 at (3, 6, 10), inside the triangle
  // 5 7 8: the reader's fan triangles 5 9 7 and 5 7 8 fold onto each other across 5-7.
  const std::string obj = "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nv 0 0 10\nv 10 0 10\n"
                          "v 10 10 10\nv 0 10 10\nv 3 6 10\n"
                          "f 1 4 3 2\nf 5 9 7 8\nf 5 6 9\nf 6 7 9\nf 1 2 6 5\nf 2 3 7 6\n"
                          "f 3 4 8 7\nf 4 1 5 8\n";
  try {
    validate_surface(parse_obj(obj, "dart.obj"), 1e3);
    ADD_FAILURE() << "no error";
  } catch (const roche::InputError &e) {
    EXPECT_TRUE(std::regex_search(
        e.what(),
        std::regex("dart\\.obj: self-intersecting surface: face 2 \\(line 11\\) folds "
                   "onto face 2 \\(line 11\\) across edge \\(5, 7\\) \\(two triangles "
                   "of one non-convex or non-planar polygon\\) near \\(4\\.5, 5\\.5, 10\\) "
                   "km")))
        << e.what();
  }
}

// ---- Randomized: triangles_intersect against brute force --------------------------------------

TEST(SelfIntersection, RandomPairsAgreeWithBruteForce) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> unit(0, 1);
  auto random_point = [&] { return Vec3(unit(rng), unit(rng), unit(rng)); };
  // Pairs whose separating-axis gap is within 1e-7 of zero are too close to call; skipped.
  const double ambiguous = 1e-7;
  int n_generic = 0, n_coplanar = 0, n_meet = 0, n_apart = 0, n_skipped = 0, n_edge_checked = 0,
      n_coplanar_meet = 0;
  for (int trial = 0; trial < 30000; ++trial) {
    Triangle p, q;
    const bool coplanar = trial % 3 == 2;
    if (!coplanar) {
      p = tri(random_point(), random_point(), random_point());
      q = tri(random_point(), random_point(), random_point());
    } else {
      // Both in one random plane (coplanar to rounding).
      const Eigen::Matrix3d r = random_rotation(rng);
      const Vec3 shift = random_point();
      auto in_plane = [&] { return Vec3(r * Vec3(unit(rng), unit(rng), 0) + shift); };
      p = tri(in_plane(), in_plane(), in_plane());
      q = tri(in_plane(), in_plane(), in_plane());
    }
    // Skip slivers (the validation rejects near-degenerate faces; here: area > 1e-3).
    if ((p[1] - p[0]).cross(p[2] - p[0]).norm() < 2e-3 ||
        (q[1] - q[0]).cross(q[2] - q[0]).norm() < 2e-3)
      continue;
    const double gap = separating_gap(p, q, coplanar);
    if (std::abs(gap) < ambiguous) {
      ++n_skipped;
      continue;
    }
    const bool reference = gap < 0;
    const bool tested = pair_intersects(p, q, 1e-12);
    ASSERT_EQ(tested, reference) << "trial " << trial << " gap " << gap;
    ASSERT_EQ(pair_intersects(q, p, 1e-12), reference) << "trial " << trial << " swapped";
    if (!coplanar) {
      ++n_generic;
      const int edges = edges_hit(p, q);
      if (edges >= 0) {
        ++n_edge_checked;
        ASSERT_EQ(edges == 1, reference) << "trial " << trial;
      }
    } else {
      ++n_coplanar;
      n_coplanar_meet += reference;
    }
    (reference ? n_meet : n_apart)++;
  }
  std::cout << n_generic << " generic and " << n_coplanar << " coplanar pairs (" << n_meet
            << " meeting, " << n_coplanar_meet << " of them coplanar; " << n_apart << " apart), "
            << n_edge_checked << " also by segment-triangle; " << n_skipped
            << " too close to call\n";
  EXPECT_GT(n_generic, 15000);
  EXPECT_GT(n_coplanar, 7000);
  EXPECT_GT(n_meet, 3000);
  EXPECT_GT(n_coplanar_meet, 1000);
  EXPECT_GT(n_coplanar - n_coplanar_meet, 1000);
  EXPECT_GT(n_apart, 3000);
  EXPECT_LT(n_skipped, 100);
}

TEST(SelfIntersection, RandomSharedVertexPairsAgreeWithBruteForce) {
  // Triangles (v, a, b) and (v, c, d) meet away from v iff the triangles with their corner at v
  // cut off (the quadrilaterals a, b, v + s (b - v), v + s (a - v), as two triangles each) meet,
  // for a small cut s: checked by the separating-axis reference at s = 1e-3 and 1e-5, pairs
  // where the two disagree or the gap is within 1e-9 skipped.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1, 1);
  auto random_point = [&] { return Vec3(unit(rng), unit(rng), unit(rng)); };
  auto cut_meet = [](const Triangle &p, const Triangle &q, double s, bool coplanar, double *gap) {
    auto halves = [s](const Triangle &t) {
      const Vec3 a2 = t[0] + s * (t[1] - t[0]), b2 = t[0] + s * (t[2] - t[0]);
      return std::array<Triangle, 2>{tri(t[1], t[2], b2), tri(t[1], b2, a2)};
    };
    double g = std::numeric_limits<double>::max();
    for (const auto &x : halves(p))
      for (const auto &y : halves(q))
        g = std::min(g, separating_gap(x, y, coplanar));
    *gap = g;
    return g < 0;
  };
  int n_checked = 0, n_meet = 0, n_skipped = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    const Vec3 v = random_point();
    Triangle p = tri(v, random_point(), random_point()), q = tri(v, random_point(), random_point());
    const bool coplanar = trial % 2 == 1;
    if (coplanar) { // flatten everything onto the plane z = v_z, then rotate
      const Eigen::Matrix3d r = random_rotation(rng);
      for (Triangle *t : {&p, &q})
        for (auto &x : *t)
          x = r * Vec3(x[0], x[1], v[2]);
    }
    if ((p[1] - p[0]).cross(p[2] - p[0]).norm() < 2e-2 ||
        (q[1] - q[0]).cross(q[2] - q[0]).norm() < 2e-2)
      continue;
    double gap_coarse, gap_fine;
    const bool coarse = cut_meet(p, q, 1e-3, coplanar, &gap_coarse),
               fine = cut_meet(p, q, 1e-5, coplanar, &gap_fine);
    if (coarse != fine || std::abs(gap_fine) < 1e-9) {
      ++n_skipped;
      continue;
    }
    ASSERT_EQ(pair_crosses_beyond_shared_vertex(p, q, 1e-12), fine)
        << "trial " << trial << " gap " << gap_fine;
    ASSERT_EQ(pair_crosses_beyond_shared_vertex(q, p, 1e-12), fine) << "trial " << trial;
    ++n_checked;
    n_meet += fine;
  }
  std::cout << n_checked << " shared-vertex pairs (" << n_meet << " crossing), " << n_skipped
            << " too close to call\n";
  EXPECT_GT(n_checked, 6000);
  EXPECT_GT(n_meet, 1000);
  EXPECT_GT(n_checked - n_meet, 1000);
  EXPECT_LT(n_skipped, 200);
}

// ---- Closedness, volume and orientation (surface_geometry) ------------------------------------

TEST(SurfaceGeometry, VolumeAndOrientationOfClosedSurfaces) {
  // The level-5 icosphere (unit circumradius) is inscribed in the unit sphere: its volume is
  // below 4 pi/3 by the sagitta of its ~0.03-rad faces, under 0.1 %.
  const double sphere = 4 * M_PI / 3;
  const TriangleSurface s = icosphere(5);
  const SurfaceGeometry g = surface_geometry(s);
  EXPECT_TRUE(g.closed);
  EXPECT_TRUE(g.outward_oriented);
  EXPECT_LT(g.volume, sphere);
  EXPECT_GT(g.volume, (1 - 1e-3) * sphere);
  // The ellipsoid surface is the icosphere scaled by the semi-axes: volume times a b c.
  const TriangleSurface e = ellipsoid_surface({13e3, 11e3, 9e3}, 5);
  EXPECT_NEAR(surface_geometry(e).volume, g.volume * 13e3 * 11e3 * 9e3, 1e-12 * 13e3 * 11e3 * 9e3);
  // Inside out (every face turned round): the same volume negative, not outward.
  TriangleSurface inverted = s;
  for (auto &t : inverted.triangles)
    std::swap(t[1], t[2]);
  const SurfaceGeometry gi = surface_geometry(inverted);
  EXPECT_TRUE(gi.closed);
  EXPECT_FALSE(gi.outward_oriented);
  EXPECT_NEAR(gi.volume, -g.volume, 1e-12);
  // A 10-unit cube far from the origin: volume 1000 exactly representable.
  const std::string cube = "v 100 0 0\nv 110 0 0\nv 110 10 0\nv 100 10 0\n"
                           "v 100 0 10\nv 110 0 10\nv 110 10 10\nv 100 10 10\n"
                           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  const TriangleSurface c = validate_surface(parse_obj(cube, "cube.obj"), 1.0);
  EXPECT_NEAR(surface_geometry(c).volume, 1000, 1e-9);
  // One face taken away: open, and no volume is claimed.
  TriangleSurface open = s;
  open.triangles.pop_back();
  const SurfaceGeometry go = surface_geometry(open);
  EXPECT_FALSE(go.closed);
  EXPECT_EQ(go.volume, 0);
}

TEST(SurfaceGeometry, InsideOutFileIsFlipped) {
  // The unit icosphere written with every face turned round: validation flips it back and says
  // so; the volume through the exact checks is then positive.
  TriangleSurface inverted = icosphere(2);
  for (auto &t : inverted.triangles)
    std::swap(t[1], t[2]);
  ValidationReport report;
  const TriangleSurface s =
      validate_surface(parse_obj(obj_of(inverted), "inside_out.obj"), 1.0, &report);
  EXPECT_TRUE(report.orientation_flipped);
  EXPECT_GT(surface_geometry(s).volume, 0);
  EXPECT_TRUE(surface_geometry(s).outward_oriented);
}
