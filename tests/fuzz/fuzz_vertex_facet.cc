// Fuzz target: vertex-facet tables, both layouts (mesh/vertex_facet_reader.cc), through
// read_shape_file, then validate_surface.
#include "tests/fuzz/fuzz_target.h"
#include "tests/fuzz/shape_oracle.h"

std::vector<std::string> roche::fuzz::builtin_seeds() {
  return {};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const auto file = fuzz::scratch_file("shape.tab", data, size);
  fuzz::check_shape_reader("read_shape_file (vertex-facet table)",
                           [&] { return mesh::read_shape_file(file); });
  return 0;
}
