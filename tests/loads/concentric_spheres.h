#pragma once
// A homogeneous core inside a homogeneous sphere, the closed-form reference of the layered-body
// tests: the mass inside a radius (shell theorem) and the body as the sum of two closed-form
// spheres (the outer one at the shell density, the core at the density contrast).
#include "base/constants.h"
#include "loads/ellipsoid_gravity.h"
#include "loads/layered_gravity.h"

#include <array>
#include <memory>

namespace roche::loads::testing {

struct ConcentricSpheres {
  double R = 0, Rc = 0;        ///< [m] outer and core radius, Rc < R
  double rho_s = 0, rho_c = 0; ///< [kg m^-3] shell and core density

  /// Mass inside radius r [kg].
  double mass_within(double r) const {
    const double k = 4.0 / 3 * constants::pi;
    if (r < Rc)
      return k * r * r * r * rho_c;
    const double rr = r < R ? r : R;
    return k * (Rc * Rc * Rc * rho_c + (rr * rr * rr - Rc * Rc * Rc) * rho_s);
  }
  double mass() const { return mass_within(R); }

  LayeredGravity gravity() const {
    return LayeredGravity(
        {std::make_shared<EllipsoidGravity>(std::array<double, 3>{{R, R, R}}, rho_s),
         std::make_shared<EllipsoidGravity>(std::array<double, 3>{{Rc, Rc, Rc}}, rho_c - rho_s)});
  }
};

} // namespace roche::loads::testing
