// Exact polyhedral gravity (loads/polyhedron_gravity.h) against closed forms and an independent
// quadrature: ellipsoid convergence, far field, div g, continuity, a cube, layered sums.
#include "analytic/ellipsoid_potential.h"
#include "base/constants.h"
#include "base/errors.h"
#include "loads/ellipsoid_gravity.h"
#include "loads/layered_gravity.h"
#include "loads/polyhedron_gravity.h"
#include "mesh/mass_properties.h"
#include "tests/loads/concentric_spheres.h"
#include "tests/loads/test_surfaces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace roche;
using loads::Vec3;
namespace lt = roche::loads::testing;

namespace {
const std::array<double, 3> phobos{{12.95e3, 11.30e3, 9.16e3}}; // DEEVE, Ernst et al. (2023)
const double rho = 1861;
const double G = constants::G;

Vec3 ellipsoid_g(const Vec3 &x) {
  const auto f = analytic::homogeneous_ellipsoid_field(phobos, rho, {{x[0], x[1], x[2]}});
  return {f.acceleration[0], f.acceleration[1], f.acceleration[2]};
}
} // namespace

TEST(PolyhedronGravity, ConvergesToEllipsoidInsideAndOutside) {
  // Inscribed icosphere triangulations of 320 ... 81 920 facets: the error falls as h^2
  // (x4 per refinement, i.e. as N^-1 in the facet count N) inside and outside.
  const std::vector<Vec3> points = {{3e3, 2e3, -1e3},
                                    {-8e3, 4e3, 3e3}, // inside
                                    {20e3, 5e3, 3e3},
                                    {0, -16e3, 14e3}}; // outside
  std::vector<std::vector<double>> errors(points.size());
  for (unsigned n = 2; n <= 6; ++n) {
    const loads::PolyhedronGravity poly(lt::ellipsoid_surface(phobos, n), rho);
    const auto g = poly.acceleration(points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3 ref = ellipsoid_g(points[i]);
      errors[i].push_back((g[i] - ref).norm() / ref.norm());
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::cout << "point " << i << ": relative errors";
    for (double e : errors[i])
      std::cout << " " << e;
    std::cout << "; rates (log4 of ratios):";
    for (std::size_t k = 1; k < errors[i].size(); ++k) {
      const double rate = std::log(errors[i][k - 1] / errors[i][k]) / std::log(4.0);
      std::cout << " " << rate;
      EXPECT_GT(rate, 0.85) << "point " << i; // first order in 1/N = second order in h
      EXPECT_LT(rate, 1.15) << "point " << i;
    }
    std::cout << "\n";
    // 81 920 facets: ~2e-7 inside, ~1.5e-4 outside (the inscribed polyhedron misses 1.4e-4 of
    // the volume).
    EXPECT_LT(errors[i].back(), i < 2 ? 2e-6 : 2e-4) << "point " << i;
  }
}

TEST(PolyhedronGravity, FarFieldIsPointMass) {
  // Icosahedral symmetry cancels every multipole below degree 6, the cube's below degree 4: at
  // 100 radii both are point masses to < 1e-6 (about 1e-12 and 1e-8).
  const std::vector<mesh::TriangleSurface> bodies = {lt::ellipsoid_surface({{10e3, 10e3, 10e3}}, 3),
                                                     lt::cube_surface(5e3)};
  for (const auto &s : bodies) {
    const loads::PolyhedronGravity poly(s, rho);
    const double R = 10e3;
    const std::vector<Vec3> points = {100 * R * Vec3(1, 0, 0), 100 * R * Vec3(0.48, -0.6, 0.64),
                                      100 * R * Vec3(-0.36, 0.0, -0.8).normalized()};
    std::vector<Vec3> g;
    std::vector<double> phi;
    poly.evaluate(points, &g, &phi);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double r = points[i].norm();
      const Vec3 ref = -G * poly.mass() * points[i] / (r * r * r);
      EXPECT_LT((g[i] - ref).norm() / ref.norm(), 1e-6) << s.source << " point " << i;
      EXPECT_NEAR(phi[i], -G * poly.mass() / r, 1e-6 * G * poly.mass() / r) << s.source;
    }
  }
}

