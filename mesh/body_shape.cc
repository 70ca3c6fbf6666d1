#include "mesh/body_shape.h"

#include "base/errors.h"
#include "mesh/analytic_shapes.h"
#include "mesh/shape_reader.h"
#include "mesh/surface_validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace roche::mesh {

std::array<double, 3> BodyShape::deeve() const {
  return ellipsoid_semiaxes ? *ellipsoid_semiaxes : mass_properties.deeve;
}

namespace {

BodyShape to_body_frame(TriangleSurface surface, const Eigen::Matrix3d *given_rotation,
                        bool principal_axes) {
  BodyShape shape;
  const MassProperties input = compute_mass_properties(surface);
  shape.translation = input.centre_of_mass;
  shape.rotation = given_rotation   ? *given_rotation
                   : principal_axes ? Eigen::Matrix3d(input.principal_axes.transpose())
                                    : Eigen::Matrix3d::Identity();
  for (auto &p : surface.vertices)
    p = shape.rotation * (p - shape.translation);
  shape.surface = std::move(surface);
  // Recomputed in the body frame (centre of mass ~0, axes ~identity, to rounding).
  shape.mass_properties = compute_mass_properties(shape.surface);
  return shape;
}

std::string vector_text(const std::array<double, 3> &v) {
  std::ostringstream s;
  s << v[0] << ", " << v[1] << ", " << v[2];
  return s.str();
}

} // namespace

BodyShape body_shape_from_surface(TriangleSurface surface, bool principal_axes) {
  return to_body_frame(std::move(surface), nullptr, principal_axes);
}

BodyShape body_shape_from_surface(TriangleSurface surface, const Eigen::Matrix3d &rotation) {
  return to_body_frame(std::move(surface), &rotation, false);
}

Eigen::Matrix3d explicit_body_axes(const std::array<double, 3> &x_axis,
                                   const std::array<double, 3> &z_axis) {
  const Vec3 x(x_axis[0], x_axis[1], x_axis[2]), z(z_axis[0], z_axis[1], z_axis[2]);
  if (!x.allFinite() || !(x.norm() > 0))
    throw InputError("Body/Body x axis = " + vector_text(x_axis) +
                     " is not a direction (needs a non-zero, finite vector)");
  if (!z.allFinite() || !(z.norm() > 0))
    throw InputError("Body/Body z axis = " + vector_text(z_axis) +
                     " is not a direction (needs a non-zero, finite vector)");
  const Vec3 ex = x.normalized();
  const double cosine = ex.dot(z.normalized());
  if (std::abs(cosine) > 1e-3) {
    std::ostringstream m;
    m << "Body/Body z axis = " << vector_text(z_axis)
      << " is not perpendicular to Body/Body x axis = " << vector_text(x_axis) << " (angle "
      << std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / M_PI << " deg)";
    throw InputError(m.str());
  }
  const Vec3 ez = (z - ex.dot(z) * ex).normalized();
  Eigen::Matrix3d r;
  r.row(0) = ex.transpose();
  r.row(1) = ez.cross(ex).transpose();
  r.row(2) = ez.transpose();
  return r;
}

BodyShape analytic_body_shape(const std::array<double, 3> &semiaxes, unsigned subdivisions) {
  BodyShape shape;
  shape.surface = ellipsoid_surface(semiaxes, subdivisions);
  shape.mass_properties = ellipsoid_mass_properties(semiaxes);
  shape.ellipsoid_semiaxes = semiaxes;
  return shape;
}

BodyShape load_body_shape(const ShapeParameters &parameters, std::vector<std::string> *notes) {
  switch (parameters.kind) {
  case ShapeParameters::Kind::ellipsoid:
    return analytic_body_shape(parameters.semiaxes, parameters.analytic_surface_subdivisions);
  case ShapeParameters::Kind::sphere:
    return analytic_body_shape({parameters.radius, parameters.radius, parameters.radius},
                               parameters.analytic_surface_subdivisions);
  case ShapeParameters::Kind::file:
    break;
  }
  const RawSurface raw = read_shape_file(parameters.file);
  ValidationReport report;
  TriangleSurface surface = validate_surface(raw, parameters.file_unit, &report);
  BodyShape shape =
      parameters.orientation == ShapeParameters::Orientation::explicit_axes
          ? body_shape_from_surface(std::move(surface), explicit_body_axes(parameters.body_x_axis,
                                                                           parameters.body_z_axis))
          : body_shape_from_surface(std::move(surface),
                                    parameters.orientation ==
                                        ShapeParameters::Orientation::principal_axes);
  shape.input_notes = report.notes;
  shape.euler_characteristic = report.euler_characteristic;
  if (notes)
    notes->insert(notes->end(), report.notes.begin(), report.notes.end());
  return shape;
}

BodyShape load_body_shape(const ShapeParameters &parameters) {
  return load_body_shape(parameters, nullptr);
}

} // namespace roche::mesh
