#include "mesh/shape_parameters.h"

#include "base/errors.h"
#include "mesh/body_shape.h"

#include <cmath>
#include <sstream>

namespace roche::mesh {

void ShapeParameters::declare_parameters(dealii::ParameterHandler &prm) {
  using namespace dealii::Patterns;
  prm.enter_subsection("Body");
  prm.declare_entry("Shape", "file", Selection("file|ellipsoid|sphere"),
                    "Where the shape comes from: a closed triangulated surface ('file'), a "
                    "triaxial ellipsoid with 'Semiaxes (km)', or a sphere of 'Radius (km)'.");
  prm.declare_entry("Shape file", "/usr/share/stellarium/models/m1phobos.obj.gz", Anything(),
                    "Closed triangulated surface: Wavefront OBJ, STL (ASCII or binary), PLY "
                    "(ASCII or binary) or a vertex-facet table, optionally gzip-compressed. "
                    "Relative paths are taken from the case file's folder. Default: the Phobos "
                    "model of Debian's stellarium-data.");
  prm.declare_entry("Shape units", "km", Selection("km|m"),
                    "Length unit of the coordinates in the shape file.");
  prm.declare_entry("Semiaxes (km)", "12.95, 11.30, 9.16", List(Double(0), 3, 3),
                    "Semiaxes a >= b >= c of the ellipsoid along x (toward the primary), y "
                    "(along-track) and z (spin axis) [km]. Default: Phobos' DEEVE (Ernst et al. "
                    "2023).");
  prm.declare_entry("Radius (km)", "11.0", Double(0), "Radius of the sphere [km].");
  prm.declare_entry("Orientation", "principal axes", Selection("principal axes|as given|explicit"),
                    "'principal axes': rotate the shape so that x is the axis of least moment "
                    "of inertia (toward the primary) and z that of greatest (spin axis), origin "
                    "at the centre of mass; 'as given': keep the file's axes, only move the "
                    "origin to the centre of mass; 'explicit': body x and z along 'Body x axis' "
                    "and 'Body z axis', origin at the centre of mass. Shape files only.");
  prm.declare_entry("Body x axis", "1, 0, 0", List(Double(), 3, 3),
                    "With Orientation = explicit: direction of body x (toward the primary) in "
                    "the shape file's coordinates (any length).");
  prm.declare_entry("Body z axis", "0, 0, 1", List(Double(), 3, 3),
                    "With Orientation = explicit: direction of body z (spin axis) in the shape "
                    "file's coordinates (any length, perpendicular to 'Body x axis'); body y = z "
                    "x x.");
  prm.declare_entry("Analytic surface subdivisions", "5", Integer(1, 9),
                    "Refinements of the icosahedron used to triangulate an ellipsoid or sphere "
                    "(20 * 4^n facets) where a surface is needed (gravity checks, pictures).");
  prm.leave_subsection();
}

void ShapeParameters::parse_parameters(dealii::ParameterHandler &prm,
                                       const std::filesystem::path &case_directory) {
  prm.enter_subsection("Body");
  const std::string shape = prm.get("Shape");
  kind = shape == "file" ? Kind::file : shape == "ellipsoid" ? Kind::ellipsoid : Kind::sphere;
  file = prm.get("Shape file");
  if (file.is_relative() && !case_directory.empty())
    file = case_directory / file;
  file_unit = prm.get("Shape units") == "km" ? 1e3 : 1.0;
  const std::string list = prm.get("Semiaxes (km)");
  radius = prm.get_double("Radius (km)") * 1e3;
  const std::string orientation_name = prm.get("Orientation");
  orientation = orientation_name == "principal axes" ? Orientation::principal_axes
                : orientation_name == "as given"     ? Orientation::as_given
                                                     : Orientation::explicit_axes;
  const std::string x_list = prm.get("Body x axis"), z_list = prm.get("Body z axis");
  analytic_surface_subdivisions = prm.get_integer("Analytic surface subdivisions");
  prm.leave_subsection();

  auto vector_of = [](const std::string &text) {
    std::array<double, 3> v{};
    std::istringstream in(text);
    std::string item;
    for (unsigned i = 0; i < 3 && std::getline(in, item, ','); ++i)
      v[i] = std::stod(item);
    return v;
  };
  body_x_axis = vector_of(x_list);
  body_z_axis = vector_of(z_list);
  if (kind == Kind::file && orientation == Orientation::explicit_axes)
    explicit_body_axes(body_x_axis, body_z_axis); // throws InputError naming the parameter

  std::istringstream in(list);
  std::string item;
  for (unsigned i = 0; i < 3 && std::getline(in, item, ','); ++i)
    semiaxes[i] = std::stod(item) * 1e3;
  if (kind == Kind::ellipsoid) {
    if (!(semiaxes[2] > 0))
      throw InputError("Body/Semiaxes (km) must all be > 0");
    if (!(semiaxes[0] >= semiaxes[1] && semiaxes[1] >= semiaxes[2])) {
      std::ostringstream m;
      m << "Body/Semiaxes (km) must satisfy a >= b >= c (x toward the primary, z the spin axis); "
           "got "
        << list;
      throw InputError(m.str());
    }
  }
  if (kind == Kind::sphere && !(radius > 0))
    throw InputError("Body/Radius (km) must be > 0");
}

} // namespace roche::mesh
