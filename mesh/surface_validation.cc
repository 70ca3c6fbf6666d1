#include "mesh/surface_validation.h"

#include "base/errors.h"
#include "mesh/surface_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace roche::mesh {

namespace {

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n)
      : parent(n) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  std::size_t find(std::size_t i) {
    while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b)
      parent[std::max(a, b)] = std::min(a, b);
  }
};

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

/// Merge vertices closer than `tolerance` (grid hashing, 27 neighbouring cells).
std::vector<std::size_t> merge_duplicates(const std::vector<Vec3> &vertices, double tolerance) {
  std::vector<std::size_t> representative(vertices.size());
  const double cell = tolerance > 0 ? tolerance : 1.0;
  auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return h;
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  grid.reserve(vertices.size() * 2);
  // Cell indices are clamped to +-2^62: coordinates far outside any body (1e42 km in a fuzzed
  // file) would overflow the conversion; clamped vertices share a cell, which costs only time.
  auto cell_index = [cell](double x) {
    constexpr double limit = 4.611686018427387904e18;
    return static_cast<std::int64_t>(std::clamp(std::floor(x / cell), -limit, limit));
  };
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const Vec3 &p = vertices[v];
    const std::int64_t ci = cell_index(p[0]);
    const std::int64_t cj = cell_index(p[1]);
    const std::int64_t ck = cell_index(p[2]);
    std::size_t found = v;
    for (int di = -1; di <= 1 && found == v; ++di)
      for (int dj = -1; dj <= 1 && found == v; ++dj)
        for (int dk = -1; dk <= 1 && found == v; ++dk) {
          const auto it = grid.find(key(ci + di, cj + dj, ck + dk));
          if (it == grid.end())
            continue;
          for (std::size_t w : it->second)
            if ((vertices[w] - p).norm() <= tolerance) {
              found = w;
              break;
            }
        }
    representative[v] = found;
    if (found == v)
      grid[key(ci, cj, ck)].push_back(v);
  }
  return representative;
}

/// "<file>: self-intersecting surface: face 12 (line 21) crosses face 40 (line 49) near
/// (x, y, z) km (and 3 more intersecting face pairs)", naming the first pair.
template <typename VertexName>
std::string self_intersection_message(const RawSurface &raw,
                                      const std::vector<SelfIntersection> &crossings,
                                      double metres_per_unit, const VertexName &vertex_name) {
  const SelfIntersection &c = crossings.front();
  std::ostringstream m;
  m.precision(6);
  m << raw.source << ": self-intersecting surface: " << raw.face_location(c.face_a);
  switch (c.kind) {
  case SelfIntersection::Kind::crossing:
    m << " crosses " << raw.face_location(c.face_b);
    break;
  case SelfIntersection::Kind::at_shared_vertex:
    m << " crosses " << raw.face_location(c.face_b) << " (they share vertex "
      << vertex_name(c.shared[0]) << ")";
    break;
  case SelfIntersection::Kind::fold:
    m << " folds onto " << raw.face_location(c.face_b) << " across edge ("
      << vertex_name(c.shared[0]) << ", " << vertex_name(c.shared[1]) << ")";
    break;
  }
  if (c.face_a < raw.triangle_face.size() && c.face_b < raw.triangle_face.size() &&
      raw.triangle_face[c.face_a] == raw.triangle_face[c.face_b])
    m << " (two triangles of one non-convex or non-planar polygon)";
  const std::string unit = metres_per_unit == 1e3 ? " km" : metres_per_unit == 1 ? " m" : "";
  m << " near (" << c.point[0] << ", " << c.point[1] << ", " << c.point[2] << ")" << unit;
  if (crossings.size() > 1)
    m << " (and " << crossings.size() - 1 << " more intersecting face pair"
      << (crossings.size() > 2 ? "s" : "") << ")";
  return m.str();
}

} // namespace

