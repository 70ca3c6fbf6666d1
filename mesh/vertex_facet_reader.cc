// Plain vertex-facet tables of published small-body shape models. Two layouts:
//  (a) `v x y z` and `f i j k` lines (1-based), as in the PDS "ver/tab" files;
//  (b) a first line `nv nf`, then nv rows of `x y z` and nf rows of `i j k`, each row optionally
//      led by its own running number (4 columns); indices 1-based unless a 0 occurs.
#include "mesh/shape_reader.h"
#include "mesh/text_scanner.h"

#include <algorithm>

namespace roche::mesh {

namespace {

void check_indices(RawSurface &surface, const std::vector<std::array<long, 3>> &faces,
                   const std::vector<std::size_t> &lines, long base, const std::string &name) {
  const long n = static_cast<long>(surface.vertices.size());
  surface.index_base = static_cast<std::size_t>(base);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::array<std::size_t, 3> t;
    for (int k = 0; k < 3; ++k) {
      // Compared before subtracting: base - LONG_MIN would overflow.
      if (faces[f][k] < base || faces[f][k] - base >= n)
        throw InputError(name + ":" + std::to_string(lines[f]) + ": vertex index " +
                         std::to_string(faces[f][k]) + " out of range (" + std::to_string(base) +
                         ".." + std::to_string(n - 1 + base) + ")");
      t[k] = static_cast<std::size_t>(faces[f][k] - base);
    }
    surface.triangles.push_back(t);
    surface.triangle_face.push_back(f + 1);
    surface.triangle_line.push_back(lines[f]);
  }
}

} // namespace

RawSurface parse_vertex_facet_table(const std::string &contents, const std::string &name) {
  RawSurface surface;
  surface.source = name;
  surface.format = "vertex-facet table";
  detail::TextScanner scanner(contents, name);
  std::vector<std::array<long, 3>> faces;
  std::vector<std::size_t> lines;

  // Find the first non-blank line to decide the layout.
  bool found = false;
  while (scanner.next_line())
    if (!scanner.at_line_end()) {
      found = true;
      break;
    }
  if (!found)
    throw InputError(name + ": empty file (no vertices)");

  const std::string first_token(scanner.token());
  if (first_token == "v" || first_token == "V" || first_token == "f" || first_token == "F") {
    // Layout (a). Re-read this line as a data line.
    std::string keyword = first_token;
    do {
      if (keyword.empty())
        keyword = std::string(scanner.token());
      if (keyword.empty()) {
        continue;
      } else if (keyword == "v" || keyword == "V") {
        Vec3 p;
        p[0] = scanner.coordinate("x coordinate");
        p[1] = scanner.coordinate("y coordinate");
        p[2] = scanner.coordinate("z coordinate");
        surface.vertices.push_back(p);
      } else if (keyword == "f" || keyword == "F") {
        std::array<long, 3> f;
        for (int k = 0; k < 3; ++k) {
          const std::string_view t = scanner.token();
          if (t.empty())
            scanner.fail("facet with fewer than 3 vertex indices (truncated line?)");
          f[k] = scanner.integer(t, "vertex index");
        }
        if (!scanner.at_line_end())
          scanner.fail("facet with more than 3 vertex indices (tables hold triangles)");
        faces.push_back(f);
        lines.push_back(scanner.line_number());
      } else {
        scanner.fail("expected a 'v' or 'f' line, found '" + printable(keyword) + "'");
      }
      keyword.clear();
    } while (scanner.next_line());
    if (surface.vertices.empty())
      throw InputError(name + ": no vertices ('v' lines)");
    if (faces.empty())
      throw InputError(name + ": no facets ('f' lines) - truncated file?");
    check_indices(surface, faces, lines, 1, name);
    return surface;
  }

  // Layout (b): counts header.
  const long nv = scanner.integer(first_token, "vertex count");
  const std::string_view second = scanner.token();
  if (second.empty())
    scanner.fail("expected 'nv nf' counts on the first line");
  const long nf = scanner.integer(second, "facet count");
  if (nv <= 0 || nf <= 0)
    scanner.fail("vertex and facet counts must be positive (empty surface)");
  long smallest_index = 1;
  auto next_row = [&](const std::string &what, long item, long total) {
    do {
      if (!scanner.next_line())
        throw InputError(name + ": truncated: " + what + " " + std::to_string(item) + " of " +
                         std::to_string(total) + " missing (file ends at line " +
                         std::to_string(scanner.line_number()) + ")");
    } while (scanner.at_line_end());
  };
  for (long i = 0; i < nv; ++i) {
    next_row("vertex", i + 1, nv);
    std::vector<std::string_view> tokens;
    for (auto t = scanner.token(); !t.empty(); t = scanner.token())
      tokens.push_back(t);
    if (tokens.size() != 3 && tokens.size() != 4)
      scanner.fail("expected 3 coordinates (optionally after a running number), found " +
                   std::to_string(tokens.size()) + " values");
    // Re-parse through the scanner's checked number conversion.
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const std::string_view t = tokens[tokens.size() - 3 + k];
      double v = 0;
      const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (error != std::errc() || end != t.data() + t.size())
        scanner.fail("cannot read coordinate from '" + printable(t) + "'");
      if (!std::isfinite(v))
        scanner.fail("non-finite coordinate '" + printable(t) + "'");
      p[k] = v;
    }
    surface.vertices.push_back(p);
  }
  for (long i = 0; i < nf; ++i) {
    next_row("facet", i + 1, nf);
    std::vector<long> values;
    for (auto t = scanner.token(); !t.empty(); t = scanner.token())
      values.push_back(scanner.integer(t, "vertex index"));
    if (values.size() != 3 && values.size() != 4)
      scanner.fail("expected 3 vertex indices (optionally after a running number), found " +
                   std::to_string(values.size()) + " values");
    const std::size_t o = values.size() - 3;
    std::array<long, 3> f{values[o], values[o + 1], values[o + 2]};
    smallest_index = std::min({smallest_index, f[0], f[1], f[2]});
    faces.push_back(f);
    lines.push_back(scanner.line_number());
  }
  check_indices(surface, faces, lines, smallest_index == 0 ? 0 : 1, name);
  return surface;
}

} // namespace roche::mesh
