// bench_mesh_survey [phobos | load | survey | <shape files...>]
//   load [survey | <files...>]: only the read / validation / self-intersection search times of
//           Phobos (or of every stellarium model, or of the given files).
//   phobos: read, validation and self-intersection check times, and straight/quadratic meshes of
//           Phobos at 4, 3, 2 and 1 km.
//   survey: every shape model of stellarium-data at 12 elements across, quadratic geometry.
//   files:  the given shape files (km) at 12 elements across.
#include "mesh/body_shape.h"
#include "mesh/gmsh_mesher.h"
#include "mesh/mesh_quality.h"
#include "mesh/shape_reader.h"
#include "mesh/surface_checks.h"
#include "mesh/surface_validation.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

using namespace roche::mesh;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void row(const std::string &name, const MeshReport &r) {
  std::cout << std::left << std::setw(26) << name << std::right << std::fixed
            << std::setprecision(2) << std::setw(7) << r.element_size / 1e3 << std::setw(8)
            << r.n_cells << std::setw(7) << r.n_vertices << std::setw(5) << r.n_patches
            << std::setw(8) << r.meshing_seconds << std::setprecision(3) << std::setw(9)
            << r.volume_error * 100 << std::setw(8) << r.min_quality << std::setw(8)
            << r.mean_quality << std::setprecision(1) << std::setw(7) << r.min_dihedral_deg << "  "
            << r.geometry << "\n";
}

void header() {
  std::cout << std::left << std::setw(26) << "shape" << std::right << std::setw(7) << "h km"
            << std::setw(8) << "cells" << std::setw(7) << "verts" << std::setw(5) << "pat"
            << std::setw(8) << "s" << std::setw(9) << "dV %" << std::setw(8) << "min q"
            << std::setw(8) << "mean q" << std::setw(7) << "min da"
            << "  geometry\n";
}

void mesh_file(const std::filesystem::path &file) {
  try {
    ShapeParameters s;
    s.file = file;
    const BodyShape shape = load_body_shape(s);
    MeshParameters p;
    p.elements_across = 12;
    p.geometry = MeshParameters::Geometry::quadratic;
    const TetMesh mesh = generate_tet_mesh(shape, p);
    row(file.filename().string(), mesh.report);
    for (const auto &n : mesh.report.notes)
      std::cout << "    " << n << "\n";
  } catch (const std::exception &e) {
    std::cout << std::left << std::setw(26) << file.filename().string() << e.what() << "\n";
  }
}

/// The stages of loading a shape file, each the best of 5 runs: parsing, validation (which
/// includes the self-intersection search) and the self-intersection search alone, at the
/// validation's tolerance (1e-9 of the bounding-box diagonal, for faces in one plane and folds;
/// the rest is exact); then, as a margin, the pairs a 1000 times coarser tolerance would flag.
void load_times(const std::filesystem::path &file) {
  try {
    double read = 1e9, validate = 1e9, search = 1e9;
    std::size_t found = 0, found_coarse = 0, n_faces = 0;
    for (int run = 0; run < 5; ++run) {
      auto t0 = std::chrono::steady_clock::now();
      const RawSurface raw = read_shape_file(file);
      read = std::min(read, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      const TriangleSurface surface = validate_surface(raw, 1.0);
      validate = std::min(validate, seconds_since(t0));
      Vec3 lo = surface.vertices[0], hi = lo;
      for (const auto &v : surface.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      t0 = std::chrono::steady_clock::now();
      found = find_self_intersections(surface, 1e-9 * (hi - lo).norm()).size();
      search = std::min(search, seconds_since(t0));
      found_coarse = find_self_intersections(surface, 1e-6 * (hi - lo).norm()).size();
      n_faces = surface.n_triangles();
    }
    std::cout << file.filename().string() << " (" << n_faces << " faces), best of 5: read " << read
              << " s, validate " << validate << " s, of which self-intersection search " << search
              << " s (" << found << " intersecting pairs; " << found_coarse << " at 1e-6)\n";
  } catch (const std::exception &e) {
    std::cout << file.filename().string() << ": " << e.what() << "\n";
  }
}

std::vector<std::filesystem::path> stellarium_models() {
  std::vector<std::filesystem::path> files;
  for (const auto &entry : std::filesystem::directory_iterator("/usr/share/stellarium/models")) {
    const std::string name = entry.path().filename().string();
    if ((name.size() > 4 && name.substr(name.size() - 4) == ".obj") ||
        name.find(".obj.gz") != std::string::npos)
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

} // namespace

int main(int argc, char **argv) {
  const std::string mode = argc > 1 ? argv[1] : "phobos";
  if (mode == "load") {
    if (argc > 2 && std::string(argv[2]) == "survey")
      for (const auto &f : stellarium_models())
        load_times(f);
    else if (argc > 2)
      for (int i = 2; i < argc; ++i)
        load_times(argv[i]);
    else
      load_times(ShapeParameters{}.file);
    return 0;
  }
  if (mode == "phobos") {
    load_times(ShapeParameters{}.file);
    const auto start = std::chrono::steady_clock::now();
    const BodyShape shape = load_body_shape(ShapeParameters{});
    std::cout << "read + validate + body frame of m1phobos.obj.gz: " << seconds_since(start)
              << " s\n";
    header();
    for (double h : {4.0, 3.0, 2.0, 1.0})
      for (auto geometry :
           {MeshParameters::Geometry::straight, MeshParameters::Geometry::quadratic}) {
        MeshParameters p;
        p.element_size = h * 1e3;
        p.geometry = geometry;
        row("m1phobos", generate_tet_mesh(shape, p).report);
      }
    return 0;
  }
  header();
  if (mode == "survey") {
    for (const auto &f : stellarium_models())
      mesh_file(f);
    return 0;
  }
  for (int i = 1; i < argc; ++i)
    mesh_file(argv[i]);
  return 0;
}
