#include "tests/fuzz/shape_oracle.h"

#include "tests/fuzz/fuzz_target.h"

#include "mesh/surface_validation.h"

#include <cmath>
#include <cstring>

namespace roche::fuzz {

void check_shape_reader(const char *reader, const std::function<mesh::RawSurface()> &read) {
  mesh::RawSurface raw;
  if (!accepts(reader, [&] { raw = read(); }))
    return;
  const std::size_t nv = raw.vertices.size(), nt = raw.triangles.size();
  if (nv == 0 || nt == 0)
    fail(std::string(reader) + " returned an empty surface without an error");
  if (raw.triangle_face.size() != nt || raw.triangle_line.size() != nt)
    fail(std::string(reader) + " returned " + std::to_string(nt) + " triangles but " +
         std::to_string(raw.triangle_face.size()) + " face numbers and " +
         std::to_string(raw.triangle_line.size()) + " line numbers");
  for (const auto &t : raw.triangles)
    for (const std::size_t i : t)
      if (i >= nv)
        fail(std::string(reader) + " returned vertex index " + std::to_string(i) + " of " +
             std::to_string(nv) + " vertices");
  for (const auto &v : raw.vertices)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(v[k]))
        fail(std::string(reader) + " returned a non-finite coordinate");
  if (nt <= max_validated_triangles)
    accepts("validate_surface", [&] { mesh::validate_surface(raw, 1000.0); });
}

void append_float_le(std::string &out, float value) {
  std::uint32_t u;
  std::memcpy(&u, &value, 4);
  append_u32_le(out, u);
}

void append_u32_le(std::string &out, std::uint32_t value) {
  for (int k = 0; k < 4; ++k)
    out.push_back(static_cast<char>((value >> (8 * k)) & 0xff));
}

} // namespace roche::fuzz
