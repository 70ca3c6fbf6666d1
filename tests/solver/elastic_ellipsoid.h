#pragma once
// The exact elastic ellipsoid of analytic/elastic_ellipsoid.h in the solver tests' types.
#include "analytic/elastic_ellipsoid.h"

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

namespace roche::solver::test {

class ElasticEllipsoid {
public:
  ElasticEllipsoid(const std::array<double, 3> &a, const std::array<double, 3> &rho_B, double E,
                   double nu)
      : exact_(a, rho_B, E, nu) {}
  dealii::SymmetricTensor<2, 3> stress(const dealii::Point<3> &x) const {
    const auto s = exact_.stress({x[0], x[1], x[2]});
    dealii::SymmetricTensor<2, 3> t;
    t[0][0] = s[0];
    t[1][1] = s[1];
    t[2][2] = s[2];
    t[0][1] = s[3];
    t[0][2] = s[4];
    t[1][2] = s[5];
    return t;
  }
  double residual() const { return exact_.residual(); }

private:
  analytic::ElasticEllipsoid exact_;
};

} // namespace roche::solver::test
