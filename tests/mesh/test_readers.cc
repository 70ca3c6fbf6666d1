// Shape readers and validation: every format reads the same cube; every bad file gives its own
// one-line message (the same files are run through the CLI in tests/mesh/CMakeLists.txt).
#include "base/errors.h"
#include "mesh/body_shape.h"
#include "mesh/mass_properties.h"
#include "mesh/shape_reader.h"
#include "mesh/surface_validation.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace roche::mesh;

namespace {

const std::filesystem::path data_dir = std::filesystem::path(ROCHE_SOURCE_DIR) / "tests/mesh/data";

// Unit cube [0,1]^3 with outward triangles, 0-based.
const double cube_v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                             {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int cube_t[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                           {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};

void expect_unit_cube(const RawSurface &raw, std::size_t merged_expected = 0) {
  ValidationReport report;
  const TriangleSurface s = validate_surface(raw, 1.0, &report);
  EXPECT_EQ(s.n_vertices(), 8u);
  EXPECT_EQ(s.n_triangles(), 12u);
  EXPECT_EQ(report.merged_vertices, merged_expected);
  EXPECT_EQ(report.euler_characteristic, 2);
  // Exact polyhedral volume of the unit cube.
  EXPECT_NEAR(compute_mass_properties(s).volume, 1.0, 1e-14);
}

std::string ascii_stl() {
  std::string s = "solid cube\n";
  for (const auto &t : cube_t) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 3; ++k)
      s += "      vertex " + std::to_string(cube_v[t[k]][0]) + " " +
           std::to_string(cube_v[t[k]][1]) + " " + std::to_string(cube_v[t[k]][2]) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid cube\n";
}

template <typename T>
void put(std::string &out, T value, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian)
    std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

std::string binary_stl() {
  std::string s(80, ' ');
  put<std::uint32_t>(s, 12, false);
  for (const auto &t : cube_t) {
    for (int k = 0; k < 3; ++k)
      put<float>(s, 0.f, false);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        put<float>(s, static_cast<float>(cube_v[t[v]][k]), false);
    put<std::uint16_t>(s, 0, false);
  }
  return s;
}

std::string ply(const std::string &format) {
  std::string s = "ply\nformat " + format +
                  " 1.0\ncomment unit cube\nelement vertex 8\nproperty double x\nproperty double "
                  "y\nproperty double z\nproperty uchar red\nelement face 6\nproperty list uchar "
                  "int vertex_indices\nend_header\n";
  // Quadrilateral faces (fan-triangulated by the reader).
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  const bool big = format == "binary_big_endian";
  for (const auto &v : cube_v) {
    if (format == "ascii")
      s +=
          std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + " 255\n";
    else {
      for (int k = 0; k < 3; ++k)
        put<double>(s, v[k], big);
      put<std::uint8_t>(s, 255, big);
    }
  }
  for (const auto &q : quads) {
    if (format == "ascii")
      s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
           " " + std::to_string(q[3]) + "\n";
    else {
      put<std::uint8_t>(s, 4, big);
      for (int k = 0; k < 4; ++k)
        put<std::int32_t>(s, q[k], big);
    }
  }
  return s;
}

std::string obj_with_everything() {
  // Texture and normal indices, a negative (relative) face, a quad, comments and groups.
  std::string s = "# cube\nmtllib x.mtl\no cube\n";
  for (const auto &v : cube_v)
    s += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) +
         "\n";
  s += "vt 0 0\nvn 0 0 1\ng all\nusemtl m\ns 1\n";
  s += "f 1/1/1 4/1/1 3/1/1 2/1/1\n";       // quad (bottom)
  s += "f 5//1 6//1 7//1\nf 5/1 7/1 8/1\n"; // top
  s += "f -8 -7 -3\nf -8 -3 -4\n";          // front, relative indices (1 2 6, 1 6 5)
  for (int t = 6; t < 12; ++t)
    s += "f " + std::to_string(cube_t[t][0] + 1) + " " + std::to_string(cube_t[t][1] + 1) + " " +
         std::to_string(cube_t[t][2] + 1) + "\n";
  return s;
}

std::filesystem::path temporary(const std::string &name) {
  const auto dir = std::filesystem::temp_directory_path() / "roche-test-readers";
  std::filesystem::create_directories(dir);
  return dir / name;
}

void write(const std::filesystem::path &file, const std::string &contents) {
  std::ofstream(file, std::ios::binary) << contents;
}

void write_gzip(const std::filesystem::path &file, const std::string &contents) {
  gzFile out = gzopen(file.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  gzwrite(out, contents.data(), static_cast<unsigned>(contents.size()));
  gzclose(out);
}

std::string error_of(const std::filesystem::path &file) {
  try {
    ShapeParameters p;
    p.file = file;
    load_body_shape(p);
  } catch (const roche::InputError &e) {
    return e.what();
  }
  return "(no error)";
}

} // namespace

TEST(Readers, ObjPolygonsTextureNormalsNegativeIndices) {
  expect_unit_cube(parse_obj(obj_with_everything(), "cube.obj"));
}

TEST(Readers, StlAsciiAndBinary) {
  // STL repeats every vertex of every facet: 36 read, 28 merged.
  expect_unit_cube(parse_stl(ascii_stl(), "cube.stl"), 28);
  expect_unit_cube(parse_stl(binary_stl(), "cube.stl"), 28);
  const RawSurface b = parse_stl(binary_stl(), "cube.stl");
  EXPECT_EQ(b.format, "STL (binary)");
}

TEST(Readers, PlyAsciiAndBinaryBothEndians) {
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    expect_unit_cube(parse_ply(ply(format), "cube.ply"));
  }
}

