// gmsh meshing: ellipsoid volume convergence (straight and quadratic geometry), Phobos at three
// sizes, grading, mass correction, .msh output and the mesh cache.
#include "base/errors.h"
#include "mesh/body_shape.h"
#include "mesh/geometry_accuracy.h"
#include "mesh/gmsh_mesher.h"
#include "mesh/gmsh_session.h"
#include "mesh/mesh_cache.h"
#include "mesh/mesh_quality.h"
#include "mesh/msh_writer.h"

#include <gmsh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <set>

using namespace roche::mesh;

namespace {

BodyShape phobos_shape() {
  static const BodyShape shape = load_body_shape(ShapeParameters{});
  return shape;
}

BodyShape ellipsoid_shape() {
  // Phobos' DEEVE as an analytic ellipsoid (the default semiaxes).
  ShapeParameters p;
  p.kind = ShapeParameters::Kind::ellipsoid;
  return load_body_shape(p);
}

/// Least-squares slope of log(error) against log(h).
double convergence_rate(const std::vector<double> &h, const std::vector<double> &error) {
  const std::size_t n = h.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(std::abs(error[i]));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void print(const MeshReport &r) {
  std::cout << "  h " << r.element_size / 1e3 << " km (mean surface edge "
            << r.mean_boundary_edge / 1e3 << " km): " << r.n_cells << " cells, " << r.n_vertices
            << " vertices, " << r.n_patches << " patches, " << r.meshing_seconds
            << " s; volume error " << r.volume_error * 100 << " % (" << r.geometry
            << "), min/mean quality " << r.min_quality << "/" << r.mean_quality << ", dihedral "
            << r.min_dihedral_deg << "-" << r.max_dihedral_deg << " deg\n";
}

} // namespace

TEST(Meshing, EllipsoidVolumeConvergesAtSecondOrderStraightFasterQuadratic) {
  const BodyShape shape = ellipsoid_shape();
  std::vector<double> h, straight_error, quadratic_error;
  for (double size_km : {4.0, 3.2, 2.5, 2.0}) {
    MeshParameters p;
    p.element_size = size_km * 1e3;
    p.mass_correction = MeshParameters::MassCorrection::none;
    TetMesh mesh = generate_tet_mesh(shape, p);
    print(mesh.report);
    ASSERT_EQ(mesh.report.n_inverted, 0u);
    h.push_back(mesh.report.mean_boundary_edge);
    straight_error.push_back(mesh.report.volume_error);
    EXPECT_LT(mesh.report.volume_error, 0); // chords cut inside a convex body
    make_quadratic_geometry(mesh, shape);
    compute_mesh_report(mesh, shape);
    print(mesh.report);
    EXPECT_EQ(mesh.report.n_inverted, 0u);
    quadratic_error.push_back(mesh.report.volume_error);
  }
  const double straight_rate = convergence_rate(h, straight_error);
  const double quadratic_rate = convergence_rate(h, quadratic_error);
  std::cout << "volume error rate: straight " << straight_rate << ", quadratic " << quadratic_rate
            << "\n";
  EXPECT_GE(straight_rate, 1.8);
  EXPECT_GT(quadratic_rate, straight_rate + 1);
  for (std::size_t i = 0; i < h.size(); ++i)
    EXPECT_LT(std::abs(quadratic_error[i]), 0.1 * std::abs(straight_error[i]));
}

TEST(Meshing, PhobosAtThreeSizes) {
  const BodyShape shape = phobos_shape();
  std::size_t previous = 0;
  for (double size_km : {4.0, 3.0, 2.0}) {
    MeshParameters p;
    p.element_size = size_km * 1e3;
    const TetMesh mesh = generate_tet_mesh(shape, p);
    print(mesh.report);
    const MeshReport &r = mesh.report;
    EXPECT_EQ(r.n_inverted, 0u);
    EXPECT_GT(r.min_quality, 0.1);
    EXPECT_GT(r.min_dihedral_deg, 5.0);
    EXPECT_GT(r.n_cells, previous);
    previous = r.n_cells;
    EXPECT_LT(r.volume_error, 0);
    EXPECT_GT(r.volume_error, -0.05);
    // Mass correction: the density factor makes up the volume error exactly.
    EXPECT_NEAR(r.density_scale * r.mesh_volume, r.shape_volume, 1e-9 * r.shape_volume);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(r.mesh_deeve[i] / r.shape_deeve[i], 1.0, 0.03);
    EXPECT_LT(r.mesh_centre_offset, 0.02 * size_km * 1e3);
  }
}

TEST(Meshing, PhobosQuadraticGeometryRecoversVolume) {
  const BodyShape shape = phobos_shape();
  MeshParameters p;
  p.element_size = 3e3;
  p.geometry = MeshParameters::Geometry::quadratic;
  const TetMesh mesh = generate_tet_mesh(shape, p);
  print(mesh.report);
  for (const auto &n : mesh.report.notes)
    std::cout << "  " << n << "\n";
  EXPECT_EQ(mesh.report.n_inverted, 0u);
  EXPECT_GT(mesh.report.n_curved_edges, 0u);
  EXPECT_LT(std::abs(mesh.report.volume_error),
            0.3 * std::abs(mesh.report.straight_volume / mesh.report.shape_volume - 1));
}

TEST(Meshing, SurfaceGradingCoarsensTheInterior) {
  const BodyShape shape = ellipsoid_shape();
  MeshParameters uniform, graded;
  uniform.element_size = graded.element_size = 2e3;
  graded.surface_grading = 3;
  graded.grading_depth = 4e3;
  const TetMesh a = generate_tet_mesh(shape, uniform);
  const TetMesh b = generate_tet_mesh(shape, graded);
  print(a.report);
  print(b.report);
  EXPECT_EQ(b.report.n_inverted, 0u);
  EXPECT_LT(b.report.n_cells, 0.8 * a.report.n_cells);
  // Same surface resolution.
  EXPECT_NEAR(b.report.mean_boundary_edge / a.report.mean_boundary_edge, 1.0, 0.15);
}

TEST(Meshing, ElementsAcrossSetsTheSize) {
  const BodyShape shape = ellipsoid_shape();
  MeshParameters p;
  p.elements_across = 8;
  // 8 elements across the 2 a = 25.9 km length along x: h = 3.2375 km (1 m: vertex rounding).
  EXPECT_NEAR(element_size_for(shape, p), 2 * 12.95e3 / 8, 1.0);
  p.element_size = 1e3; // ignored when elements_across > 0
  const TetMesh mesh = generate_tet_mesh(shape, p);
  print(mesh.report);
  EXPECT_NEAR(mesh.report.element_size, 2 * 12.95e3 / 8, 1.0);
  EXPECT_EQ(mesh.report.n_inverted, 0u);
  // The surface is meshed at that size: the mean surface edge is 0.75-1 h (measured 0.86 h at
  // 3.2 km).
  EXPECT_GT(mesh.report.mean_boundary_edge, 0.75 * mesh.report.element_size);
  EXPECT_LT(mesh.report.mean_boundary_edge, 1.0 * mesh.report.element_size);
}

TEST(Meshing, RejectsGenusOneAndHugeMeshes) {
  ShapeParameters torus;
  torus.file = std::string(ROCHE_SOURCE_DIR) + "/tests/mesh/data/torus.obj";
  const BodyShape shape = load_body_shape(torus);
  MeshParameters p;
  p.element_size = 1e3;
  try {
    generate_tet_mesh(shape, p);
    FAIL() << "a torus must not mesh";
  } catch (const roche::InputError &e) {
    EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
  }
  p.element_size = 10;
  EXPECT_THROW(generate_tet_mesh(phobos_shape(), p), roche::InputError);
}

TEST(Meshing, WritesMsh41AndCaches) {
  const BodyShape shape = ellipsoid_shape();
  MeshParameters p;
  p.element_size = 4e3;
  p.geometry = MeshParameters::Geometry::quadratic;
  const auto dir = std::filesystem::temp_directory_path() / "roche-test-mesh-cache";
  std::filesystem::remove_all(dir);
  const TetMesh first = build_or_load_mesh(shape, p, dir);
  EXPECT_FALSE(first.report.from_cache);
  const TetMesh second = build_or_load_mesh(shape, p, dir);
  EXPECT_TRUE(second.report.from_cache);
  EXPECT_EQ(second.vertices, first.vertices);
  EXPECT_EQ(second.cells, first.cells);
  EXPECT_EQ(second.curved_midpoints.size(), first.curved_midpoints.size());
  EXPECT_DOUBLE_EQ(second.report.mesh_volume, first.report.mesh_volume);
  // Another size is another entry.
  p.element_size = 3.5e3;
  EXPECT_FALSE(build_or_load_mesh(shape, p, dir).report.from_cache);
  // An entry under the right name made from other inputs (stale), or truncated, is rebuilt,
  // not used: the file carries the text of its inputs and a checksum.
  MeshParameters q = p;
  q.element_size = 4e3;
  const auto entry = [&](const MeshParameters &m) {
    return dir / ("mesh-" + mesh_cache_key(shape, m) + ".bin");
  };
  std::filesystem::copy_file(entry(p), entry(q), std::filesystem::copy_options::overwrite_existing);
  const TetMesh stale = build_or_load_mesh(shape, q, dir);
  EXPECT_FALSE(stale.report.from_cache);
  EXPECT_DOUBLE_EQ(stale.report.element_size, 4e3);
  EXPECT_TRUE(build_or_load_mesh(shape, q, dir).report.from_cache); // rewritten
  std::filesystem::resize_file(entry(q), std::filesystem::file_size(entry(q)) / 2);
  EXPECT_FALSE(build_or_load_mesh(shape, q, dir).report.from_cache);

  const auto file = dir / "mesh.msh";
  write_msh(first, file);
  std::ifstream in(file);
  std::string line1, line2;
  std::getline(in, line1);
  std::getline(in, line2);
  EXPECT_EQ(line1, "$MeshFormat");
  EXPECT_EQ(line2.substr(0, 4), "4.1 ");
  in.close();

  // Read back by gmsh: 10-node tetrahedra (type 11) = the cells, 6-node triangles (type 9) = the
  // boundary faces, physical groups "body" (3) and "surface" (2), nodes = vertices + edges.
  {
    GmshSession session;
    session.new_model("read-back");
    gmsh::open(file.string());
    // (Fresh vectors: with reused ones gmsh 4.8 returned the previous call's count.)
    std::vector<std::size_t> tets, tet_nodes, triangles, triangle_nodes;
    gmsh::model::mesh::getElementsByType(11, tets, tet_nodes);
    EXPECT_EQ(tets.size(), first.n_cells());
    EXPECT_EQ(tet_nodes.size(), 10 * first.n_cells());
    gmsh::model::mesh::getElementsByType(9, triangles, triangle_nodes);
    EXPECT_EQ(triangles.size(), first.boundary_faces.size());
    std::vector<std::size_t> node_tags;
    std::vector<double> coordinates, parametric;
    gmsh::model::mesh::getNodes(node_tags, coordinates, parametric);
    std::set<std::uint64_t> edges;
    for (const auto &c : first.cells)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          edges.insert(TetMesh::edge_key(c[i], c[j]));
    EXPECT_EQ(node_tags.size(), first.n_vertices() + edges.size());
    // Coordinates in metres: node 1 is vertex 0.
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(coordinates[k], first.vertices[0][k]);
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups);
    std::string body, surface;
    gmsh::model::getPhysicalName(3, 1, body);
    gmsh::model::getPhysicalName(2, 1, surface);
    EXPECT_EQ(groups.size(), 2u);
    EXPECT_EQ(body, "body");
    EXPECT_EQ(surface, "surface");
  }
}