TEST(PolyhedronGravity, FarFieldOfAnIrregularBodyIsMacCullagh) {
  // No symmetry: an off-centre, elongated potato. About its centre of mass c (volume integrals of
  // mesh/mass_properties.h, independent of the gravity code) the far potential is MacCullagh's
  //   Phi = -GM/r - G (tr I - 3 u.I.u) / (2 r^3),
  // remainder O((a/r)^4) ~ 1e-8 at 100 radii; the point mass alone is off by the quadrupole,
  // O((a/r)^2) ~ 1e-5.
  const auto s = lt::potato_surface(8e3, 4);
  const loads::PolyhedronGravity poly(s, rho);
  const auto mp = mesh::compute_mass_properties(s);
  EXPECT_NEAR(mp.volume, poly.volume(), 1e-12 * mp.volume);
  ASSERT_GT(mp.centre_of_mass.norm(), 100.0); // genuinely off the origin
  const double M = poly.mass(), a = 8e3 * 1.3 * 1.25;
  const Eigen::Matrix3d I = rho * mp.inertia;
  for (const Vec3 &u :
       {Vec3(1, 0, 0), Vec3(0.48, -0.6, 0.64), Vec3(-0.36, 0.0, -0.8).normalized()}) {
    const double r = 100 * a;
    const Vec3 x = mp.centre_of_mass + r * u;
    std::vector<Vec3> g;
    std::vector<double> phi;
    poly.evaluate({x}, &g, &phi);
    const double point = -G * M / r;
    const double maccullagh = point - G * (I.trace() - 3 * u.dot(I * u)) / (2 * r * r * r);
    std::cout << "irregular body at 100 radii: |Phi - MacCullagh| / |Phi| = "
              << std::fabs(phi[0] - maccullagh) / std::fabs(phi[0])
              << ", |Phi - point mass| / |Phi| = " << std::fabs(phi[0] - point) / std::fabs(phi[0])
              << "\n";
    EXPECT_NEAR(phi[0], maccullagh, 1e-7 * std::fabs(point));
    const Vec3 g_point = -G * M * u / (r * r);
    EXPECT_LT((g[0] - g_point).norm(), 1e-4 * g_point.norm());
  }
}

TEST(PolyhedronGravity, DivergenceIsMinusFourPiGRhoInside) {
  // Central differences (h = 1 m on a body of ~10 km): truncation ~ (h/L)^2 ~ 1e-8.
  const loads::PolyhedronGravity poly(lt::potato_surface(8e3, 3), rho);
  const double h = 1.0;
  const double expected = -4 * constants::pi * G * rho;
  for (const Vec3 &x : {Vec3(1e3, 2e3, -1e3), Vec3(-4e3, 0.5e3, 2e3), Vec3(0, 0, 0)}) {
    std::vector<Vec3> pts;
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      pts.push_back(x + e);
      pts.push_back(x - e);
    }
    const auto g = poly.acceleration(pts);
    const double div = ((g[0] - g[1])[0] + (g[2] - g[3])[1] + (g[4] - g[5])[2]) / (2 * h);
    EXPECT_NEAR(div, expected, 1e-6 * std::fabs(expected)) << x.transpose();
  }
  // Outside, div g = 0.
  const Vec3 x(25e3, 3e3, -2e3);
  std::vector<Vec3> pts;
  for (int i = 0; i < 3; ++i) {
    Vec3 e = Vec3::Zero();
    e[i] = h;
    pts.push_back(x + e);
    pts.push_back(x - e);
  }
  const auto g = poly.acceleration(pts);
  const double div = ((g[0] - g[1])[0] + (g[2] - g[3])[1] + (g[4] - g[5])[2]) / (2 * h);
  EXPECT_NEAR(div, 0.0, 1e-6 * std::fabs(expected));
}

