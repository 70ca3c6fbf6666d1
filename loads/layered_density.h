#pragma once
// Density of a layered body at a point (docs/loads.md#layered-bodies): the outer density everywhere
// in the body, replaced inside each nested region (a core) by that region's density. The regions
// are the same as those of LayeredGravity (loads/layered_gravity.h), so the finite-element solve
// weights its body force, mass and inertia with the density the self-gravity was computed for.
//
// Point-in-region tests: an axis-aligned ellipsoid in closed form, a closed triangulated
// surface by its generalised winding number (the sum of the van Oosterom & Strackee facet solid
// angles / 4 pi, mesh::winding_number: ~1 inside, ~0 outside, robust for any closed
// triangulation, not only convex ones), after a bounding-box rejection.
#include "loads/body_force.h"
#include "mesh/triangle_surface.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace roche::loads {

/// A closed region of the body frame.
class Region {
public:
  virtual ~Region() = default;
  /// True when x [m] is inside (points on the boundary: either answer).
  virtual bool contains(const Vec3 &x) const = 0;
  virtual double volume() const = 0; ///< [m^3]
  virtual std::string describe() const = 0;
};

/// x^2/a^2 + y^2/b^2 + z^2/c^2 <= 1 about `centre`, semiaxes along x, y, z.
class EllipsoidRegion : public Region {
public:
  /// Throws InputError unless every semiaxis is > 0.
  explicit EllipsoidRegion(const std::array<double, 3> &semiaxes,
                           const Vec3 &centre = Vec3::Zero());
  bool contains(const Vec3 &x) const override;
  double volume() const override;
  std::string describe() const override;

private:
  std::array<double, 3> semiaxes_;
  Vec3 centre_;
};

/// The inside of a closed, outward-oriented triangulated surface: winding number > 1/2.
/// Cost n_facets per point inside the bounding box, nothing outside it.
class SurfaceRegion : public Region {
public:
  /// Throws InputError for a surface without facets.
  explicit SurfaceRegion(mesh::TriangleSurface surface);
  bool contains(const Vec3 &x) const override;
  double volume() const override { return volume_; }
  std::string describe() const override;

private:
  mesh::TriangleSurface surface_;
  Vec3 low_, high_;
  double volume_ = 0;
};

/// Outer density, replaced inside nested regions (outermost first: a point takes the density
/// of the innermost region that contains it).
class LayeredDensity {
public:
  struct Layer {
    std::shared_ptr<const Region> region;
    double density; ///< [kg m^-3]
  };
  /// Throws InputError for a non-positive density or a null region.
  LayeredDensity(double outer_density, std::vector<Layer> layers);

  double operator()(const Vec3 &x) const; ///< [kg m^-3]
  /// Mass [kg] of a body of volume `body_volume` [m^3] containing all the regions:
  /// rho_0 V + sum_k (rho_k - rho_{k-1}) V_k.
  double mass(double body_volume) const;
  double outer_density() const { return outer_; }
  const std::vector<Layer> &layers() const { return layers_; }
  /// One line: the density of each region.
  std::string describe() const;

private:
  double outer_;
  std::vector<Layer> layers_;
};

} // namespace roche::loads
