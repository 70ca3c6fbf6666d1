#include "loads/point_mass_tide.h"

#include "base/errors.h"

#include <cmath>
#include <sstream>

namespace roche::loads {

Vec3 exact_tide(const Vec3 &x, double d, double GM1) {
  const Vec3 D(d, 0, 0);
  // The difference of the two attractions; at |x| << d the cancellation costs ~|D|/|x| ulp, far
  // below the accuracy the loads need (|x|/d >= 1e-4 here).
  return point_mass_tide(x, D, GM1, D / (d * d * d));
}

Vec3 quadrupole_tide(const Vec3 &x, double d, double GM1) {
  const double k = GM1 / (d * d * d);
  return k * Vec3(2.0 * x[0], -x[1], -x[2]);
}

double synchronous_rate_squared(double d, double GM1, double GM2) {
  return (GM1 + GM2) / (d * d * d);
}

PointMassTide::PointMassTide(double GM1, double GM2, TideModel tide, RotationModel rotation)
    : GM1_(GM1)
    , GM2_(GM2)
    , tide_(tide)
    , rotation_(rotation) {
  if (!(GM1 > 0) || !std::isfinite(GM1))
    throw InputError("primary GM must be positive");
  if (!(GM2 >= 0) || !std::isfinite(GM2))
    throw InputError("satellite GM must be non-negative");
}

Vec3 PointMassTide::tide(const Vec3 &x, double d) const {
  return tide_ == TideModel::exact ? exact_tide(x, d, GM1_) : quadrupole_tide(x, d, GM1_);
}

Vec3 PointMassTide::rotation(const Vec3 &x, double d) const {
  if (rotation_ == RotationModel::none)
    return Vec3::Zero();
  return synchronous_rate_squared(d, GM1_, GM2_) * Vec3(x[0], x[1], 0.0);
}

Vec3 PointMassTide::acceleration(const Vec3 &x, double d) const {
  if (!(d > 0))
    throw InputError("orbital distance must be positive");
  return tide(x, d) + rotation(x, d);
}

std::vector<Vec3> PointMassTide::acceleration(const std::vector<Vec3> &points, double d) const {
  if (!(d > 0))
    throw InputError("orbital distance must be positive");
  std::vector<Vec3> result(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(static) if (n > 20000)
  for (long i = 0; i < n; ++i)
    result[i] = tide(points[i], d) + rotation(points[i], d);
  return result;
}

std::string PointMassTide::describe() const {
  std::ostringstream s;
  s << (tide_ == TideModel::exact ? "exact point-mass tide" : "quadrupole tide (GM1/d^3)(2x,-y,-z)")
    << (rotation_ == RotationModel::synchronous ? " + synchronous rotation w^2 = G(M1+M2)/d^3"
                                                : ", no rotation");
  return s.str();
}

} // namespace roche::loads
