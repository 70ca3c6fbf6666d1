// Fuzz target: Wavefront OBJ shape files (mesh/obj_reader.cc), through read_shape_file as
// `roche` reads them, then validate_surface.
#include "tests/fuzz/fuzz_target.h"
#include "tests/fuzz/shape_oracle.h"

std::vector<std::string> roche::fuzz::builtin_seeds() {
  return {};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const auto file = fuzz::scratch_file("shape.obj", data, size);
  fuzz::check_shape_reader("read_shape_file (OBJ)", [&] { return mesh::read_shape_file(file); });
  return 0;
}
