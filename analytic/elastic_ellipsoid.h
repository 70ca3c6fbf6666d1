#pragma once
// The exact elastic state of a homogeneous, traction-free ellipsoid under a body force linear in
// position and aligned with its axes, f = rho (B_1 x_1, B_2 x_2, B_3 x_3) per unit volume (its own
// self-gravity, the quadrupole tide and synchronous rotation are of this form). The displacement
// u_i = x_i (alpha_i + sum_j beta_ij x_j^2) is cubic and the stress quadratic; the twelve
// coefficients follow from equilibrium (3 equations) and from the traction vanishing on the
// whole surface (9), a 12 x 12 linear system (Eigen's LU). Small strain, isotropic, no prestress.
// The FE solver's verification uses it (tests/solver) and so does the elastic first-yield
// distance of analytic/elastic_first_yield.h.
#include <array>

namespace roche::analytic {

class ElasticEllipsoid {
public:
  /// Stress components xx, yy, zz, xy, xz, yz [Pa], tension positive.
  using Stress = std::array<double, 6>;

  /// Semi-axes a [m]; rho B: body force per unit volume and unit length [N m^-4] along each
  /// axis; E [Pa], nu [-].
  ElasticEllipsoid(const std::array<double, 3> &a, const std::array<double, 3> &rho_B, double E,
                   double nu);
  /// The stress at body-frame point x [m] (inside the ellipsoid).
  Stress stress(const std::array<double, 3> &x) const;
  /// Largest |residual| of the twelve conditions relative to the body-force scale (a check of
  /// the solve).
  double residual() const { return residual_; }

private:
  /// Equilibrium and traction conditions for coefficients c = (alpha_i, beta_ij).
  std::array<double, 12> conditions(const std::array<double, 12> &c) const;
  std::array<double, 3> a_, rho_B_;
  double lambda_, mu_;
  std::array<double, 12> c_{};
  double residual_ = 0;
};

} // namespace roche::analytic