TriangleSurface validate_surface(const RawSurface &raw, double metres_per_unit,
                                 ValidationReport *report_out, const ValidationOptions &options) {
  const std::string &name = raw.source;
  ValidationReport report;
  report.format = raw.format;
  report.n_vertices_read = raw.vertices.size();
  report.n_triangles_read = raw.triangles.size();
  if (raw.vertices.empty())
    throw InputError(name + ": no vertices (empty surface)");
  if (raw.triangles.empty())
    throw InputError(name + ": no faces (empty surface)");
  auto vertex_name = [&](std::size_t original) {
    return std::to_string(original + raw.index_base);
  };

  // Bounding box of the used vertices sets the tolerances.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto &t : raw.triangles)
    for (std::size_t v : t) {
      lo = lo.cwiseMin(raw.vertices[v]);
      hi = hi.cwiseMax(raw.vertices[v]);
    }
  const double diagonal = (hi - lo).norm();
  if (!(diagonal > 0))
    throw InputError(name + ": all vertices coincide (zero-size surface)");

  // 1. Duplicate vertices.
  const double tolerance = options.merge_tolerance_relative * diagonal;
  const std::vector<std::size_t> representative = merge_duplicates(raw.vertices, tolerance);

  // 2. Faces on representatives, degenerate faces.
  const double area_tolerance = options.degenerate_area_relative * diagonal * diagonal;
  std::vector<std::array<std::size_t, 3>> faces(raw.triangles.size());
  for (std::size_t f = 0; f < raw.triangles.size(); ++f) {
    const auto &t = raw.triangles[f];
    std::array<std::size_t, 3> r{representative[t[0]], representative[t[1]], representative[t[2]]};
    for (int a = 0; a < 3; ++a)
      if (r[a] == r[(a + 1) % 3]) {
        const bool same_index = t[a] == t[(a + 1) % 3];
        throw InputError(name + ": " + raw.face_location(f) + " is degenerate: " +
                         (same_index ? "vertex " + vertex_name(t[a]) + " appears twice"
                                     : "vertices " + vertex_name(t[a]) + " and " +
                                           vertex_name(t[(a + 1) % 3]) + " coincide"));
      }
    const Vec3 &a = raw.vertices[r[0]], &b = raw.vertices[r[1]], &c = raw.vertices[r[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > area_tolerance))
      throw InputError(name + ": " + raw.face_location(f) + " is degenerate: zero area (vertices " +
                       vertex_name(t[0]) + ", " + vertex_name(t[1]) + ", " + vertex_name(t[2]) +
                       " are collinear)");
    faces[f] = r;
  }

  // 3. Compact the vertex numbering (drops merged and unused vertices).
  std::vector<std::size_t> new_index(raw.vertices.size(), SIZE_MAX);
  std::vector<std::size_t> original; // new -> original (representative) index
  for (auto &t : faces)
    for (auto &v : t) {
      if (new_index[v] == SIZE_MAX) {
        new_index[v] = original.size();
        original.push_back(v);
      }
      v = new_index[v];
    }
  std::size_t n_representatives = 0;
  for (std::size_t v = 0; v < raw.vertices.size(); ++v)
    n_representatives += representative[v] == v;
  report.merged_vertices = raw.vertices.size() - n_representatives;
  report.unused_vertices = n_representatives - original.size();
  const std::size_t n_vertices = original.size();
  auto vname = [&](std::size_t v) { return vertex_name(original[v]); };

  // 4. Edges: each shared by exactly two faces traversing it in opposite directions.
  struct HalfEdge {
    std::size_t lo, hi, face;
    bool forward; // traversed lo -> hi
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      half_edges.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge &x, const HalfEdge &y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });
  UnionFind components(faces.size());
  UnionFind corners(3 * faces.size());
  auto corner = [&](std::size_t f, std::size_t v) {
    for (int k = 0; k < 3; ++k)
      if (faces[f][k] == v)
        return 3 * f + k;
    return std::size_t(0);
  };
  std::size_t n_edges = 0;
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].lo == half_edges[i].lo &&
           half_edges[j].hi == half_edges[i].hi)
      ++j;
    const HalfEdge &e = half_edges[i];
    const std::string edge = "edge (" + vname(e.lo) + ", " + vname(e.hi) + ")";
    if (j - i == 1)
      throw InputError(name + ": open surface: " + edge + " of " + raw.face_location(e.face) +
                       " belongs to no other face (every edge must be shared by exactly two "
                       "faces)");
    if (j - i > 2) {
      std::string list;
      for (std::size_t k = i; k < j && k < i + 4; ++k)
        list += (k > i ? ", " : "") + raw.face_location(half_edges[k].face);
      throw InputError(name + ": non-manifold " + edge + " is shared by " + std::to_string(j - i) +
                       " faces (" + list + (j - i > 4 ? ", ..." : "") +
                       "); every edge must be shared by exactly two faces");
    }
    const HalfEdge &e2 = half_edges[i + 1];
    if (e.forward == e2.forward)
      throw InputError(name + ": inconsistent orientation: " + raw.face_location(e.face) + " and " +
                       raw.face_location(e2.face) + " traverse " + edge +
                       " in the same direction (faces must all be ordered the same way round)");
    components.unite(e.face, e2.face);
    corners.unite(corner(e.face, e.lo), corner(e2.face, e.lo));
    corners.unite(corner(e.face, e.hi), corner(e2.face, e.hi));
    ++n_edges;
    i = j;
  }

  // 5. Manifold vertices: the faces around each vertex form one fan.
  {
    std::vector<std::size_t> first_face(n_vertices, 0);
    // Count distinct corner roots per vertex.
    std::vector<std::vector<std::size_t>> roots(n_vertices);
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const std::size_t v = faces[f][k];
        const std::size_t r = corners.find(3 * f + k);
        if (std::find(roots[v].begin(), roots[v].end(), r) == roots[v].end()) {
          roots[v].push_back(r);
          if (roots[v].size() == 1)
            first_face[v] = f;
        }
      }
    for (std::size_t v = 0; v < n_vertices; ++v)
      if (roots[v].size() > 1)
        throw InputError(name + ": non-manifold vertex " + vname(v) + " (used by " +
                         raw.face_location(first_face[v]) + "): its faces form " +
                         std::to_string(roots[v].size()) +
                         " separate fans (the surface touches itself at this vertex)");
  }

  // 6. One connected surface.
  {
    std::size_t n_components = 0, other = 0;
    for (std::size_t f = 0; f < faces.size(); ++f)
      if (components.find(f) == f) {
        ++n_components;
        if (f != 0 && other == 0)
          other = f;
      }
    if (n_components > 1)
      throw InputError(name + ": the surface has " + std::to_string(n_components) +
                       " separate closed parts (" + raw.face_location(other) +
                       " is not connected to " + raw.face_location(0) +
                       "); a body must be one closed surface");
  }
  report.euler_characteristic =
      static_cast<int>(n_vertices) - static_cast<int>(n_edges) + static_cast<int>(faces.size());

  // 7. Enclosed volume and outward orientation, with exact predicates (CGAL, surface_checks.h).
  TriangleSurface surface;
  surface.source = name;
  surface.vertices.resize(n_vertices);
  for (std::size_t v = 0; v < n_vertices; ++v)
    surface.vertices[v] = raw.vertices[original[v]];
  surface.triangles.resize(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    surface.triangles[f] = {unsigned(faces[f][0]), unsigned(faces[f][1]), unsigned(faces[f][2])};
  const SurfaceGeometry geometry = surface_geometry(surface);
  if (!geometry.closed) // steps 4-6 name the open edge first
    throw std::logic_error(name + ": surface checks: the surface is open after its edges passed");
  if (!(std::abs(geometry.volume) > 1e-12 * diagonal * diagonal * diagonal))
    throw InputError(name + ": the surface encloses no volume");
  report.orientation_flipped = !geometry.outward_oriented;
  if (report.orientation_flipped)
    for (auto &t : surface.triangles)
      std::swap(t[1], t[2]);

  // 8. No self-intersections (the surface is closed, manifold and oriented by now): exact
  // predicates, the tolerance for faces in one plane and folds (surface_checks.h).
  {
    const auto crossings =
        find_self_intersections(surface, options.self_intersection_tolerance_relative * diagonal);
    if (!crossings.empty())
      throw InputError(self_intersection_message(raw, crossings, metres_per_unit, vname));
  }
  for (auto &p : surface.vertices)
    p *= metres_per_unit;

  if (report.merged_vertices > 0)
    report.notes.push_back(name + ": merged " + std::to_string(report.merged_vertices) +
                           " duplicate vertices (tolerance " + format_number(tolerance) +
                           " file units)");
  if (report.unused_vertices > 0)
    report.notes.push_back(name + ": dropped " + std::to_string(report.unused_vertices) +
                           " vertices used by no face");
  if (report.orientation_flipped)
    report.notes.push_back(name + ": faces were oriented inward (clockwise seen from outside); "
                                  "all were flipped to point outward");
  if (report_out)
    *report_out = report;
  return surface;
}

} // namespace roche::mesh
