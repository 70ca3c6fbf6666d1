#include "mesh/mesh_cache.h"

#include "base/binary_archive.h"
#include "base/errors.h"
#include "mesh/geometry_accuracy.h"
#include "mesh/gmsh_mesher.h"
#include "mesh/mesh_quality.h"
#include "mesh/mesh_worker.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>

#include <unistd.h>

namespace roche::mesh {

namespace {

// Bump when the mesher or the file layout changes: old cache entries are then ignored.
constexpr const char *mesher_version = "roche-mesh-5"; // 5: gmsh on the worker's own thread

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void *data, std::size_t n) {
    const auto *p = static_cast<const unsigned char *>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  void add(const std::string &s) { add(s.data(), s.size()); }
};

} // namespace

std::string mesh_cache_key(const BodyShape &shape, const MeshParameters &parameters) {
  Fnv1a hash;
  hash.add(mesher_version);
  hash.add(parameters.fingerprint());
  hash.add(shape.surface.vertices.data(), shape.surface.vertices.size() * sizeof(Vec3));
  hash.add(shape.surface.triangles.data(),
           shape.surface.triangles.size() * sizeof(shape.surface.triangles[0]));
  if (shape.ellipsoid_semiaxes)
    hash.add(shape.ellipsoid_semiaxes->data(), 3 * sizeof(double));
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << hash.h;
  return s.str();
}

