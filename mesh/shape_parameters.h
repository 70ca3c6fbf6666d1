#pragma once
// The shape part of the `Body` section: where the body's surface comes from and how it is
// oriented in the body frame (docs/theory.md#body-frame).
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <filesystem>
#include <string>

namespace roche::mesh {

struct ShapeParameters {
  enum class Kind { file, ellipsoid, sphere };
  Kind kind = Kind::file;
  std::filesystem::path file = "/usr/share/stellarium/models/m1phobos.obj.gz";
  double file_unit = 1e3;                                   ///< metres per file unit (km default)
  std::array<double, 3> semiaxes{12.95e3, 11.30e3, 9.16e3}; ///< [m], ellipsoid
  double radius = 11.0e3;                                   ///< [m], sphere
  /// How a shape file is turned into the body frame (its origin always goes to the centre of
  /// mass): along its principal axes, keeping the file's axes, or along axes the case gives.
  enum class Orientation { principal_axes, as_given, explicit_axes };
  Orientation orientation = Orientation::principal_axes;
  /// Orientation::explicit_axes: directions of body x (toward the primary) and body z (spin
  /// axis) in the file's coordinates; any length, perpendicular. Body y = z x x.
  std::array<double, 3> body_x_axis{1, 0, 0};
  std::array<double, 3> body_z_axis{0, 0, 1};
  /// Facets of the triangulated analytic surfaces (ellipsoid/sphere), for gravity and plots.
  unsigned analytic_surface_subdivisions = 5;

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Parses the Body section's shape entries. Relative file names are resolved against
  /// `case_directory`. Throws InputError naming the parameter on impossible values.
  void parse_parameters(dealii::ParameterHandler &prm,
                        const std::filesystem::path &case_directory = {});
};

} // namespace roche::mesh