TEST(Readers, VertexFacetTables) {
  std::string vf, counted = "8 12\n";
  for (const auto &v : cube_v)
    vf += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) +
          "\n";
  for (const auto &t : cube_t)
    vf += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
          std::to_string(t[2] + 1) + "\n";
  expect_unit_cube(parse_vertex_facet_table(vf, "cube.tab"));
  // Counts header, running numbers, 0-based indices.
  int i = 0;
  for (const auto &v : cube_v)
    counted += std::to_string(i++) + " " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
               std::to_string(v[2]) + "\n";
  for (const auto &t : cube_t)
    counted +=
        std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  expect_unit_cube(parse_vertex_facet_table(counted, "cube.tab"));
}

TEST(Readers, AnyFormatGzipped) {
  const std::pair<std::string, std::string> files[] = {{"cube.obj.gz", obj_with_everything()},
                                                       {"cube.stl.gz", binary_stl()},
                                                       {"cube.ply.gz", ply("binary_big_endian")}};
  for (const auto &[name, contents] : files) {
    SCOPED_TRACE(name);
    write_gzip(temporary(name), contents);
    const RawSurface raw = read_shape_file(temporary(name));
    EXPECT_EQ(validate_surface(raw, 1.0).n_vertices(), 8u);
  }
}

TEST(Readers, TruncatedGzip) {
  write_gzip(temporary("full.obj.gz"), obj_with_everything());
  std::ifstream in(temporary("full.obj.gz"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write(temporary("cut.obj.gz"), bytes.substr(0, bytes.size() / 2));
  EXPECT_TRUE(std::regex_search(error_of(temporary("cut.obj.gz")), std::regex("truncated gzip")));
}

TEST(Readers, TruncatedBinaryStlAndPly) {
  const std::string stl = binary_stl();
  write(temporary("cut.stl"), stl.substr(0, stl.size() - 30));
  EXPECT_TRUE(std::regex_search(error_of(temporary("cut.stl")),
                                std::regex("truncated binary STL: header declares 12 facets")));
  const std::string p = ply("binary_little_endian");
  write(temporary("cut.ply"), p.substr(0, p.size() - 5));
  EXPECT_TRUE(
      std::regex_search(error_of(temporary("cut.ply")), std::regex("truncated binary PLY")));
}

// validate_surface scales file units to metres (1e3: a file in km).
TEST(Readers, UnitScaleAppliesToCoordinates) {
  ValidationReport report;
  const TriangleSurface s = validate_surface(parse_stl(binary_stl(), "cube.stl"), 1e3, &report);
  EXPECT_NEAR(compute_mass_properties(s).volume, 1e9, 1e-3); // 1 km^3 in m^3
}

// The Body section as a case file sets it: `Shape units` scales the file (the data cube has 10
// units a side), `Orientation = explicit` takes the case's axes.
TEST(Readers, ShapeUnitsAndOrientationParameters) {
  auto shape_with = [](const std::vector<std::pair<std::string, std::string>> &entries) {
    dealii::ParameterHandler prm;
    ShapeParameters::declare_parameters(prm);
    prm.enter_subsection("Body");
    prm.set("Shape file", (data_dir / "cube.obj").string());
    for (const auto &[key, value] : entries)
      prm.set(key, value);
    prm.leave_subsection();
    ShapeParameters p;
    p.parse_parameters(prm);
    return load_body_shape(p);
  };
  EXPECT_NEAR(shape_with({}).volume(), 1e12, 1e-3);                     // km (default): 1000 km^3
  EXPECT_NEAR(shape_with({{"Shape units", "m"}}).volume(), 1e3, 1e-12); // m: 1000 m^3
  EXPECT_NEAR(shape_with({{"Shape units", "km"}}).volume(), 1e12, 1e-3);
  // Body x along the file's (1, 1, 0), body z along the file's z.
  const BodyShape turned = shape_with(
      {{"Orientation", "explicit"}, {"Body x axis", "2, 2, 0"}, {"Body z axis", "0, 0, 7"}});
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(turned.rotation(0, 0), h, 1e-15);
  EXPECT_NEAR(turned.rotation(0, 1), h, 1e-15);
  EXPECT_NEAR(turned.rotation(1, 0), -h, 1e-15);
  EXPECT_NEAR(turned.rotation(2, 2), 1.0, 1e-15);
  EXPECT_NEAR((turned.translation - Vec3(5e3, 5e3, 5e3)).norm(), 0.0, 1e-9);
  const BodyShape kept = shape_with({{"Orientation", "as given"}});
  EXPECT_EQ(kept.rotation, Eigen::Matrix3d::Identity());
  try {
    shape_with({{"Orientation", "explicit"}, {"Body z axis", "1, 0, 1"}});
    FAIL() << "axes 45 deg apart must be rejected";
  } catch (const roche::InputError &e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("Body/Body z axis = 1, 0, 1 is not "
                                                       "perpendicular.*\\(angle 45 deg\\)")))
        << e.what();
  }
}