TEST(PolyhedronGravity, FiniteAndContinuousOnFacesEdgesAndVertices) {
  const auto s = lt::potato_surface(8e3, 2);
  const loads::PolyhedronGravity poly(s, rho);
  std::vector<Vec3> on;
  for (std::size_t t = 0; t < s.n_triangles(); t += 37) {
    const auto &f = s.triangles[t];
    on.push_back(s.centroid(t));                                   // on a face
    on.push_back(0.5 * (s.vertices[f[0]] + s.vertices[f[1]]));     // on an edge
    on.push_back(0.7 * s.vertices[f[1]] + 0.3 * s.vertices[f[2]]); // on an edge, off centre
    on.push_back(s.vertices[f[2]]);                                // on a vertex
  }
  std::vector<Vec3> g;
  std::vector<double> phi;
  poly.evaluate(on, &g, &phi);
  for (double eps : {1e-6, 1e-9}) {
    std::vector<Vec3> inside, outside;
    for (const Vec3 &p : on) {
      inside.push_back(p * (1 - eps));
      outside.push_back(p * (1 + eps));
    }
    std::vector<Vec3> gi, go;
    std::vector<double> pi, po;
    poly.evaluate(inside, &gi, &pi);
    poly.evaluate(outside, &go, &po);
    for (std::size_t k = 0; k < on.size(); ++k) {
      ASSERT_TRUE(std::isfinite(g[k].norm()) && std::isfinite(phi[k])) << "point " << k;
      // |g| ~ 5e-3 m/s^2; jumps shrink like eps |ln eps| near edges, like eps elsewhere.
      const double scale = g[k].norm();
      EXPECT_LT((gi[k] - g[k]).norm(), 30 * eps * std::fabs(std::log(eps)) * scale + 1e-12 * scale)
          << "point " << k << " eps " << eps;
      EXPECT_LT((go[k] - g[k]).norm(), 30 * eps * std::fabs(std::log(eps)) * scale + 1e-12 * scale)
          << "point " << k << " eps " << eps;
      // Phi is Lipschitz with constant |g|: |dPhi| <= |g| |dx| = |g| eps |p|.
      EXPECT_NEAR(pi[k], phi[k], 1.01 * scale * eps * on[k].norm());
      EXPECT_NEAR(po[k], phi[k], 1.01 * scale * eps * on[k].norm());
    }
  }
}

TEST(PolyhedronGravity, AccelerationIsGradientOfPotential) {
  const loads::PolyhedronGravity poly(lt::potato_surface(8e3, 3), rho);
  for (const Vec3 &x : {Vec3(1e3, 2e3, -1e3), Vec3(18e3, -9e3, 5e3)}) {
    const double h = 0.5;
    std::vector<Vec3> pts = {x};
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      pts.push_back(x + e);
      pts.push_back(x - e);
    }
    std::vector<Vec3> g;
    std::vector<double> phi;
    poly.evaluate(pts, &g, &phi);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(-(phi[1 + 2 * i] - phi[2 + 2 * i]) / (2 * h), g[0][i], 1e-7 * g[0].norm());
  }
}

namespace {
/// Independent evaluation for a cube [-h, h]^3 by the divergence theorem:
///   g(x) = -G rho oint n / |x' - x| dA,   Phi(x) = -(G rho / 2) oint (x' - x).n / |x' - x| dA,
/// each face split into P x P panels with Q x Q Gauss-Legendre points (smooth integrands for x
/// off the surface).
void cube_by_surface_quadrature(double h, const Vec3 &x, Vec3 &g, double &phi) {
  const int P = 24, Q = 10;
  std::vector<double> nodes, weights;
  lt::gauss_legendre(Q, nodes, weights);
  g.setZero();
  phi = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      Vec3 n = Vec3::Zero();
      n[axis] = side;
      const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
      const double panel = 2 * h / P;
      for (int pu = 0; pu < P; ++pu)
        for (int pv = 0; pv < P; ++pv)
          for (int i = 0; i < Q; ++i)
            for (int j = 0; j < Q; ++j) {
              Vec3 y;
              y[axis] = side * h;
              y[u_axis] = -h + panel * (pu + 0.5 * (nodes[i] + 1));
              y[v_axis] = -h + panel * (pv + 0.5 * (nodes[j] + 1));
              const double w = weights[i] * weights[j] * panel * panel / 4;
              const Vec3 r = y - x;
              const double rn = r.norm();
              g -= G * rho * w * n / rn;
              phi -= 0.5 * G * rho * w * r.dot(n) / rn;
            }
    }
}
} // namespace

