// Chandrasekhar shape integrals: sphere, sum rule, and an independent quadrature.
#include "analytic/shape_integrals.h"

#include <boost/math/quadrature/exp_sinh.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using roche::analytic::shape_integrals;

TEST(ShapeIntegrals, SphereIsTwoThirds) {
  // For a = b = c every integral is Int_0^inf du / (u+1)^{5/2} = 2/3.
  for (double r : {1.0, 11e3, 3.7e6}) {
    const auto A = shape_integrals(r, r, r);
    for (double Ai : A)
      EXPECT_NEAR(Ai, 2.0 / 3.0, 1e-14);
  }
}

TEST(ShapeIntegrals, SumIsTwoForRandomShapes) {
  // A_x + A_y + A_z = 2 (Chandrasekhar 1969, Ch. 3): div g = -4 pi G rho inside.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ratio(0.05, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = 1.0, b = ratio(rng), c = b * ratio(rng);
    const auto A = shape_integrals(a, b, c);
    EXPECT_NEAR(A[0] + A[1] + A[2], 2.0, 1e-13);
    EXPECT_LE(A[0], A[1] + 1e-15); // the longest axis has the smallest integral
    EXPECT_LE(A[1], A[2] + 1e-15);
  }
}

TEST(ShapeIntegrals, MatchIndependentQuadrature) {
  // The paper's integrals (Sect. 2.2) evaluated directly, independently of Carlson's R_D, with
  // exp-sinh quadrature on [0, inf) in long double (64-bit mantissa) at a requested relative
  // tolerance of 1e-17. Shapes from a sphere to a 100:1 needle and a 100:1 disc. The issue asks
  // for 1e-12 relative; Carlson's R_D gives ~1e-16 (worst 1.8e-16 against 40-digit mpmath).
  boost::math::quadrature::exp_sinh<long double> integrator;
  const double shapes[][3] = {{12.95, 11.30, 9.16}, {3.0, 1.0, 1.0}, {2.0, 1.9, 0.4},
                              {1, 0.5, 0.25},       {10, 1, 0.1},    {100, 1, 0.5},
                              {1, 1, 0.01},         {1, 0.02, 0.01}, {1, 0.999999, 0.999998}};
  for (const auto &s : shapes) {
    const long double alpha = static_cast<long double>(s[2]) / s[0];
    const long double beta = static_cast<long double>(s[1]) / s[0];
    auto term = [&](int which) {
      long double error = 0;
      const long double value = integrator.integrate(
          [&](long double u) {
            const long double p[3] = {u + 1.0L, u + beta * beta, u + alpha * alpha};
            return 1.0L / (std::sqrt(p[0] * p[1] * p[2]) * p[which]);
          },
          1e-17L, &error);
      EXPECT_LT(error, 1e-15L * value); // the reference itself is good to far below 1e-12
      return static_cast<double>(alpha * beta * value);
    };
    const auto A = shape_integrals(s[0], s[1], s[2]);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(A[i], term(i), 1e-12 * A[i]) << "shape " << s[0] << "," << s[1] << "," << s[2];
  }
}

TEST(ShapeIntegrals, MatchFortyDigitReferenceValues) {
  // Reference values computed once with mpmath 1.3 (40 significant digits, mp.quad split at
  // u = alpha^2, beta^2, 1, 10) of the paper's integrals, printed to 20 digits. Independent of
  // Boost: another library, another algorithm, another precision. Asserted to 1e-14 relative.
  struct Reference {
    double a, b, c;
    double A[3];
  };
  const Reference references[] = {
      {1.0, 1.0, 1.0, {0.66666666666666666667, 0.66666666666666666667, 0.66666666666666666667}},
      {12.95, 11.3, 9.16, {0.54100490152750856207, 0.64050236061680810289, 0.81849273785568333504}},
      {3.0, 1.0, 1.0, {0.21741893010517288505, 0.89129053494741355748, 0.89129053494741355748}},
      {1.0, 1.0, 0.01, {0.015510293087130802425, 0.015510293087130802425, 1.9689794138257383951}},
      {10.0, 1.0, 0.1, {0.0052232131913575888384, 0.17960779027898936291, 1.8151689965296530482}},
      {100.0, 1.0, 0.5, {0.00045864356665302213018, 0.66644567227444050002, 1.3330956841589064779}},
      {1.0, 0.02, 0.01, {0.0015577350494646433217, 0.66592105295785923907, 1.3325212119926761176}},
      {2.0, 1.9, 0.4, {0.24560219794872185561, 0.26379737470100167103, 1.4906004273502764734}},
      {1.0,
       0.999999,
       0.999998,
       {0.66666586666611428526, 0.66666666666617142758, 0.66666746666771428716}}};
  for (const auto &r : references) {
    const auto A = shape_integrals(r.a, r.b, r.c);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(A[i], r.A[i], 1e-14 * r.A[i]) << "shape " << r.a << "," << r.b << "," << r.c;
  }
}

TEST(ShapeIntegrals, OblateSpheroidClosedForm) {
  // Oblate spheroid a = b > c, e^2 = 1 - c^2/a^2: A_x = A_y = sqrt(1-e^2) arcsin(e)/e^3 -
  // (1-e^2)/e^2 (Chandrasekhar 1969, Ch. 3, sum-to-2 normalisation); A_z = 2 - 2 A_x.
  for (double c : {0.9, 0.5, 0.1, 0.01}) {
    const double e = std::sqrt(1 - c * c);
    const double Ax = std::sqrt(1 - e * e) * std::asin(e) / (e * e * e) - (1 - e * e) / (e * e);
    const auto A = shape_integrals(1.0, 1.0, c);
    EXPECT_NEAR(A[0], Ax, 1e-13 * Ax) << "c/a = " << c;
    EXPECT_NEAR(A[1], Ax, 1e-13 * Ax) << "c/a = " << c;
    EXPECT_NEAR(A[2], 2 - 2 * Ax, 1e-13) << "c/a = " << c;
  }
}

TEST(ShapeIntegrals, ProlateSpheroidClosedForm) {
  // Prolate spheroid a > b = c, eccentricity e: A_x = (1-e^2)/e^3 (ln((1+e)/(1-e)) - 2e)
  // (Chandrasekhar 1969, Eq. 3.36, in the sum-to-2 normalisation).
  const double a = 2.0, b = 1.0;
  const double e = std::sqrt(1 - b * b / (a * a));
  const double Ax = (1 - e * e) / (e * e * e) * (std::log((1 + e) / (1 - e)) - 2 * e);
  const auto A = shape_integrals(a, b, b);
  EXPECT_NEAR(A[0], Ax, 1e-13);
  EXPECT_NEAR(A[1], (2 - Ax) / 2, 1e-13);
}

TEST(ShapeIntegrals, RejectsNonPositiveSemiaxes) {
  EXPECT_THROW(shape_integrals(1, 0, 1), std::exception);
  EXPECT_THROW(shape_integrals(-1, 1, 1), std::exception);
}
