// Material-point paths against closed-form limit states (docs/verification.md#targets): triaxial
// compression and extension for every matching, the plane-strain matching, hydrostatic tension to
// the apex, the tension cut-off and cohesion softening. Derivations in docs/materials.md.
#include "material_test_support.h"

#include <gtest/gtest.h>

#include <iostream>

using namespace roche::materials;
using namespace roche::materials::test;

namespace {

constexpr double E = 1e8, nu = 0.25;

// Triaxial compression at confining stress p0 (lateral -p0, axial -p0 - D, tension positive):
// I1 = -3 p0 - D, sqrt(J2) = D / sqrt3, so f = 0 gives D = (k + 3 s p0) / (1/sqrt3 - s).
double dp_compression(ConeConstants c, double p0) {
  return (c.k + 3 * c.s * p0) / (1 / std::sqrt(3.0) - c.s);
}
// Triaxial extension (lateral -p0, axial -p0 + D): I1 = -3 p0 + D, sqrt(J2) = D / sqrt3,
// D = (k + 3 s p0) / (1/sqrt3 + s).
double dp_extension(ConeConstants c, double p0) {
  return (c.k + 3 * c.s * p0) / (1 / std::sqrt(3.0) + c.s);
}
// Mohr-Coulomb, compression positive sigma_1 >= sigma_3:
// sigma_1 = sigma_3 N + 2 C sqrt(N), N = (1 + sin phi)/(1 - sin phi).
// Compression (sigma_3 = p0): D = 2 (C cos phi + p0 sin phi) / (1 - sin phi).
// Extension (sigma_1 = p0, sigma_3 = p0 - D): D = 2 (C cos phi + p0 sin phi) / (1 + sin phi).
double mc_compression(double C, double phi, double p0) {
  return 2 * (C * std::cos(phi) + p0 * std::sin(phi)) / (1 - std::sin(phi));
}
double mc_extension(double C, double phi, double p0) {
  return 2 * (C * std::cos(phi) + p0 * std::sin(phi)) / (1 + std::sin(phi));
}

// Deviator |sigma_axial - sigma_lateral| of the limit state reached by the path.
double limit_deviator(const StressUpdate &law, double p0, double D_expected, bool compression) {
  const double yield_strain = D_expected / E + 1e-9;
  const MaterialPointDriver d = triaxial(law, p0, (compression ? -4 : 4) * yield_strain, 24);
  EXPECT_EQ(d.result().region, ReturnRegion::cone);
  return std::abs(d.result().stress[2][2] - d.result().stress[0][0]);
}

} // namespace

// For each matching, phi, C, p0, associated and psi = 0: the triaxial limit deviator equals the
// DP closed form to 1e-10 (relative; + 1e-6 Pa, the driver's stress tolerance); for `outer` it is
// the Mohr-Coulomb compression strength, for `inner` the Mohr-Coulomb extension strength.
TEST(TriaxialPaths, LimitDeviatorMatchesClosedFormForEveryMatching) {
  double worst = 0;
  int n = 0;
  for (ConeMatching matching :
       {ConeMatching::outer, ConeMatching::inner, ConeMatching::plane_strain, ConeMatching::native})
    for (double phi_deg : {20.0, 35.0, 60.0})
      for (double C : {0.0, 400.0, 4e4})
        for (double p0 : {1e3, 1e4, 1e5})
          for (bool associated : {true, false}) {
            MaterialParameters m = material(E, nu, C, phi_deg, associated ? -1 : 0, matching);
            if (matching == ConeMatching::native) {
              m.native_k = 2 * C + 1e3;
              m.native_s = 0.25;
            }
            const DruckerPrager law(DruckerPrager::Parameters::from(m));
            const ConeConstants c = m.cone();
            const double phi = phi_deg * deg;
            const double Dc = dp_compression(c, p0), De = dp_extension(c, p0);
            const double gc = limit_deviator(law, p0, Dc, true);
            const double ge = limit_deviator(law, p0, De, false);
            EXPECT_NEAR(gc, Dc, 1e-10 * Dc + 1e-6);
            EXPECT_NEAR(ge, De, 1e-10 * De + 1e-6);
            worst = std::max({worst, std::abs(gc - Dc) / Dc, std::abs(ge - De) / De});
            if (matching == ConeMatching::outer) {
              EXPECT_NEAR(gc, mc_compression(C, phi, p0), 1e-10 * gc);
              // The outer cone overstates the extension strength (docs/theory.md#dp-matching).
              EXPECT_GT(ge, mc_extension(C, phi, p0) * (1 + 1e-3));
            }
            if (matching == ConeMatching::inner) {
              EXPECT_NEAR(ge, mc_extension(C, phi, p0), 1e-10 * ge);
              EXPECT_LT(gc, mc_compression(C, phi, p0) * (1 - 1e-3));
            }
            ++n;
          }
  std::cout << "[triaxial] " << n << " materials, worst relative deviator error " << worst << "\n";
}

