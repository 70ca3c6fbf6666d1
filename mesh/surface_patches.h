#pragma once
// Splitting a closed genus-0 triangulation into patches that are topological discs, so that gmsh
// can parametrise each one (it cannot parametrise a whole closed surface: docs/mesh.md#gmsh-facts).
#include "mesh/triangle_surface.h"

#include <vector>

namespace roche::mesh {

/// Triangle across each edge (t.v[k], t.v[k+1]) of every triangle of a closed manifold surface.
std::vector<std::array<unsigned, 3>> triangle_neighbours(const TriangleSurface &surface);

/// V - E + F of the whole surface (2 for a closed genus-0 surface).
int euler_characteristic(const TriangleSurface &surface);

/// True when the triangles flagged with `patch` form one edge-connected topological disc:
/// Euler characteristic 1 and a boundary that never touches itself.
bool is_topological_disc(const TriangleSurface &surface,
                         const std::vector<std::array<unsigned, 3>> &neighbours,
                         const std::vector<unsigned> &patch_of, unsigned patch);

/// Patch number of every triangle. Start: the cube face the direction from `centre` to the
/// triangle's centroid points to, smoothed, split into connected parts; parts smaller than
/// `min_patch_area` are merged into a neighbour; any patch that is not a disc is bisected
/// (plane through its centroid, normal to its longest extent) until all are discs. `extra_splits`
/// bisects every patch that many more times (used when gmsh fails on the coarser split).
/// Throws ComputationError if no disc split is found.
std::vector<unsigned> disc_patches(const TriangleSurface &surface, const Vec3 &centre,
                                   double min_patch_area, unsigned extra_splits = 0);

} // namespace roche::mesh
