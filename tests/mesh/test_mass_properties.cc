// Exact polyhedral mass properties against closed forms; the body frame; analytic shapes;
// Phobos' volume and DEEVE against the published values.
#include "base/errors.h"
#include "mesh/analytic_shapes.h"
#include "mesh/body_shape.h"
#include "mesh/mass_properties.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace roche::mesh;

namespace {

TriangleSurface box(const Vec3 &size) {
  TriangleSurface s;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        s.vertices.push_back(Vec3(i * size[0], j * size[1], k * size[2]));
  // vertex (i, j, k) has index i + 2 j + 4 k; outward quads split in two.
  const unsigned q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto &f : q) {
    s.triangles.push_back({f[0], f[1], f[2]});
    s.triangles.push_back({f[0], f[2], f[3]});
  }
  return s;
}

Eigen::Matrix3d some_rotation() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-1.9, Vec3(-2, 0.5, 1).normalized()))
      .toRotationMatrix();
}

void expect_matrix_near(const Eigen::Matrix3d &a, const Eigen::Matrix3d &b, double tolerance) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a(i, j), b(i, j), tolerance) << "(" << i << ", " << j << ")";
}

} // namespace

TEST(MassProperties, UnitCube) {
  const MassProperties m = compute_mass_properties(box(Vec3(1, 1, 1)));
  EXPECT_NEAR(m.volume, 1.0, 1e-12);
  EXPECT_NEAR((m.centre_of_mass - Vec3(0.5, 0.5, 0.5)).norm(), 0.0, 1e-12);
  // Cube of side 1, unit density: I = (1 + 1) / 12 about each axis through the centre.
  expect_matrix_near(m.inertia, Eigen::Matrix3d::Identity() / 6.0, 1e-12);
}