// Plane strain (eps_zz fixed), associated flow, in-plane biaxial compression: at the limit
// state eps_p_zz rate = 0 gives s_zz = -2 s sqrt(J2), hence sqrt(J2) = t / sqrt(1 - 3 s^2) with
// t = (sigma_yy - sigma_xx)/2 and f = 0 becomes t sqrt(1 - 3 s^2) + 3 s sigma_m = k. The
// plane-strain matching makes this the Mohr-Coulomb limit t = C cos phi - sigma_m sin phi
// (sigma_m = (sigma_xx + sigma_yy)/2). The limit state is approached as the path proceeds; after
// 1000 yield strains in 200 implicit steps it is met to 1e-9.
TEST(PlaneStrainMatching, InPlaneLimitIsMohrCoulomb) {
  for (double phi_deg : {20.0, 35.0, 50.0})
    for (double C : {0.0, 1e4}) {
      const DruckerPrager law = dp(E, nu, C, phi_deg, -1, ConeMatching::plane_strain);
      const double p0 = 1e4, phi = phi_deg * deg;
      MaterialPointDriver d(law);
      d.step(MixedControl::all_stress(isotropic(-p0)));
      const Strain e0 = d.strain();
      const double yield_strain = mc_compression(C, phi, p0) / E;
      for (int i = 1; i <= 200; ++i) {
        MixedControl c = MixedControl::all_strain(e0);
        c.control[1] = Control::stress;
        c.value[1] = -p0;
        c.value[0] = e0[0][0] - 1000 * yield_strain * i / 200;
        d.step(c);
      }
      const Stress &s = d.result().stress;
      const double t = (s[1][1] - s[0][0]) / 2, sm = (s[0][0] + s[1][1]) / 2;
      const double t_mc = C * std::cos(phi) - sm * std::sin(phi);
      EXPECT_NEAR(t, t_mc, 1e-9 * t_mc) << "phi " << phi_deg << " C " << C;
    }
}

// Hydrostatic tension from -p0: the stress returns to the apex, mean stress k/(3s), sqrt(J2) = 0
// (C = 0: the apex is the origin). Associated and non-associated, phi up to 60, nu up to 0.49.
TEST(HydrostaticTension, ReturnsToApexMeanStress) {
  for (double C : {0.0, 400.0, 4e4})
    for (double phi_deg : {10.0, 35.0, 60.0})
      for (double psi_deg : {-1.0, 0.0})
        for (double poisson : {0.25, 0.49}) {
          const MaterialParameters m = material(E, poisson, C, phi_deg, psi_deg);
          const DruckerPrager law(DruckerPrager::Parameters::from(m));
          const double apex = m.cone().k / (3 * m.cone().s);
          MaterialPointDriver d(law);
          d.step(MixedControl::all_stress(isotropic(-1e4)));
          const Strain e0 = d.strain();
          for (int i = 1; i <= 10; ++i)
            d.step(MixedControl::all_strain(e0 + (1e-3 * i) * dealii::unit_symmetric_tensor<3>()));
          EXPECT_EQ(d.result().region, ReturnRegion::apex);
          EXPECT_NEAR(first_invariant(d.result().stress) / 3, apex, 1e-12 * apex + 1e-9);
          EXPECT_NEAR(sqrt_j2(d.result().stress), 0, 1e-9);
          EXPECT_DOUBLE_EQ(d.result().utilisation, 1.0);
        }
}

