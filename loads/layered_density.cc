#include "loads/layered_density.h"

#include "base/errors.h"
#include "mesh/mass_properties.h"

#include <cmath>
#include <sstream>

namespace roche::loads {

EllipsoidRegion::EllipsoidRegion(const std::array<double, 3> &semiaxes, const Vec3 &centre)
    : semiaxes_(semiaxes)
    , centre_(centre) {
  for (double s : semiaxes_)
    if (!(s > 0) || !std::isfinite(s))
      throw InputError("ellipsoidal region: semiaxes must be > 0");
}

bool EllipsoidRegion::contains(const Vec3 &x) const {
  double s = 0;
  for (int d = 0; d < 3; ++d) {
    const double t = (x[d] - centre_[d]) / semiaxes_[d];
    s += t * t;
  }
  return s <= 1;
}

double EllipsoidRegion::volume() const {
  return 4.0 / 3.0 * M_PI * semiaxes_[0] * semiaxes_[1] * semiaxes_[2];
}

std::string EllipsoidRegion::describe() const {
  std::ostringstream s;
  s << "ellipsoid " << semiaxes_[0] / 1e3 << " x " << semiaxes_[1] / 1e3 << " x "
    << semiaxes_[2] / 1e3 << " km";
  if (centre_.norm() > 0)
    s << " at (" << centre_[0] / 1e3 << ", " << centre_[1] / 1e3 << ", " << centre_[2] / 1e3
      << ") km";
  return s.str();
}

SurfaceRegion::SurfaceRegion(mesh::TriangleSurface surface)
    : surface_(std::move(surface)) {
  if (surface_.triangles.empty() || surface_.vertices.empty())
    throw InputError("region: the surface " + surface_.source + " has no facets");
  low_ = high_ = surface_.vertices.front();
  for (const Vec3 &v : surface_.vertices) {
    low_ = low_.cwiseMin(v);
    high_ = high_.cwiseMax(v);
  }
  volume_ = mesh::compute_mass_properties(surface_).volume;
}

bool SurfaceRegion::contains(const Vec3 &x) const {
  for (int d = 0; d < 3; ++d)
    if (x[d] < low_[d] || x[d] > high_[d])
      return false;
  return mesh::contains(surface_, x);
}

std::string SurfaceRegion::describe() const {
  std::ostringstream s;
  s << surface_.source << " (" << surface_.n_triangles() << " facets)";
  return s.str();
}

LayeredDensity::LayeredDensity(double outer_density, std::vector<Layer> layers)
    : outer_(outer_density)
    , layers_(std::move(layers)) {
  if (!(outer_ > 0) || !std::isfinite(outer_))
    throw InputError("layered density: the outer density must be > 0");
  for (const auto &l : layers_) {
    if (!l.region)
      throw InputError("layered density: null region");
    if (!(l.density > 0) || !std::isfinite(l.density))
      throw InputError("layered density: region " + l.region->describe() + " needs a density > 0");
  }
}

double LayeredDensity::operator()(const Vec3 &x) const {
  for (auto l = layers_.rbegin(); l != layers_.rend(); ++l)
    if (l->region->contains(x))
      return l->density;
  return outer_;
}

double LayeredDensity::mass(double body_volume) const {
  double m = outer_ * body_volume, previous = outer_;
  for (const auto &l : layers_) {
    m += (l.density - previous) * l.region->volume();
    previous = l.density;
  }
  return m;
}

std::string LayeredDensity::describe() const {
  std::ostringstream s;
  s << outer_ << " kg/m^3 outside";
  for (const auto &l : layers_)
    s << ", " << l.density << " kg/m^3 in " << l.region->describe();
  return s.str();
}

} // namespace roche::loads
