// Fuzz target: STL, ASCII and binary (mesh/stl_reader.cc), through read_shape_file, then
// validate_surface. The binary seeds are made here (the corpus holds text files only).
#include "tests/fuzz/fuzz_target.h"
#include "tests/fuzz/shape_oracle.h"

namespace {
/// A binary STL of the tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward.
std::string binary_tetrahedron(const std::string &header_start) {
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string out = header_start;
  out.resize(80, ' ');
  roche::fuzz::append_u32_le(out, 4);
  for (const auto &f : faces) {
    for (int k = 0; k < 3; ++k)
      roche::fuzz::append_float_le(out, 0.0f); // normal (ignored)
    for (int v : f)
      for (int k = 0; k < 3; ++k)
        roche::fuzz::append_float_le(out, p[v][k]);
    out.append(2, '\0'); // attribute byte count
  }
  return out;
}
} // namespace

std::vector<std::string> roche::fuzz::builtin_seeds() {
  return {binary_tetrahedron("binary STL seed"), binary_tetrahedron("solid but binary")};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const auto file = fuzz::scratch_file("shape.stl", data, size);
  fuzz::check_shape_reader("read_shape_file (STL)", [&] { return mesh::read_shape_file(file); });
  return 0;
}
