#include "mesh/surface_self_intersection.h"

#include "mesh/surface_locator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace roche::mesh {

namespace {

using Vec2 = Eigen::Vector2d;

double cross2(const Vec2 &a, const Vec2 &b) {
  return a[0] * b[1] - a[1] * b[0];
}

/// -1, 0 or +1: the side of a plane a signed distance `d` puts a point on, 0 within `tolerance`.
int side(double d, double tolerance) {
  return d > tolerance ? 1 : d < -tolerance ? -1 : 0;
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
  Vec2 operator()(const Vec3 &x) const {
    const Vec3 r = x - origin;
    return {r.dot(u), r.dot(w)};
  }
  Vec3 back(const Vec2 &x) const { return origin + x[0] * u + x[1] * w; }
};

double point_segment_distance(const Vec2 &p, const Vec2 &a, const Vec2 &b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Do segments ab and cd (2-D) cross or come within `tolerance`? `at`: a common point.
bool segments_meet(const Vec2 &a, const Vec2 &b, const Vec2 &c, const Vec2 &d, double tolerance,
                   Vec2 *at) {
  const double lab = (b - a).norm(), lcd = (d - c).norm();
  if (lab > 0 && lcd > 0) {
    // Signed distances of c, d from line ab and of a, b from line cd.
    const double sc = cross2(b - a, c - a) / lab, sd = cross2(b - a, d - a) / lab;
    const double sa = cross2(d - c, a - c) / lcd, sb = cross2(d - c, b - c) / lcd;
    if (((sc > 0 && sd < 0) || (sc < 0 && sd > 0)) && ((sa > 0 && sb < 0) || (sa < 0 && sb > 0))) {
      *at = a + (b - a) * (sa / (sa - sb));
      return true;
    }
  }
  // Otherwise they meet only if an endpoint is within the tolerance of the other segment.
  const Vec2 *points[4] = {&a, &b, &c, &d};
  const double distances[4] = {point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                               point_segment_distance(c, a, b), point_segment_distance(d, a, b)};
  const int k = static_cast<int>(std::min_element(distances, distances + 4) - distances);
  if (distances[k] > tolerance)
    return false;
  *at = *points[k];
  return true;
}

/// Is p inside the 2-D triangle t, or within `tolerance` of it (edge lines pushed out)?
bool point_in_triangle(const Vec2 &p, const std::array<Vec2, 3> &t, double tolerance) {
  const double orientation = cross2(t[1] - t[0], t[2] - t[0]) > 0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    const Vec2 &a = t[k], &b = t[(k + 1) % 3];
    const double length = (b - a).norm();
    if (!(length > 0))
      return false;
    if (orientation * cross2(b - a, p - a) / length < -tolerance)
      return false;
  }
  return true;
}

/// Does segment ab meet the 2-D triangle t (within `tolerance`)?
bool segment_meets_triangle(const Vec2 &a, const Vec2 &b, const std::array<Vec2, 3> &t,
                            double tolerance, Vec2 *at) {
  if (point_in_triangle(a, t, tolerance)) {
    *at = a;
    return true;
  }
  if (point_in_triangle(b, t, tolerance)) {
    *at = b;
    return true;
  }
  for (int k = 0; k < 3; ++k)
    if (segments_meet(a, b, t[k], t[(k + 1) % 3], tolerance, at))
      return true;
  return false;
}

/// Coplanar triangles (2-D): does one contain a vertex of the other, or do two edges meet?
bool coplanar_triangles_meet(const std::array<Vec2, 3> &p, const std::array<Vec2, 3> &q,
                             double tolerance, Vec2 *at) {
  for (int k = 0; k < 3; ++k) {
    if (point_in_triangle(p[k], q, tolerance)) {
      *at = p[k];
      return true;
    }
    if (point_in_triangle(q[k], p, tolerance)) {
      *at = q[k];
      return true;
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3], tolerance, at))
        return true;
  return false;
}

std::array<Vec2, 3> project(const PlaneFrame &frame, const Triangle &t) {
  return {frame(t[0]), frame(t[1]), frame(t[2])};
}

Vec3 unit_normal(const Triangle &t) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double length = n.norm();
  return length > 0 ? Vec3(n / length) : Vec3::Zero();
}