namespace {

constexpr const char *kind = "mesh";
constexpr std::uint32_t kind_version = 1;
static_assert(sizeof(Vec3) == 3 * sizeof(double), "vertices are stored as doubles");

// The report's fields by kind, the one list both directions use.
std::array<std::size_t *, 7> counts(MeshReport &r) {
  return {&r.n_cells,        &r.n_vertices,           &r.n_boundary_faces, &r.n_inverted,
          &r.n_curved_edges, &r.n_straightened_edges, &r.n_patches};
}
std::array<double *, 13> reals(MeshReport &r) {
  return {&r.element_size,     &r.mean_boundary_edge, &r.min_quality,        &r.mean_quality,
          &r.min_dihedral_deg, &r.max_dihedral_deg,   &r.shape_volume,       &r.straight_volume,
          &r.mesh_volume,      &r.volume_error,       &r.mesh_centre_offset, &r.density_scale,
          &r.meshing_seconds};
}
std::array<std::array<double, 3> *, 4> triples(MeshReport &r) {
  return {&r.shape_deeve, &r.mesh_deeve, &r.shape_principal_moments, &r.mesh_principal_moments};
}

ArchiveWriter mesh_archive(const TetMesh &mesh, const std::string &input_key) {
  ArchiveWriter w({kind, kind_version, "", input_key});
  w.put_string("mesher", mesher_version);
  w.put_array<double>("vertices", mesh.vertices.empty() ? nullptr : mesh.vertices[0].data(),
                      3 * mesh.vertices.size());
  w.put_array<unsigned>("cells", mesh.cells.empty() ? nullptr : mesh.cells[0].data(),
                        4 * mesh.cells.size());
  w.put_array<unsigned>("boundary_faces",
                        mesh.boundary_faces.empty() ? nullptr : mesh.boundary_faces[0].data(),
                        3 * mesh.boundary_faces.size());
  w.put("quadratic", mesh.geometry == MeshParameters::Geometry::quadratic);
  std::vector<std::uint64_t> keys;
  std::vector<double> points;
  for (const auto &[key, p] : mesh.curved_midpoints) {
    keys.push_back(key);
    points.insert(points.end(), {p[0], p[1], p[2]});
  }
  w.put_array("curved_keys", keys);
  w.put_array("curved_points", points);
  w.put("density_scale", mesh.density_scale);
  MeshReport r = mesh.report;
  std::vector<std::uint64_t> n;
  for (auto *c : counts(r))
    n.push_back(*c);
  std::vector<double> x;
  for (auto *v : reals(r))
    x.push_back(*v);
  for (auto *t : triples(r))
    x.insert(x.end(), t->begin(), t->end());
  w.put_array("report/counts", n);
  w.put_array("report/reals", x);
  w.put_string("report/geometry", r.geometry);
  w.put_string("report/mass_correction", r.mass_correction);
  w.put("report/from_cache", r.from_cache);
  std::string notes;
  for (const auto &note : r.notes)
    notes += note + '\n';
  w.put_string("report/notes", notes);
  return w;
}

/// Throws InputError (damaged, truncated, foreign) or ComputationError (another mesher).
TetMesh mesh_from(const ArchiveReader &r) {
  if (r.get_string("mesher") != mesher_version)
    throw ComputationError(r.source() + ": written by another mesher version");
  TetMesh mesh;
  const auto v = r.get_array<double>("vertices");
  const auto c = r.get_array<unsigned>("cells");
  const auto f = r.get_array<unsigned>("boundary_faces");
  if (v.size() % 3 || c.size() % 4 || f.size() % 3)
    r.malformed("the mesh arrays are incomplete");
  mesh.vertices.resize(v.size() / 3);
  std::memcpy(mesh.vertices.data(), v.data(), v.size() * sizeof(double));
  mesh.cells.resize(c.size() / 4);
  std::memcpy(mesh.cells.data(), c.data(), c.size() * sizeof(unsigned));
  mesh.boundary_faces.resize(f.size() / 3);
  std::memcpy(mesh.boundary_faces.data(), f.data(), f.size() * sizeof(unsigned));
  mesh.geometry = r.get_flag("quadratic") ? MeshParameters::Geometry::quadratic
                                          : MeshParameters::Geometry::straight;
  const auto keys = r.get_array<std::uint64_t>("curved_keys");
  const auto points = r.get_array<double>("curved_points");
  if (points.size() != 3 * keys.size())
    r.malformed("curved mid-edge nodes are incomplete");
  for (std::size_t i = 0; i < keys.size(); ++i)
    mesh.curved_midpoints.emplace(keys[i],
                                  Vec3{points[3 * i], points[3 * i + 1], points[3 * i + 2]});
  mesh.density_scale = r.get<double>("density_scale");
  MeshReport &rep = mesh.report;
  const auto n = r.get_array<std::uint64_t>("report/counts");
  const auto x = r.get_array<double>("report/reals");
  const auto cf = counts(rep);
  const auto rf = reals(rep);
  const auto tf = triples(rep);
  if (n.size() != cf.size() || x.size() != rf.size() + 3 * tf.size())
    r.malformed("the mesh report is incomplete");
  for (std::size_t i = 0; i < cf.size(); ++i)
    *cf[i] = n[i];
  for (std::size_t i = 0; i < rf.size(); ++i)
    *rf[i] = x[i];
  for (std::size_t i = 0; i < tf.size(); ++i)
    for (unsigned k = 0; k < 3; ++k)
      (*tf[i])[k] = x[rf.size() + 3 * i + k];
  rep.geometry = r.get_string("report/geometry");
  rep.mass_correction = r.get_string("report/mass_correction");
  rep.from_cache = r.get_flag("report/from_cache");
  std::istringstream notes(r.get_string("report/notes"));
  for (std::string line; std::getline(notes, line);)
    rep.notes.push_back(line);
  const std::size_t nv = mesh.vertices.size();
  for (const auto &cell : mesh.cells)
    for (unsigned k : cell)
      if (k >= nv)
        r.malformed("a cell names a vertex that does not exist");
  // The boundary and the coordinates too (a boundary face out of range was read past the end
  // of the vertices: found by fuzzing, docs/developing.md#fuzzing).
  for (const auto &face : mesh.boundary_faces)
    for (unsigned k : face)
      if (k >= nv)
        r.malformed("a boundary face names a vertex that does not exist");
  for (const auto &x : mesh.vertices)
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      r.malformed("a vertex has a non-finite coordinate");
  if (!std::isfinite(mesh.density_scale) || !(mesh.density_scale > 0))
    r.malformed("the density scale is not a positive number");
  return mesh;
}

} // namespace