TEST(PolyhedronGravity, CubeMatchesIndependentSurfaceQuadrature) {
  const double h = 5e3;
  const loads::PolyhedronGravity poly(lt::cube_surface(h), rho);
  EXPECT_NEAR(poly.volume(), 8 * h * h * h, 1e-6);
  const std::vector<Vec3> points = {{0, 0, 0},         {2e3, -1e3, 3e3},  {3.9e3, 3.9e3, -3.9e3},
                                    {7e3, 1e3, 0.5e3}, {12e3, -9e3, 6e3}, {6e3, 6e3, 6e3}};
  std::vector<Vec3> g;
  std::vector<double> phi;
  poly.evaluate(points, &g, &phi);
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec3 g_ref;
    double phi_ref;
    cube_by_surface_quadrature(h, points[i], g_ref, phi_ref);
    const double scale = G * rho * h; // ~ |g| of the cube
    EXPECT_LT((g[i] - g_ref).norm(), 1e-9 * scale) << "point " << i;
    EXPECT_NEAR(phi[i], phi_ref, 1e-9 * scale * h) << "point " << i;
  }
}

TEST(PolyhedronGravity, ExteriorAndSurfaceMatchEllipsoidClosedForm) {
  // At the surface of the 81 920-facet triangulation and outside it the closed form and the
  // polyhedron agree to the triangulation error (~1e-4 relative).
  const auto s = lt::ellipsoid_surface(phobos, 6);
  const loads::PolyhedronGravity poly(s, rho);
  const loads::EllipsoidGravity ell(phobos, rho);
  std::vector<Vec3> pts;
  for (std::size_t t = 0; t < s.n_triangles(); t += 4099)
    for (double scale : {1.0, 1.5, 3.0})
      pts.push_back(scale * s.centroid(t));
  const auto gp = poly.acceleration(pts);
  const auto ge = ell.acceleration(pts);
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_LT((gp[i] - ge[i]).norm(), 2e-4 * ge[i].norm()) << pts[i].transpose();
}

TEST(PolyhedronGravity, RejectsOpenSurfaces) {
  auto s = lt::cube_surface(1e3);
  s.triangles.pop_back();
  EXPECT_THROW(loads::PolyhedronGravity(s, rho), InputError);
}

TEST(LayeredGravity, ConcentricSpheresFollowTheShellTheorem) {
  // Core R_c at rho_c inside a shell R at rho_s: outer sphere at rho_s + core at the contrast.
  const double R = 10e3, Rc = 5e3, rho_s = 1500, rho_c = 3000;
  const lt::ConcentricSpheres spheres{R, Rc, rho_s, rho_c};
  const loads::LayeredGravity body = spheres.gravity();
  const double M = spheres.mass();
  EXPECT_NEAR(body.mass(), M, 1e-12 * M);
  for (double r : {2e3, 7e3, 15e3}) {
    const Vec3 x = r * Vec3(0.6, 0, 0.8);
    const Vec3 ref = -G * spheres.mass_within(r) * x / (r * r * r);
    EXPECT_LT((body.acceleration({x})[0] - ref).norm(), 1e-12 * ref.norm()) << r;
  }
  // The same body from polyhedral layers: triangulation error only (~1e-3 at 5 120 facets).
  const auto poly =
      loads::make_layered_polyhedron({{lt::ellipsoid_surface({{R, R, R}}, 4), rho_s},
                                      {lt::ellipsoid_surface({{Rc, Rc, Rc}}, 4), rho_c}});
  EXPECT_EQ(poly->components().size(), 2u);
  EXPECT_NEAR(poly->mass(), M, 3e-3 * M);
  for (double r : {2e3, 7e3, 15e3}) {
    const Vec3 x = r * Vec3(0.6, 0, 0.8);
    const Vec3 exact = body.acceleration({x})[0];
    EXPECT_LT((poly->acceleration({x})[0] - exact).norm(), 3e-3 * exact.norm()) << r;
  }
  // A core that pokes out of the body is rejected.
  EXPECT_THROW(
      loads::make_layered_polyhedron({{lt::ellipsoid_surface({{R, R, R}}, 2), rho_s},
                                      {lt::ellipsoid_surface({{1.2 * R, Rc, Rc}}, 2), rho_c}}),
      InputError);
}
