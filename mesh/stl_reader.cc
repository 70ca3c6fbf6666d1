// STL, ASCII (`solid ... facet normal ... outer loop vertex x y z ... endsolid`) and binary
// (80-byte header, uint32 count, 50 bytes per facet, little endian). STL has no shared vertices:
// every facet brings its own three, merged later by validate_surface().
#include "mesh/shape_reader.h"
#include "mesh/text_scanner.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace roche::mesh {

namespace {

float read_float_le(const char *p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  const std::uint32_t u = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                          std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

RawSurface parse_binary_stl(const std::string &contents, const std::string &name) {
  RawSurface surface;
  surface.source = name;
  surface.format = "STL (binary)";
  if (contents.size() < 84)
    throw InputError(name + ": truncated binary STL (" + std::to_string(contents.size()) +
                     " bytes, the header alone needs 84)");
  const auto *b = reinterpret_cast<const unsigned char *>(contents.data() + 80);
  const std::uint64_t n = std::uint64_t(b[0]) | std::uint64_t(b[1]) << 8 |
                          std::uint64_t(b[2]) << 16 | std::uint64_t(b[3]) << 24;
  if (n == 0)
    throw InputError(name + ": binary STL declares 0 facets (empty surface)");
  const std::uint64_t needed = 84 + 50 * n;
  if (contents.size() < needed)
    throw InputError(name + ": truncated binary STL: header declares " + std::to_string(n) +
                     " facets (" + std::to_string(needed) + " bytes), file has " +
                     std::to_string(contents.size()) + " bytes");
  surface.vertices.reserve(3 * n);
  surface.triangles.reserve(n);
  for (std::uint64_t f = 0; f < n; ++f) {
    const char *record = contents.data() + 84 + 50 * f;
    for (int v = 0; v < 3; ++v) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        p[k] = read_float_le(record + 12 + 12 * v + 4 * k);
        if (!std::isfinite(p[k]))
          throw InputError(name + ": facet " + std::to_string(f + 1) +
                           ": non-finite vertex coordinate");
      }
      surface.vertices.push_back(p);
    }
    const std::size_t base = 3 * f;
    surface.triangles.push_back({base, base + 1, base + 2});
    surface.triangle_face.push_back(f + 1);
    surface.triangle_line.push_back(0);
  }
  return surface;
}

RawSurface parse_ascii_stl(const std::string &contents, const std::string &name) {
  RawSurface surface;
  surface.source = name;
  surface.format = "STL (ASCII)";
  detail::TextScanner scanner(contents, name);
  bool in_facet = false, ended = false;
  std::size_t facet_vertices = 0, facet_line = 0, n_facets = 0;
  while (scanner.next_line()) {
    const std::string_view keyword = scanner.token();
    if (keyword.empty() || keyword == "solid" || keyword == "outer" || keyword == "endloop")
      continue;
    if (keyword == "facet") {
      if (in_facet)
        scanner.fail("'facet' inside facet " + std::to_string(n_facets) + " (missing endfacet)");
      in_facet = true;
      facet_vertices = 0;
      facet_line = scanner.line_number();
      ++n_facets;
    } else if (keyword == "vertex") {
      if (!in_facet)
        scanner.fail("'vertex' outside a facet");
      Vec3 p;
      p[0] = scanner.coordinate("x coordinate");
      p[1] = scanner.coordinate("y coordinate");
      p[2] = scanner.coordinate("z coordinate");
      surface.vertices.push_back(p);
      ++facet_vertices;
    } else if (keyword == "endfacet") {
      if (facet_vertices != 3)
        scanner.fail("facet " + std::to_string(n_facets) + " has " +
                     std::to_string(facet_vertices) + " vertices (STL facets are triangles)");
      const std::size_t base = surface.vertices.size() - 3;
      surface.triangles.push_back({base, base + 1, base + 2});
      surface.triangle_face.push_back(n_facets);
      surface.triangle_line.push_back(facet_line);
      in_facet = false;
    } else if (keyword == "endsolid") {
      ended = true;
      break;
    } else {
      scanner.fail("unexpected '" + printable(keyword) + "' in ASCII STL");
    }
  }
  if (in_facet)
    throw InputError(name + ": truncated ASCII STL: file ends inside facet " +
                     std::to_string(n_facets) + " (line " + std::to_string(facet_line) + ")");
  if (surface.triangles.empty())
    throw InputError(name + ": no facets - empty or not an STL file");
  if (!ended)
    throw InputError(name + ": truncated ASCII STL: no 'endsolid' after " +
                     std::to_string(n_facets) + " facets");
  return surface;
}

} // namespace

RawSurface parse_stl(const std::string &contents, const std::string &name) {
  // Binary files may also start with "solid": trust the size when it matches a binary layout.
  const bool starts_solid = contents.compare(0, 5, "solid") == 0;
  if (starts_solid && contents.size() >= 84) {
    const auto *b = reinterpret_cast<const unsigned char *>(contents.data() + 80);
    const std::uint64_t n = std::uint64_t(b[0]) | std::uint64_t(b[1]) << 8 |
                            std::uint64_t(b[2]) << 16 | std::uint64_t(b[3]) << 24;
    if (84 + 50 * n == contents.size())
      return parse_binary_stl(contents, name);
  }
  if (starts_solid)
    return parse_ascii_stl(contents, name);
  return parse_binary_stl(contents, name);
}

} // namespace roche::mesh