TEST(MassProperties, Tetrahedron) {
  TriangleSurface s;
  s.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const MassProperties m = compute_mass_properties(s);
  EXPECT_NEAR(m.volume, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR((m.centre_of_mass - Vec3(0.25, 0.25, 0.25)).norm(), 0.0, 1e-12);
  // int x^2 = 1/60, int xy = 1/120 over the tetrahedron; shifted to the centre of mass:
  // S_xx = 1/60 - V/16 = 1/160, S_xy = 1/120 - V/16 = -1/480; I = tr(S) 1 - S.
  Eigen::Matrix3d expected;
  expected << 1.0 / 80, 1.0 / 480, 1.0 / 480, 1.0 / 480, 1.0 / 80, 1.0 / 480, 1.0 / 480, 1.0 / 480,
      1.0 / 80;
  expect_matrix_near(m.inertia, expected, 1e-12);
}

TEST(MassProperties, OffsetRotatedBox) {
  const Vec3 size(2, 3, 5), offset(10, -7, 3.5);
  const Eigen::Matrix3d r = some_rotation();
  TriangleSurface s = box(size);
  for (auto &p : s.vertices)
    p = r * p + offset;
  const MassProperties m = compute_mass_properties(s);
  const double v = 30;
  EXPECT_NEAR(m.volume, v, 1e-12 * v);
  EXPECT_NEAR((m.centre_of_mass - (offset + r * size / 2)).norm(), 0.0, 1e-12 * offset.norm());
  const Eigen::Matrix3d local =
      Vec3(v / 12 * (9 + 25), v / 12 * (4 + 25), v / 12 * (4 + 9)).asDiagonal();
  expect_matrix_near(m.inertia, r * local * r.transpose(), 1e-12 * local.maxCoeff());
  // Principal axes: least moment along the long side (box z -> r column 2), greatest along the
  // short side (box x -> r column 0); right-handed.
  EXPECT_NEAR(std::abs(m.principal_axes.col(0).dot(r.col(2))), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(m.principal_axes.col(2).dot(r.col(0))), 1.0, 1e-12);
  EXPECT_NEAR(m.principal_axes.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(m.principal_moments[0], v / 12 * 13, 1e-12 * v);
}

TEST(MassProperties, EllipsoidClosedFormAndDeeve) {
  const std::array<double, 3> axes{5, 3, 2};
  const MassProperties m = ellipsoid_mass_properties(axes);
  EXPECT_NEAR(m.volume, 4.0 / 3.0 * M_PI * 30, 1e-12);
  EXPECT_NEAR(m.principal_moments[0], m.volume * (9 + 4) / 5, 1e-12);
  // The DEEVE of exact ellipsoid moments is the ellipsoid.
  const auto deeve = deeve_from_moments(m.volume, m.principal_moments);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(deeve[i], axes[i], 1e-12);
  // The triangulated ellipsoid converges to the closed form (inscribed: slightly smaller).
  const MassProperties t = compute_mass_properties(ellipsoid_surface(axes, 5));
  EXPECT_LT(t.volume, m.volume);
  EXPECT_NEAR(t.volume / m.volume, 1.0, 1e-3);
}

TEST(BodyFrame, RandomlyRotatedEllipsoidRecoversItsAxes) {
  const std::array<double, 3> axes{5e3, 3e3, 2e3};
  const TriangleSurface reference = ellipsoid_surface(axes, 4);
  // Five rotations drawn uniformly (unit quaternions from a fixed seed) and random offsets.
  std::mt19937 random(20261213);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-3e4, 3e4);
  for (int trial = 0; trial < 5; ++trial) {
    SCOPED_TRACE(trial);
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(normal(random), normal(random), normal(random), normal(random))
            .normalized();
    const Eigen::Matrix3d r = q.toRotationMatrix();
    const Vec3 offset(uniform(random), uniform(random), uniform(random));
    TriangleSurface s = reference;
    for (auto &p : s.vertices)
      p = r * p + offset;
    const BodyShape shape = body_shape_from_surface(s);
    // p_body = R (p - t) must undo the rotation up to the sign of each axis: the recovered x
    // axis is the ellipsoid's a axis, z its c axis, to 1e-9 (the triangulation is symmetric).
    const Eigen::Matrix3d undo = shape.rotation * r;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(std::abs(undo(i, i)), 1.0, 1e-9) << i;
    EXPECT_NEAR(shape.rotation.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((shape.translation - offset).norm(), 0.0, 1e-6);
    // In the body frame: centre of mass at the origin, diagonal inertia, x least, z greatest.
    EXPECT_LT(shape.mass_properties.centre_of_mass.norm(), 1e-6);
    const Eigen::Matrix3d &inertia = shape.mass_properties.inertia;
    EXPECT_LT(std::abs(inertia(0, 1)) + std::abs(inertia(0, 2)) + std::abs(inertia(1, 2)),
              1e-9 * inertia.trace());
    EXPECT_LT(inertia(0, 0), inertia(1, 1));
    EXPECT_LT(inertia(1, 1), inertia(2, 2));
    // DEEVE of the 5120-facet triangulation: within 0.5 % of the semiaxes.
    const auto deeve = shape.deeve();
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(deeve[i] / axes[i], 1.0, 5e-3);
  }
}

TEST(BodyFrame, ExplicitAxesAndAsGiven) {
  // The 2 x 3 x 5 box, rotated and offset; the case names its long side (box z) as body x and
  // its short side (box x) as body z, with lengths other than 1 and a 1e-5 rad tilt of z.
  const Vec3 size(2, 3, 5), offset(10, -7, 3.5);
  const Eigen::Matrix3d r = some_rotation();
  TriangleSurface s = box(size);
  for (auto &p : s.vertices)
    p = r * p + offset;
  const Vec3 x = 3.0 * r.col(2), z = 0.5 * (r.col(0) + 1e-5 * r.col(2));
  const Eigen::Matrix3d axes = explicit_body_axes({x[0], x[1], x[2]}, {z[0], z[1], z[2]});
  const BodyShape shape = body_shape_from_surface(s, axes);
  EXPECT_NEAR((shape.rotation.row(0).transpose() - r.col(2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((shape.rotation.row(2).transpose() - r.col(0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((shape.rotation.row(1).transpose() - r.col(0).cross(r.col(2))).norm(), 0.0, 1e-12);
  EXPECT_NEAR(shape.rotation.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((shape.translation - (offset + r * size / 2)).norm(), 0.0, 1e-12 * offset.norm());
  // In the body frame the box is axis-aligned, 5 along x, 3 along y, 2 along z: diagonal inertia
  // V/12 (3^2 + 2^2), V/12 (5^2 + 2^2), V/12 (5^2 + 3^2) to 1e-12.
  const double v = 30;
  const Eigen::Matrix3d expected = Vec3(v / 12 * 13, v / 12 * 29, v / 12 * 34).asDiagonal();
  expect_matrix_near(shape.mass_properties.inertia, expected, 1e-12 * 34 * v / 12);
  EXPECT_LT(shape.mass_properties.centre_of_mass.norm(), 1e-12 * offset.norm());

  // 'as given': only the translation.
  const BodyShape kept = body_shape_from_surface(s, false);
  EXPECT_EQ(kept.rotation, Eigen::Matrix3d::Identity());
  EXPECT_NEAR((kept.translation - (offset + r * size / 2)).norm(), 0.0, 1e-12 * offset.norm());
  // (In the box's own axes x, y, z: V/12 (3^2 + 5^2), V/12 (2^2 + 5^2), V/12 (2^2 + 3^2).)
  const Eigen::Matrix3d local = Vec3(v / 12 * 34, v / 12 * 29, v / 12 * 13).asDiagonal();
  expect_matrix_near(kept.mass_properties.inertia, r * local * r.transpose(), 1e-12 * 34 * v);

  // Impossible axes: one line naming the parameter.
  try {
    explicit_body_axes({1, 0, 0}, {1, 0.01, 0});
    FAIL() << "parallel axes must be rejected";
  } catch (const roche::InputError &e) {
    EXPECT_NE(std::string(e.what()).find("Body/Body z axis = 1, 0.01, 0 is not perpendicular"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(explicit_body_axes({0, 0, 0}, {0, 0, 1}), roche::InputError);
  EXPECT_THROW(explicit_body_axes({1, 0, 0}, {0, 0, NAN}), roche::InputError);
}

TEST(AnalyticShapes, EllipsoidAndSphere) {
  ShapeParameters p;
  p.kind = ShapeParameters::Kind::ellipsoid;
  p.analytic_surface_subdivisions = 3;
  const BodyShape e = load_body_shape(p);
  ASSERT_TRUE(e.ellipsoid_semiaxes.has_value());
  EXPECT_NEAR(e.volume(), 4.0 / 3.0 * M_PI * 12.95e3 * 11.30e3 * 9.16e3, 1e-3);
  EXPECT_EQ(e.surface.n_triangles(), 20u * 64u);
  EXPECT_EQ(e.deeve()[0], 12.95e3);
  for (const auto &v : e.surface.vertices)
    EXPECT_NEAR(std::pow(v[0] / 12.95e3, 2) + std::pow(v[1] / 11.30e3, 2) +
                    std::pow(v[2] / 9.16e3, 2),
                1.0, 1e-12);
  // Outward: positive polyhedral volume.
  EXPECT_GT(compute_mass_properties(e.surface).volume, 0);
  p.kind = ShapeParameters::Kind::sphere;
  p.radius = 2e3;
  const BodyShape s = load_body_shape(p);
  EXPECT_NEAR(s.volume(), 4.0 / 3.0 * M_PI * 8e9, 1e-3);
}

TEST(AnalyticShapes, ClosestPointOnEllipsoid) {
  const std::array<double, 3> axes{3, 2, 1};
  for (const Vec3 &p : {Vec3(4, 1, 0.5), Vec3(0.1, 0.2, 0.3), Vec3(-1, 2.5, -2)}) {
    const Vec3 q = closest_point_on_ellipsoid(axes, p);
    EXPECT_NEAR(std::pow(q[0] / 3, 2) + std::pow(q[1] / 2, 2) + q[2] * q[2], 1.0, 1e-12);
    // p - q is along the normal at q.
    const Vec3 n(q[0] / 9, q[1] / 4, q[2]);
    EXPECT_NEAR((p - q).cross(n).norm(), 0.0, 1e-10 * (1 + (p - q).norm()));
  }
}

TEST(Phobos, VolumeDeeveAndBodyFrame) {
  ShapeParameters p; // defaults: the stellarium Phobos model, km
  const BodyShape shape = load_body_shape(p);
  // docs/theory.md#data-and-constants: volume ~5750 km^3; DEEVE (12.95, 11.30, 9.16) km (Ernst et
  // al. 2023).
  EXPECT_NEAR(shape.volume() / 5750e9, 1.0, 0.01);
  const auto deeve = shape.deeve();
  const double published[3] = {12.95e3, 11.30e3, 9.16e3};
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(deeve[i] / published[i], 1.0, 0.02) << i;
  EXPECT_EQ(shape.euler_characteristic, 2);
  EXPECT_LT(shape.mass_properties.centre_of_mass.norm(), 1e-6);
  EXPECT_NEAR(shape.rotation.determinant(), 1.0, 1e-12);
  // The stellarium model's long axis is its y axis (x range 23.4 km, y 26.0 km, z 19.4 km):
  // body x = model +y (least moment, within 2.5 deg), body z = model +z (spin axis).
  EXPECT_GT(shape.rotation(0, 1), 0.998);
  EXPECT_GT(shape.rotation(2, 2), 0.998);
  EXPECT_LT(shape.rotation(1, 0), -0.998);
  std::cout << "Phobos: volume " << shape.volume() / 1e9 << " km^3, DEEVE " << deeve[0] / 1e3
            << ", " << deeve[1] / 1e3 << ", " << deeve[2] / 1e3 << " km\n";
}

TEST(Deimos, LoadsWithPlausibleVolume) {
  ShapeParameters p;
  p.file = "/usr/share/stellarium/models/m2deimos.obj.gz";
  const BodyShape shape = load_body_shape(p);
  // Thomas (1993): 999.78 km^3, best-fit ellipsoid 15.6 x 12.0 x 10.2 km (semiaxes 7.8, 6.0,
  // 5.1 km). The stellarium model: 1014.4 km^3 (+1.5 %), DEEVE 7.75, 5.97, 5.23 km.
  EXPECT_NEAR(shape.volume() / 999.78e9, 1.0, 0.02);
  const double thomas[3] = {7.8e3, 6.0e3, 5.1e3};
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(shape.deeve()[i] / thomas[i], 1.0, 0.03) << i;
  EXPECT_EQ(shape.euler_characteristic, 2);
  std::cout << "Deimos: volume " << shape.volume() / 1e9 << " km^3, DEEVE "
            << shape.deeve()[0] / 1e3 << ", " << shape.deeve()[1] / 1e3 << ", "
            << shape.deeve()[2] / 1e3 << " km\n";
}
