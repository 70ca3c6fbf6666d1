// Fuzz target: PLY, ASCII and binary of either byte order (mesh/ply_reader.cc), through
// read_shape_file, then validate_surface. The binary seeds are made here.
#include "tests/fuzz/fuzz_target.h"
#include "tests/fuzz/shape_oracle.h"

#include <cstring>

namespace {
/// The tetrahedron as binary PLY: float x y z, an extra uchar property, faces as a uchar-counted
/// int list (and a second element after the faces that the reader must skip).
std::string binary_tetrahedron(bool big_endian) {
  std::string out = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment seed\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nelement face 4\n"
                    "property list uchar int vertex_indices\nelement extra 1\n"
                    "property short s\nend_header\n";
  auto put = [&](const void *p, std::size_t n) {
    const auto *b = static_cast<const char *>(p);
    for (std::size_t k = 0; k < n; ++k)
      out.push_back(big_endian ? b[n - 1 - k] : b[k]); // the host is little-endian
  };
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto &v : p) {
    for (float c : v)
      put(&c, 4);
    out.push_back('\x7f');
  }
  const std::int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto &f : faces) {
    out.push_back('\x03');
    for (std::int32_t i : f)
      put(&i, 4);
  }
  const std::int16_t s = 7;
  put(&s, 2);
  return out;
}
} // namespace

std::vector<std::string> roche::fuzz::builtin_seeds() {
  return {binary_tetrahedron(false), binary_tetrahedron(true)};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const auto file = fuzz::scratch_file("shape.ply", data, size);
  fuzz::check_shape_reader("read_shape_file (PLY)", [&] { return mesh::read_shape_file(file); });
  return 0;
}
