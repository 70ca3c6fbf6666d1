#pragma once
// The body's shape in the body frame, with its exact mass properties: what every other module
// asks the mesh module for. (Implemented by mesh/body_shape.cc.)
#include "mesh/mass_properties.h"
#include "mesh/shape_parameters.h"
#include "mesh/triangle_surface.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace roche::mesh {

struct BodyShape {
  /// Closed surface in the body frame (origin at the centre of mass, x least moment, z greatest).
  TriangleSurface surface;
  /// Mass properties per unit density of `surface` (polyhedral integrals; for an analytic
  /// ellipsoid, those of the exact ellipsoid).
  MassProperties mass_properties;
  /// Set for analytic shapes (ellipsoid, sphere): exact semiaxes along x, y, z [m].
  std::optional<std::array<double, 3>> ellipsoid_semiaxes;
  /// Rotation R and translation t that took the input coordinates p to the body frame:
  /// p_body = R (p - t).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();

  /// DEEVE semiaxes (a >= b >= c) [m]: the exact semiaxes of an analytic ellipsoid, else the
  /// dynamically equivalent equal-volume ellipsoid of the surface.
  std::array<double, 3> deeve() const;
  double volume() const { return mass_properties.volume; }

  /// Repairs made while reading the file (merged vertices, flipped orientation), one line each.
  std::vector<std::string> input_notes;
  /// V - E + F of the surface (2: genus 0, what the mesher needs).
  int euler_characteristic = 2;
};

/// Read (or generate) the shape of the case, validate it and move it into the body frame.
/// Throws InputError naming the file and the offending line/face/edge on bad input.
BodyShape load_body_shape(const ShapeParameters &parameters);
/// Same, also appending the repair notes to `notes`.
BodyShape load_body_shape(const ShapeParameters &parameters, std::vector<std::string> *notes);

/// Move a validated surface (any frame, metres) into its body frame: origin at the centre of
/// mass and, if `principal_axes`, x/y/z along the axes of least/middle/greatest moment.
BodyShape body_shape_from_surface(TriangleSurface surface, bool principal_axes = true);
/// Same, with the body axes given by the case: the rows of `rotation` are the body's x, y and z
/// axes in the input coordinates (a proper rotation, e.g. from explicit_body_axes()).
BodyShape body_shape_from_surface(TriangleSurface surface, const Eigen::Matrix3d &rotation);

/// The rotation whose rows are x/|x|, z x x, z/|z|, for body x and z axes given in the input
/// coordinates. Throws InputError naming Body/Body x axis or Body/Body z axis when one is zero or
/// non-finite, or when they are not perpendicular (|cos| > 1e-3, 0.06 deg); a smaller deviation
/// is removed by turning z in the x-z plane.
Eigen::Matrix3d explicit_body_axes(const std::array<double, 3> &x_axis,
                                   const std::array<double, 3> &z_axis);

/// An analytic ellipsoid (semiaxes a >= b >= c along x, y, z [m]) with exact mass properties and
/// a triangulated surface of 20 * 4^subdivisions facets.
BodyShape analytic_body_shape(const std::array<double, 3> &semiaxes, unsigned subdivisions = 5);

} // namespace roche::mesh