/// The segment in which triangle t meets a plane, from the signed distances d of its vertices to
/// that plane, as parameters along `direction` from `origin` and end points: the exact section
/// (edge crossings, vertices on the plane) when the triangle reaches the plane, else its vertices
/// within `tolerance` of it.
struct PlaneSection {
  double lo = 0, hi = 0;
  Vec3 lo_point, hi_point;
  bool empty = true;
  void add(const Vec3 &x, const Vec3 &origin, const Vec3 &direction) {
    const double s = direction.dot(x - origin);
    if (empty || s < lo) {
      lo = s;
      lo_point = x;
    }
    if (empty || s > hi) {
      hi = s;
      hi_point = x;
    }
    empty = false;
  }
  /// The point at parameter s (clamped to the section).
  Vec3 at(double s) const {
    const double f = hi > lo ? std::clamp((s - lo) / (hi - lo), 0.0, 1.0) : 0.0;
    return lo_point + f * (hi_point - lo_point);
  }
};

PlaneSection plane_section(const Triangle &t, const double d[3], double tolerance,
                           const Vec3 &origin, const Vec3 &direction) {
  PlaneSection section;
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    if (d[k] == 0)
      section.add(t[k], origin, direction);
    if ((d[k] > 0 && d[l] < 0) || (d[k] < 0 && d[l] > 0))
      section.add(t[k] + (t[l] - t[k]) * (d[k] / (d[k] - d[l])), origin, direction);
  }
  for (int k = 0; k < 3 && section.empty; ++k)
    if (std::abs(d[k]) <= tolerance)
      section.add(t[k], origin, direction);
  return section;
}

double distance_to_triangle(const Vec3 &x, const Triangle &t) {
  return (closest_point_on_triangle(x, t[0], t[1], t[2]) - x).norm();
}

} // namespace

bool triangles_intersect(const Triangle &p, const Triangle &q, double tolerance, Vec3 *point) {
  const Vec3 mp = unit_normal(p), mq = unit_normal(q);
  if (mp.isZero() || mq.isZero())
    return false; // degenerate: validation rejects these before
  double dp[3], dq[3];
  int sp[3], sq[3];
  for (int k = 0; k < 3; ++k) {
    dp[k] = mq.dot(p[k] - q[0]);
    dq[k] = mp.dot(q[k] - p[0]);
    sp[k] = side(dp[k], tolerance);
    sq[k] = side(dq[k], tolerance);
  }
  // Each triangle strictly on one side of the other's plane: apart.
  if (sp[0] != 0 && sp[0] == sp[1] && sp[1] == sp[2])
    return false;
  if (sq[0] != 0 && sq[0] == sq[1] && sq[1] == sq[2])
    return false;
  const bool p_in_q_plane = sp[0] == 0 && sp[1] == 0 && sp[2] == 0;
  const bool q_in_p_plane = sq[0] == 0 && sq[1] == 0 && sq[2] == 0;
  Vec3 direction = mp.cross(mq);
  const double sine = direction.norm();
  if (p_in_q_plane || q_in_p_plane || !(sine > 1e-12)) {
    // Coplanar within the tolerance: 2-D tests in the plane of the triangle lying in the other's.
    const PlaneFrame frame = p_in_q_plane ? PlaneFrame(q[0], mq) : PlaneFrame(p[0], mp);
    Vec2 at;
    if (!coplanar_triangles_meet(project(frame, p), project(frame, q), tolerance, &at))
      return false;
    if (point)
      *point = frame.back(at);
    return true;
  }
  direction /= sine;
  // Both sections lie on the planes' common line: they must overlap there.
  const PlaneSection a = plane_section(p, dp, tolerance, p[0], direction);
  const PlaneSection b = plane_section(q, dq, tolerance, p[0], direction);
  if (a.empty || b.empty)
    return false;
  const double from = std::max(a.lo, b.lo), to = std::min(a.hi, b.hi);
  if (from > to + tolerance)
    return false;
  // Confirm with a point of each section in the middle of the overlap: a vertex within the
  // tolerance of a plane (not on it) may lie off the common line, far from the other triangle
  // when the planes are nearly parallel.
  const double middle = 0.5 * (from + to);
  for (const Vec3 &x : {a.at(middle), b.at(middle)})
    if (distance_to_triangle(x, p) <= tolerance && distance_to_triangle(x, q) <= tolerance) {
      if (point)
        *point = x;
      return true;
    }
  return false;
}

