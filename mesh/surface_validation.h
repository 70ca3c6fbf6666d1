#pragma once
// Validation and repair of a surface read from a file: what makes it a closed, orientable,
// manifold, outward-oriented triangulation, with one-line messages naming the file and the face,
// edge or vertex at fault.
#include "mesh/shape_reader.h"
#include "mesh/triangle_surface.h"

#include <string>
#include <vector>

namespace roche::mesh {

struct ValidationOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal are one vertex.
  double merge_tolerance_relative = 1e-9;
  /// Faces with area below this fraction of the squared bounding-box diagonal are degenerate.
  double degenerate_area_relative = 1e-14;
  /// Self-intersections are decided with exact predicates; this fraction of the bounding-box
  /// diagonal is the tolerance for the two cases rounding leaves undecidable: faces lying in
  /// one plane to within it overlap if they do in that plane, and faces sharing an edge whose
  /// apexes lie this close to each other's plane on the same side are folded onto each other.
  double self_intersection_tolerance_relative = 1e-9;
};

/// What validate_surface() found and repaired.
struct ValidationReport {
  std::string format;              ///< reader's format name
  std::size_t n_vertices_read = 0; ///< as in the file
  std::size_t n_triangles_read = 0;
  std::size_t merged_vertices = 0;  ///< duplicates (within the tolerance) merged away
  std::size_t unused_vertices = 0;  ///< vertices no face uses, dropped
  bool orientation_flipped = false; ///< the file's faces pointed inward and were all flipped
  int euler_characteristic = 0;     ///< V - E + F of the closed surface (2 for genus 0)
  int genus() const { return (2 - euler_characteristic) / 2; }
  /// One line per repair, e.g. "merged 12 duplicate vertices (tolerance 3e-08 km)".
  std::vector<std::string> notes;
};

/// Check a raw surface and return it as a closed outward-oriented triangulation in metres
/// (`metres_per_unit` scales file units). Rejects (InputError): degenerate faces, open surfaces
/// (an edge not shared by exactly two faces), non-manifold edges and vertices, inconsistent
/// orientation, several disconnected parts, zero enclosed volume, self-intersections (faces
/// crossing or touching other than along their shared vertices and edges, checked once the
/// surface is known to be closed, manifold and consistently oriented; the first pair is named).
/// Volume, orientation and self-intersections use exact predicates (CGAL, surface_checks.h).
/// Repairs and reports:
/// duplicate vertices (merged), unused vertices (dropped), a globally inward orientation
/// (flipped).
TriangleSurface validate_surface(const RawSurface &raw, double metres_per_unit,
                                 ValidationReport *report = nullptr,
                                 const ValidationOptions &options = {});

} // namespace roche::mesh
