#pragma once
// Reusing meshes between commands: a mesh is stored under a key hashed from the body-frame
// surface (so the shape file's contents and orientation), the Mesh parameters that change the
// mesh, and the mesher's version. Mass correction is re-applied on load (it does not change the
// mesh).
#include "mesh/body_shape.h"
#include "mesh/mesh_parameters.h"
#include "mesh/tet_mesh.h"

#include <filesystem>
#include <iosfwd>
#include <string>

namespace roche::mesh {

/// 16 hex digits identifying (shape, mesh parameters, mesher version): the cache file's name.
std::string mesh_cache_key(const BodyShape &shape, const MeshParameters &parameters);
/// The same inputs as text (one "name = value" line each, base/input_key.h): the input key that
/// a cache file carries and is checked against on load.
std::string mesh_cache_inputs(const BodyShape &shape, const MeshParameters &parameters);

/// Binary form of a mesh (base/binary_archive.h): vertices, cells, boundary faces, curved
/// mid-edge nodes, density scale and the whole report (for the cache and for broadcasting
/// between processes).
void write_tet_mesh(std::ostream &out, const TetMesh &mesh);
/// Throws ComputationError if the stream does not hold a complete mesh of this version.
TetMesh read_tet_mesh(std::istream &in, const std::string &name);

/// The binary form in a file, written atomically (temporary file + rename), carrying
/// `input_key` (mesh_cache_inputs()).
void save_tet_mesh(const TetMesh &mesh, const std::filesystem::path &file,
                   const std::string &input_key = "");
/// Throws ComputationError if the file is not a complete, intact Roche mesh file or (for a
/// non-empty `input_key`) was made from other inputs.
TetMesh load_tet_mesh(const std::filesystem::path &file, const std::string &input_key = "");

/// `<output folder>/mesh-cache`: where commands of a case keep their meshes.
std::filesystem::path default_mesh_cache_directory(const std::filesystem::path &output_directory);

/// The mesh of `shape` for `parameters`: loaded from `cache_directory` when a mesh with the same
/// key is there and parameters.cache is set, else generated (generate_tet_mesh) and stored.
/// The report is recomputed against `shape` either way; report.from_cache tells which.
TetMesh build_or_load_mesh(const BodyShape &shape, const MeshParameters &parameters,
                           const std::filesystem::path &cache_directory);

} // namespace roche::mesh