std::string mesh_cache_inputs(const BodyShape &shape, const MeshParameters &parameters) {
  Fnv1a hash;
  hash.add(shape.surface.vertices.data(), shape.surface.vertices.size() * sizeof(Vec3));
  hash.add(shape.surface.triangles.data(),
           shape.surface.triangles.size() * sizeof(shape.surface.triangles[0]));
  std::ostringstream s;
  s.precision(17);
  s << "Mesher version = " << mesher_version << "\n"
    << "Mesh parameters = " << parameters.fingerprint() << "\n"
    << "Surface = " << shape.surface.vertices.size() << " vertices, "
    << shape.surface.triangles.size() << " triangles, hash " << std::hex << std::setw(16)
    << std::setfill('0') << hash.h << std::dec << "\n";
  if (shape.ellipsoid_semiaxes)
    s << "Ellipsoid semiaxes (m) = " << (*shape.ellipsoid_semiaxes)[0] << ", "
      << (*shape.ellipsoid_semiaxes)[1] << ", " << (*shape.ellipsoid_semiaxes)[2] << "\n";
  return s.str();
}

void write_tet_mesh(std::ostream &out, const TetMesh &mesh) {
  const std::string bytes = mesh_archive(mesh, "").bytes();
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TetMesh read_tet_mesh(std::istream &in, const std::string &name) {
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return mesh_from(ArchiveReader(std::move(bytes), name, kind, kind_version));
  } catch (const InputError &error) {
    throw ComputationError(error.what());
  }
}

void save_tet_mesh(const TetMesh &mesh, const std::filesystem::path &file,
                   const std::string &input_key) {
  std::filesystem::create_directories(file.parent_path().empty() ? "." : file.parent_path());
  mesh_archive(mesh, input_key).write(file); // atomic: temporary file + rename
}

TetMesh load_tet_mesh(const std::filesystem::path &file, const std::string &input_key) {
  try {
    const auto r = ArchiveReader::read(file, kind, kind_version);
    if (!input_key.empty() && r.header().input_key != input_key)
      throw ComputationError(file.string() + ": made from other inputs (stale cache entry)");
    return mesh_from(r);
  } catch (const InputError &error) {
    throw ComputationError(error.what());
  }
}

std::filesystem::path default_mesh_cache_directory(const std::filesystem::path &output_directory) {
  return output_directory / "mesh-cache";
}

TetMesh build_or_load_mesh(const BodyShape &shape, const MeshParameters &parameters,
                           const std::filesystem::path &cache_directory) {
  const std::filesystem::path file =
      cache_directory / ("mesh-" + mesh_cache_key(shape, parameters) + ".bin");
  // The file name is a hash of the inputs; the file holds their text, so that an entry whose
  // name matches by accident (or a stale one) is rebuilt, not used.
  const std::string inputs = mesh_cache_inputs(shape, parameters);
  if (parameters.cache && std::filesystem::exists(file)) {
    try {
      TetMesh mesh = load_tet_mesh(file, inputs);
      // The stored report is the one of the run that built the mesh; refresh what depends on
      // the shape and on the mass correction (which is not part of the key).
      compute_mesh_report(mesh, shape);
      apply_mass_correction(mesh, parameters.mass_correction);
      mesh.report.from_cache = true;
      return mesh;
    } catch (const ComputationError &) {
      // Unreadable entry: rebuild and overwrite it.
    }
  }
  TetMesh mesh = generate_tet_mesh_isolated(shape, parameters);
  if (parameters.cache) {
    try {
      save_tet_mesh(mesh, file, inputs);
    } catch (const std::exception &error) {
      mesh.report.notes.push_back(std::string("mesh not cached: ") + error.what());
    }
  }
  return mesh;
}

} // namespace roche::mesh
