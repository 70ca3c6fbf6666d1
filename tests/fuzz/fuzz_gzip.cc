// Fuzz target: gzip-compressed shape files (mesh/shape_reader.cc: read_file_contents inflates
// any file that starts with the gzip magic, concatenated members included). What inflates is
// then given to every format's parser. The seeds are the text shape seeds, compressed here
// (one member, two members, truncated).
#include "tests/fuzz/fuzz_target.h"
#include "tests/fuzz/shape_oracle.h"

#include <zlib.h>

namespace {

std::string gzip(const std::string &text) {
  z_stream z{};
  // 15 + 16: a gzip header; level 9, default strategy: the same bytes on every run.
  if (deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    roche::fuzz::fail("deflateInit2");
  std::string out(deflateBound(&z, text.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef *>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END)
    roche::fuzz::fail("deflate");
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

const char *const cube_obj = "# unit cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n"
                             "v 1 1 1\nv 0 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\n"
                             "f 3 4 8 7\nf 4 1 5 8\n";
const char *const tetra_stl =
    "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n"
    "vertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\nfacet normal 0 0 0\n"
    "outer loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\n"
    "endfacet\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\n"
    "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 0\nouter loop\n"
    "vertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
    "endsolid t\n";
const char *const tetra_ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 4\n"
                              "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                              "0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char *const tetra_table = "4 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 3 2\n1 2 4\n1 4 3\n2 3 4\n";

} // namespace

std::vector<std::string> roche::fuzz::builtin_seeds() {
  std::vector<std::string> seeds;
  for (const char *text : {cube_obj, tetra_stl, tetra_ply, tetra_table})
    seeds.push_back(gzip(text));
  seeds.push_back(gzip(cube_obj) + gzip("# second member\n"));
  const std::string whole = gzip(tetra_ply);
  seeds.push_back(whole.substr(0, whole.size() / 2));
  return seeds;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  using namespace roche;
  const auto file = fuzz::scratch_file("shape.gz", data, size);
  std::string contents;
  if (!fuzz::accepts("read_file_contents (gzip)",
                     [&] { contents = mesh::read_file_contents(file); }))
    return 0;
  const std::string name = file.string();
  fuzz::check_shape_reader("parse_obj (gzip)", [&] { return mesh::parse_obj(contents, name); });
  fuzz::check_shape_reader("parse_stl (gzip)", [&] { return mesh::parse_stl(contents, name); });
  fuzz::check_shape_reader("parse_ply (gzip)", [&] { return mesh::parse_ply(contents, name); });
  fuzz::check_shape_reader("parse_vertex_facet_table (gzip)",
                           [&] { return mesh::parse_vertex_facet_table(contents, name); });
  return 0;
}