// Every bad file of tests/mesh/data, the message it must give (also run through the CLI).
TEST(Validation, EveryErrorHasItsMessage) {
  const std::pair<const char *, const char *> cases[] = {
      {"empty.obj", "empty\\.obj: empty file"},
      {"truncated.stl", "truncated ASCII STL: file ends inside facet 4"},
      {"truncated.tab", "truncated: facet 12 of 12 missing"},
      {"nan.obj", "nan\\.obj:5: non-finite x coordinate 'nan'"},
      {"inf.obj", "inf\\.obj:7: non-finite y coordinate 'inf'"},
      {"index_out_of_range.obj", "index_out_of_range\\.obj:21: vertex index 9 out of range"},
      {"degenerate.obj", "face 12 \\(line 21\\) is degenerate: vertex 4 appears twice"},
      {"zero_area.obj", "face 14 \\(line 24\\) is degenerate: zero area"},
      {"open.obj",
       "open surface: edge \\(4, 5\\) of face \\d+ \\(line \\d+\\) belongs to no other face"},
      {"nonmanifold_edge.obj", "non-manifold edge \\(1, 2\\) is shared by 3 faces"},
      {"nonmanifold_vertex.obj", "non-manifold vertex 1 .*2 separate fans"},
      {"inconsistent.obj",
       "inconsistent orientation: face \\d+ \\(line \\d+\\) and face 5 \\(line 14\\)"},
      {"two_parts.obj", "2 separate closed parts"},
      {"self_intersecting.obj",
       "self-intersecting surface: face 1 \\(line 11\\) crosses face 3 \\(line 13\\)"},
  };
  for (const auto &[file, pattern] : cases) {
    SCOPED_TRACE(file);
    const std::string message = error_of(data_dir / file);
    EXPECT_TRUE(std::regex_search(message, std::regex(pattern))) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    EXPECT_NE(message.find(file), std::string::npos) << "names the file";
  }
}

TEST(Validation, InwardOrientationIsRepairedAndReported) {
  std::vector<std::string> notes;
  ShapeParameters p;
  p.file = data_dir / "inward.obj";
  const BodyShape shape = load_body_shape(p, &notes);
  EXPECT_NEAR(shape.volume(), 1e12, 1e-3); // 10 km cube
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("flipped"), std::string::npos);
}

TEST(Validation, DuplicateVerticesAreMergedAndReported) {
  ValidationReport report;
  const TriangleSurface s =
      validate_surface(read_shape_file(data_dir / "duplicates.obj"), 1e3, &report);
  EXPECT_EQ(s.n_vertices(), 8u);
  EXPECT_EQ(report.merged_vertices, 28u);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_NE(report.notes[0].find("merged 28 duplicate vertices"), std::string::npos);
}

TEST(Validation, NearDuplicatesWithinToleranceMerge) {
  std::string s = obj_with_everything();
  s += "v 1.0000000000001 1 1\n"; // unused near-duplicate of vertex 7: merged, then dropped
  ValidationReport report;
  validate_surface(parse_obj(s, "near.obj"), 1.0, &report);
  EXPECT_EQ(report.merged_vertices, 1u);
}

// The read time (< 1 s required) is measured by bench_mesh_survey phobos, not asserted here.
TEST(Readers, PhobosModelReadsWhole) {
  const RawSurface raw = read_shape_file("/usr/share/stellarium/models/m1phobos.obj.gz");
  const TriangleSurface s = validate_surface(raw, 1e3);
  EXPECT_EQ(raw.triangles.size(), 31158u);
  EXPECT_EQ(s.n_triangles(), 31158u);
  EXPECT_EQ(s.n_vertices(), 15581u);
}
