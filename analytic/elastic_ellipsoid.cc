#include "analytic/elastic_ellipsoid.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace roche::analytic {

namespace {
double alpha(const std::array<double, 12> &c, unsigned i) {
  return c[i];
}
double beta(const std::array<double, 12> &c, unsigned i, unsigned j) {
  return c[3 + 3 * i + j];
}
/// Coefficient of x_j^2 in the normal strain eps_ii: beta_ij, or 3 beta_ii on the diagonal.
double gamma(const std::array<double, 12> &c, unsigned i, unsigned j) {
  return (i == j ? 3.0 : 1.0) * beta(c, i, j);
}
} // namespace

ElasticEllipsoid::ElasticEllipsoid(const std::array<double, 3> &a,
                                   const std::array<double, 3> &rho_B, double E, double nu)
    : a_(a)
    , rho_B_(rho_B)
    , lambda_(E * nu / ((1 + nu) * (1 - 2 * nu)))
    , mu_(E / (2 * (1 + nu))) {
  // The conditions are affine in c: columns from unit vectors, right-hand side from c = 0.
  const std::array<double, 12> zero{};
  const auto f0 = conditions(zero);
  Eigen::Matrix<double, 12, 12> A;
  Eigen::Matrix<double, 12, 1> rhs;
  for (unsigned k = 0; k < 12; ++k) {
    std::array<double, 12> e{};
    e[k] = 1;
    const auto fk = conditions(e);
    for (unsigned r = 0; r < 12; ++r)
      A(r, k) = fk[r] - f0[r];
    rhs(k) = -f0[k];
  }
  const Eigen::Matrix<double, 12, 1> solution = A.fullPivLu().solve(rhs);
  for (unsigned k = 0; k < 12; ++k)
    c_[k] = solution(k);
  double scale = 0;
  for (const double b : rho_B_)
    scale = std::max(scale, std::abs(b));
  for (const double r : conditions(c_))
    residual_ = std::max(residual_, std::abs(r) / scale);
}

std::array<double, 12> ElasticEllipsoid::conditions(const std::array<double, 12> &c) const {
  std::array<double, 12> f{};
  for (unsigned i = 0; i < 3; ++i) {
    // Equilibrium, the coefficient of x_i in d_j sigma_ij + f_i.
    double shear = 0, dilatation = 0;
    for (unsigned k = 0; k < 3; ++k) {
      dilatation += gamma(c, k, i);
      if (k != i)
        shear += beta(c, i, k) + beta(c, k, i);
    }
    f[i] = 2 * lambda_ * dilatation + 4 * mu_ * gamma(c, i, i) + 2 * mu_ * shear + rho_B_[i];
    // Traction: t_i = x_i (c0 + sum_k c_k x_k^2) with n ~ x_k / a_k^2; it vanishes on
    // sum x_k^2 / a_k^2 = 1 for all points iff c_k = -c0 / a_k^2.
    double sum_alpha = 0;
    for (unsigned k = 0; k < 3; ++k)
      sum_alpha += alpha(c, k);
    const double c0 = (lambda_ * sum_alpha + 2 * mu_ * alpha(c, i)) / (a_[i] * a_[i]);
    for (unsigned k = 0; k < 3; ++k) {
      double theta_k = 0;
      for (unsigned m = 0; m < 3; ++m)
        theta_k += gamma(c, m, k);
      double ck = (lambda_ * theta_k + 2 * mu_ * gamma(c, i, k)) / (a_[i] * a_[i]);
      if (k != i)
        ck += 2 * mu_ * (beta(c, i, k) + beta(c, k, i)) / (a_[k] * a_[k]);
      // Times a_k^2: the units of the equilibrium rows (body force per unit length).
      f[3 + 3 * i + k] = (ck + c0 / (a_[k] * a_[k])) * a_[k] * a_[k];
    }
  }
  return f;
}

ElasticEllipsoid::Stress ElasticEllipsoid::stress(const std::array<double, 3> &x) const {
  std::array<double, 3> eps{};
  double theta = 0;
  for (unsigned i = 0; i < 3; ++i) {
    eps[i] = alpha(c_, i);
    for (unsigned j = 0; j < 3; ++j)
      eps[i] += gamma(c_, i, j) * x[j] * x[j];
    theta += eps[i];
  }
  Stress s{};
  for (unsigned i = 0; i < 3; ++i)
    s[i] = lambda_ * theta + 2 * mu_ * eps[i];
  const auto shear = [&](unsigned i, unsigned j) {
    return 2 * mu_ * (beta(c_, i, j) + beta(c_, j, i)) * x[i] * x[j];
  };
  s[3] = shear(0, 1);
  s[4] = shear(0, 2);
  s[5] = shear(1, 2);
  return s;
}

} // namespace roche::analytic