// Tension cut-off at T below the apex: hydrostatic tension ends at mean stress T (cut-off
// region); above the apex the cut-off is never reached.
TEST(TensionCutoff, LimitsMeanStress) {
  for (double C : {0.0, 4e4}) {
    MaterialParameters m = material(E, nu, C, 35);
    const double apex = m.cone().k / (3 * m.cone().s);
    for (double T : {-2e3, 0.5 * apex, apex + 1e3}) {
      m.tension_cutoff = true;
      m.tension_cutoff_mean_stress = T;
      const DruckerPrager law(DruckerPrager::Parameters::from(m));
      // Start strain-controlled: the unloaded state violates a compressive cut-off (T < 0).
      MaterialPointDriver d(law);
      const Strain e0 = strain_for_trial(law.parameters().elastic, isotropic(-1e4));
      ASSERT_EQ(d.step(MixedControl::all_strain(e0)).region, ReturnRegion::elastic);
      d.step(MixedControl::all_strain(e0 + 1e-2 * dealii::unit_symmetric_tensor<3>()));
      const double mean = first_invariant(d.result().stress) / 3;
      if (T < apex) {
        EXPECT_EQ(d.result().region, ReturnRegion::tension_cutoff);
        EXPECT_NEAR(mean, T, 1e-12 * std::abs(T) + 1e-9);
      } else {
        EXPECT_EQ(d.result().region, ReturnRegion::apex);
        EXPECT_NEAR(mean, apex, 1e-12 * apex + 1e-9);
      }
    }
  }
}

// Cohesion softening, C 10 kPa -> 2 kPa at accumulated plastic strain 0.01: along triaxial
// compression each plastic step ends on the cone of k(accumulated plastic strain) with the
// triaxial closed-form deviator for that k, falling from the peak to the residual value.
TEST(CohesionSoftening, TriaxialGoesFromPeakToResidualStrength) {
  for (double psi_deg : {-1.0, 10.0}) {
    MaterialParameters m = material(E, nu, 1e4, 35, psi_deg);
    m.softening = true;
    m.residual_cohesion = 2e3;
    m.softening_plastic_strain = 0.01;
    const DruckerPrager law(DruckerPrager::Parameters::from(m));
    const double p0 = 1e4;
    const double k_per_C = m.k_per_cohesion();
    const ConeConstants peak = m.cone(), residual{k_per_C * 2e3, peak.s};
    MaterialPointDriver d(law);
    d.step(MixedControl::all_stress(isotropic(-p0)));
    const double eps0 = d.strain()[2][2];
    double max_deviator = 0, worst_f = 0, worst_D = 0;
    for (int i = 1; i <= 400; ++i) {
      MixedControl c;
      c.control[0] = c.control[1] = Control::stress;
      c.value[0] = c.value[1] = -p0;
      c.value[2] = eps0 - 0.03 * i / 400;
      const StressUpdateResult &r = d.step(c);
      const double D = r.stress[0][0] - r.stress[2][2];
      max_deviator = std::max(max_deviator, D);
      if (r.region != ReturnRegion::elastic) {
        const double k = law.k_at(r.state.accumulated_plastic_strain);
        const double f = drucker_prager_yield(r.stress, k, peak.s);
        worst_f = std::max(worst_f, std::abs(f) / (k + std::abs(first_invariant(r.stress))));
        const double D_k = dp_compression({k, peak.s}, p0);
        worst_D = std::max(worst_D, std::abs(D - D_k) / D_k);
      }
    }
    EXPECT_LT(worst_f, 1e-10);
    EXPECT_LT(worst_D, 1e-9);
    // The peak is passed inside one step (7.5e-5 strain): within 1 % below the peak closed form.
    EXPECT_LE(max_deviator, dp_compression(peak, p0) * (1 + 1e-10));
    EXPECT_GE(max_deviator, dp_compression(peak, p0) * (1 - 1e-2));
    EXPECT_GT(d.state().accumulated_plastic_strain, 0.01);
    const double final_D = d.result().stress[0][0] - d.result().stress[2][2];
    EXPECT_NEAR(final_D, dp_compression(residual, p0), 1e-10 * final_D + 1e-6);
    EXPECT_DOUBLE_EQ(law.k_at(0.005), 0.5 * (peak.k + residual.k));
    std::cout << "[softening] psi " << psi_deg << ": worst |f|/(k+|I1|) " << worst_f
              << ", worst deviator error " << worst_D << "\n";
  }
}