bool triangles_cross_beyond_shared_vertex(const Triangle &p, const Triangle &q, double tolerance,
                                          Vec3 *point) {
  const Vec3 &v = p[0];
  const Vec3 mp = unit_normal(p), mq = unit_normal(q);
  if (mp.isZero() || mq.isZero())
    return false;
  // Signed distances of the two other vertices of each triangle from the other's plane.
  const double dp[2] = {mq.dot(p[1] - v), mq.dot(p[2] - v)};
  const double dq[2] = {mp.dot(q[1] - v), mp.dot(q[2] - v)};
  const int sp[2] = {side(dp[0], tolerance), side(dp[1], tolerance)};
  const int sq[2] = {side(dq[0], tolerance), side(dq[1], tolerance)};
  // A triangle on one side of the other's plane touches it only at v.
  if ((sp[0] != 0 && sp[0] == sp[1]) || (sq[0] != 0 && sq[0] == sq[1]))
    return false;
  const bool p_in_q_plane = sp[0] == 0 && sp[1] == 0;
  const bool q_in_p_plane = sq[0] == 0 && sq[1] == 0;
  if (p_in_q_plane || q_in_p_plane || !(mp.cross(mq).norm() > 1e-12)) {
    // Coplanar: the wedges at v overlap iff the edge opposite v of one triangle meets the other.
    const PlaneFrame frame = p_in_q_plane ? PlaneFrame(v, mq) : PlaneFrame(v, mp);
    const auto p2 = project(frame, p), q2 = project(frame, q);
    Vec2 at;
    if (segment_meets_triangle(p2[1], p2[2], q2, tolerance, &at) ||
        segment_meets_triangle(q2[1], q2[2], p2, tolerance, &at)) {
      if (at.norm() <= tolerance)
        return false; // only at v itself
      if (point)
        *point = frame.back(at);
      return true;
    }
    return false;
  }
  // Each triangle meets the other's plane in a segment from v to a point of its opposite edge
  // (or to the vertex lying in that plane); both segments lie on the planes' common line through
  // v, and the triangles cross iff the segments leave v the same way.
  // (A vertex merely within the tolerance of the plane stands in for the crossing.)
  auto far_end = [](const Triangle &t, const double d[2]) -> Vec3 {
    if ((d[0] > 0 && d[1] < 0) || (d[0] < 0 && d[1] > 0))
      return t[1] + (t[2] - t[1]) * (d[0] / (d[0] - d[1]));
    return std::abs(d[0]) <= std::abs(d[1]) ? t[1] : t[2];
  };
  const Vec3 ep = far_end(p, dp) - v, eq = far_end(q, dq) - v;
  const double lp = ep.norm(), lq = eq.norm();
  if (std::min(lp, lq) <= tolerance || !(ep.dot(eq) > 0))
    return false;
  // Confirm with the far end of the overlap on each segment (a vertex standing in for a crossing
  // may lie off the common line).
  for (const Vec3 &x :
       {Vec3(v + ep * std::min(1.0, lq / lp)), Vec3(v + eq * std::min(1.0, lp / lq))})
    if (distance_to_triangle(x, p) <= tolerance && distance_to_triangle(x, q) <= tolerance) {
      if (point)
        *point = 0.5 * (v + x);
      return true;
    }
  return false;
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

std::vector<SelfIntersection> find_self_intersections(const TriangleSurface &surface,
                                                      double tolerance) {
  std::vector<SelfIntersection> found;
  const std::size_t n = surface.n_triangles();
  if (n < 2)
    return found;
  const auto &x = surface.vertices;
  const auto &faces = surface.triangles;

  // Bounding boxes, grown by the tolerance.
  std::vector<Vec3> lo(n), hi(n);
  Vec3 all_lo = Vec3::Constant(std::numeric_limits<double>::max()), all_hi = -all_lo;
  double mean_extent = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const auto &t = faces[f];
    lo[f] = x[t[0]].cwiseMin(x[t[1]]).cwiseMin(x[t[2]]) - Vec3::Constant(tolerance);
    hi[f] = x[t[0]].cwiseMax(x[t[1]]).cwiseMax(x[t[2]]) + Vec3::Constant(tolerance);
    all_lo = all_lo.cwiseMin(lo[f]);
    all_hi = all_hi.cwiseMax(hi[f]);
    mean_extent += (hi[f] - lo[f]).maxCoeff();
  }
  mean_extent /= static_cast<double>(n);

  // Uniform grid of cells about the size of a face, at most ~8 cells per face.
  const Vec3 span = all_hi - all_lo;
  double cell = std::max(mean_extent, 1e-6 * span.maxCoeff());
  std::int64_t dims[3];
  for (;;) {
    for (int k = 0; k < 3; ++k)
      dims[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(span[k] / cell)));
    if (dims[0] * dims[1] * dims[2] <= static_cast<std::int64_t>(8 * n + 64))
      break;
    cell *= 1.25;
  }
  auto cell_of = [&](const Vec3 &p, int k) {
    return std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::floor((p[k] - all_lo[k]) / cell)), 0, dims[k] - 1);
  };
  auto index = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::size_t>((k * dims[1] + j) * dims[0] + i);
  };
  const std::size_t n_cells = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  // Compressed lists of the faces whose box overlaps each cell (count, then fill).
  auto for_each_cell = [&](std::size_t f, auto &&visit) {
    const std::int64_t i0 = cell_of(lo[f], 0), i1 = cell_of(hi[f], 0);
    const std::int64_t j0 = cell_of(lo[f], 1), j1 = cell_of(hi[f], 1);
    const std::int64_t k0 = cell_of(lo[f], 2), k1 = cell_of(hi[f], 2);
    for (std::int64_t k = k0; k <= k1; ++k)
      for (std::int64_t j = j0; j <= j1; ++j)
        for (std::int64_t i = i0; i <= i1; ++i)
          visit(index(i, j, k));
  };
  std::vector<std::size_t> start(n_cells + 1, 0);
  for (std::size_t f = 0; f < n; ++f)
    for_each_cell(f, [&](std::size_t c) { ++start[c + 1]; });
  for (std::size_t c = 0; c < n_cells; ++c)
    start[c + 1] += start[c];
  std::vector<unsigned> members(start[n_cells]);
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < n; ++f)
      for_each_cell(f, [&](std::size_t c) { members[next[c]++] = static_cast<unsigned>(f); });
  }

  auto test_pair = [&](std::size_t f, std::size_t g) {
    const auto &s = faces[f], &t = faces[g];
    int shared_f[3], shared_g[3], n_shared = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (s[a] == t[b]) {
          shared_f[n_shared] = a;
          shared_g[n_shared] = b;
          ++n_shared;
        }
    SelfIntersection hit;
    hit.face_a = f;
    hit.face_b = g;
    bool meet = false;
    if (n_shared == 0) {
      hit.kind = SelfIntersection::Kind::crossing;
      meet = triangles_intersect({x[s[0]], x[s[1]], x[s[2]]}, {x[t[0]], x[t[1]], x[t[2]]},
                                 tolerance, &hit.point);
    } else if (n_shared == 1) {
      hit.kind = SelfIntersection::Kind::at_shared_vertex;
      const int a = shared_f[0], b = shared_g[0];
      hit.shared = {s[a], s[a]};
      meet = triangles_cross_beyond_shared_vertex({x[s[a]], x[s[(a + 1) % 3]], x[s[(a + 2) % 3]]},
                                                  {x[t[b]], x[t[(b + 1) % 3]], x[t[(b + 2) % 3]]},
                                                  tolerance, &hit.point);
    } else if (n_shared == 2) {
      hit.kind = SelfIntersection::Kind::fold;
      // The shared edge as face f runs it, f's third vertex, g's third vertex.
      const int missing_f = 3 - shared_f[0] - shared_f[1],
                missing_g = 3 - shared_g[0] - shared_g[1];
      const unsigned ea = s[(missing_f + 1) % 3], eb = s[(missing_f + 2) % 3];
      hit.shared = {std::min(ea, eb), std::max(ea, eb)};
      meet = triangles_fold_at_shared_edge(x[ea], x[eb], x[s[missing_f]], x[t[missing_g]],
                                           tolerance, &hit.point);
    }
    if (meet)
      found.push_back(hit);
  };

  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j)
      for (std::int64_t i = 0; i < dims[0]; ++i) {
        const std::size_t c = index(i, j, k);
        for (std::size_t m = start[c]; m < start[c + 1]; ++m)
          for (std::size_t l = m + 1; l < start[c + 1]; ++l) {
            const std::size_t f = std::min(members[m], members[l]),
                              g = std::max(members[m], members[l]);
            // Boxes overlap, and this cell holds the low corner of their overlap (each pair is
            // tested in one cell only).
            const Vec3 overlap_lo = lo[f].cwiseMax(lo[g]), overlap_hi = hi[f].cwiseMin(hi[g]);
            if ((overlap_lo.array() > overlap_hi.array()).any())
              continue;
            if (cell_of(overlap_lo, 0) != i || cell_of(overlap_lo, 1) != j ||
                cell_of(overlap_lo, 2) != k)
              continue;
            test_pair(f, g);
          }
      }
  std::sort(found.begin(), found.end(), [](const SelfIntersection &a, const SelfIntersection &b) {
    return a.face_a != b.face_a ? a.face_a < b.face_a : a.face_b < b.face_b;
  });
  return found;
}

} // namespace roche::mesh
