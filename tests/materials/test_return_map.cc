// Properties of the Drucker-Prager return map over many states: consistency after every return,
// flow direction, isotropy, path independence of elastic steps, robustness at the hard limits.
#include "material_test_support.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>

using namespace roche::materials;
using namespace roche::materials::test;

namespace {

struct Config {
  double C, phi_deg, psi_deg, nu;
};

std::vector<Config> configs() {
  std::vector<Config> out;
  for (double C : {0.0, 1e4})
    for (double phi : {0.0, 10.0, 35.0, 60.0})
      for (double psi_share : {1.0, 0.5, 0.0})
        for (double nu : {0.0, 0.25, 0.49})
          out.push_back({C, phi, psi_share == 1.0 ? -1.0 : psi_share * phi, nu});
  return out;
}

// log-uniform magnitude in [1e-9, 1e-1] (strain), random sign when asked.
double magnitude(std::mt19937_64 &rng, bool signed_value) {
  std::uniform_real_distribution<double> u(-9, -1), coin(0, 1);
  const double m = std::pow(10.0, u(rng));
  return signed_value && coin(rng) < 0.5 ? -m : m;
}

} // namespace

// 1e6 random trial states over 72 materials (C = 0 and 10 kPa; phi 0-60 deg; psi = phi, phi/2,
// 0; nu 0-0.49): strains with deviatoric and volumetric parts spread over eight decades, pure
// hydrostatic states, states within 1e-6 of the apex, and random old plastic strain. After every
// return |f| <= 1e-10 (k + |I1|); elastic states have f <= that tolerance; no NaN anywhere.
// Coverage is asserted per group (C = 0 / C > 0 x associated / non-associated): each group
// visits elastic, cone and apex, has near-apex samples ending on both the cone and the apex, and
// trial states far outside (f_trial > 100 (k + |I1|) of the returned stress).
TEST(ReturnMap, YieldConditionHoldsAfterEveryReturnForOneMillionTrialStates) {
  const std::vector<Config> cs = configs();
  const int per_config = 1000000 / static_cast<int>(cs.size()) + 1;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> n01;
  std::map<ReturnRegion, long> count;
  // Per group (C > 0, associated): region counts, near-apex samples by region, far-outside trials.
  std::map<std::pair<bool, bool>, std::map<ReturnRegion, long>> group, near_apex;
  std::map<std::pair<bool, bool>, long> far_outside;
  double worst = 0;
  long total = 0;
  for (const Config &c : cs) {
    const std::pair<bool, bool> key{c.C > 0, c.psi_deg < 0};
    const MaterialParameters m = material(1e8, c.nu, c.C, c.phi_deg, c.psi_deg);
    const DruckerPrager law(DruckerPrager::Parameters::from(m));
    const ConeConstants cone = m.cone();
    const ElasticModuli &el = law.parameters().elastic;
    StressUpdateResult r;
    for (int i = 0; i < per_config; ++i, ++total) {
      MaterialPointState old;
      for (unsigned int j = 0; j < 6; ++j)
        old.plastic_strain.access_raw_entry(j) = 1e-3 * n01(rng);
      Strain eps;
      const double kind = u01(rng);
      const bool near = kind < 0.1 && cone.s > 0;
      if (near) {
        // Within 1e-6 of the apex (relative to max(apex, 1 kPa)), small deviator.
        const double apex = cone.k / (3 * cone.s), size = 1e-6 * std::max(apex, 1e3);
        const Stress t = stress_pq(apex + size * (2 * u01(rng) - 1), size * u01(rng), rng);
        eps = strain_for_trial(el, t, old.plastic_strain);
      } else if (kind < 0.2) {
        eps = old.plastic_strain + (magnitude(rng, true) / 3) * dealii::unit_symmetric_tensor<3>();
      } else {
        Strain dev;
        for (unsigned int j = 0; j < 6; ++j)
          dev.access_raw_entry(j) = n01(rng);
        dev = deviator(dev);
        dev *= magnitude(rng, false) / dev.norm();
        eps = old.plastic_strain + dev +
              (magnitude(rng, true) / 3) * dealii::unit_symmetric_tensor<3>();
      }
      law.update(eps, old, r);
      const double i1 = first_invariant(r.stress);
      const double f = drucker_prager_yield(r.stress, cone.k, cone.s);
      const double scale = cone.k + std::abs(i1);
      ASSERT_TRUE(std::isfinite(f) && std::isfinite(r.utilisation) &&
                  std::isfinite(r.state.accumulated_plastic_strain));
      ++count[r.region];
      ++group[key][r.region];
      if (near)
        ++near_apex[key][r.region];
      if (r.yield_value > 100 * scale)
        ++far_outside[key];
      if (r.region == ReturnRegion::elastic) {
        ASSERT_LE(f, 1e-10 * scale);
      } else {
        ASSERT_LE(std::abs(f), 1e-10 * scale)
            << "C " << c.C << " phi " << c.phi_deg << " region " << to_string(r.region);
        worst = std::max(worst, std::abs(f) / scale);
        ASSERT_GE(r.state.accumulated_plastic_strain, 0);
        ASSERT_DOUBLE_EQ(r.utilisation, 1.0);
      }
    }
  }
  EXPECT_GE(total, 1000000);
  for (bool cohesive : {false, true})
    for (bool associated : {false, true}) {
      const std::pair<bool, bool> key{cohesive, associated};
      const std::string name = std::string(cohesive ? "C > 0" : "C = 0") +
                               (associated ? ", associated" : ", non-associated");
      for (ReturnRegion region : {ReturnRegion::elastic, ReturnRegion::cone, ReturnRegion::apex})
        EXPECT_GT(group[key][region], 10000) << name << ": " << to_string(region);
      EXPECT_GT(near_apex[key][ReturnRegion::cone], 1000) << name;
      EXPECT_GT(near_apex[key][ReturnRegion::apex], 1000) << name;
      EXPECT_GT(far_outside[key], 1000) << name;
      std::cout << "[random] " << name << ": elastic " << group[key][ReturnRegion::elastic]
                << ", cone " << group[key][ReturnRegion::cone] << ", apex "
                << group[key][ReturnRegion::apex] << "; near apex: cone "
                << near_apex[key][ReturnRegion::cone] << ", apex "
                << near_apex[key][ReturnRegion::apex] << ", elastic "
                << near_apex[key][ReturnRegion::elastic] << "; far outside " << far_outside[key]
                << "\n";
    }
  EXPECT_GT(count[ReturnRegion::elastic], 10000);
  EXPECT_GT(count[ReturnRegion::cone], 10000);
  EXPECT_GT(count[ReturnRegion::apex], 10000);
  std::cout << "[random] " << total << " states: elastic " << count[ReturnRegion::elastic]
            << ", cone " << count[ReturnRegion::cone] << ", apex " << count[ReturnRegion::apex]
            << "; worst |f|/(k+|I1|) after return " << worst << "\n";
}

// The same with the tension cut-off (T below the apex): the returned stress
// satisfies f <= tol and I1/3 <= T + tol, and lies on the active surface.
TEST(ReturnMap, TensionCutoffStatesAreAdmissible) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  std::map<ReturnRegion, long> count;
  for (double C : {0.0, 1e4})
    for (double T_share : {-0.5, 0.0, 0.5}) {
      MaterialParameters m = material(1e8, 0.3, C, 35, 10);
      const double apex = m.cone().k / (3 * m.cone().s);
      m.tension_cutoff = true;
      // C = 0: the apex is the origin, so the cut-off must be compressive to lie below it.
      m.tension_cutoff_mean_stress = C > 0 ? T_share * apex : (T_share - 1) * 1e3;
      const DruckerPrager law(DruckerPrager::Parameters::from(m));
      const double T = m.tension_cutoff_mean_stress;
      for (int i = 0; i < 20000; ++i) {
        const double p = (2 * u01(rng) - 1) * 5e4, q = u01(rng) * 5e4;
        const Strain eps = strain_for_trial(law.parameters().elastic, stress_pq(p, q, rng));
        const StressUpdateResult r = law.update(eps, {});
        const double i1 = first_invariant(r.stress);
        const double tol = 1e-10 * (m.cone().k + std::abs(i1) + std::abs(T));
        const double f = drucker_prager_yield(r.stress, m.cone().k, m.cone().s);
        ASSERT_LE(f, tol);
        ASSERT_LE(i1 / 3 - T, tol);
        if (r.region == ReturnRegion::tension_cutoff) {
          ASSERT_NEAR(i1 / 3, T, tol);
        }
        if (r.region == ReturnRegion::cone) {
          ASSERT_NEAR(f, 0, tol);
        }
        ++count[r.region];
      }
    }
  EXPECT_GT(count[ReturnRegion::tension_cutoff], 1000);
  EXPECT_GT(count[ReturnRegion::cone], 1000);
  EXPECT_EQ(count[ReturnRegion::apex], 0); // the cut-off lies below every apex here
}

// Flow direction on the cone: Delta eps_p = dl (n/sqrt2 + b I) with n the unit deviator, so
// tr(Delta eps_p) / |dev Delta eps_p| = 3 b / (1/sqrt2) = 3 sqrt2 b, and dev Delta eps_p is
// parallel to the trial deviator. With the outer matching b = 2 sin psi / (sqrt3 (3 - sin psi)),
// in steady triaxial compression (stress fixed) the plastic dilatancy ratio is
// eps_v / (-eps_axial) = 3 b / (1/sqrt3 - b) = 2 sin psi / (1 - sin psi), the Mohr-Coulomb value.
TEST(ReturnMap, PlasticFlowDirectionFollowsDilatancyAngle) {
  std::mt19937_64 rng(3);
  for (double psi : {0.0, 10.0, 20.0, 35.0}) {
    const MaterialParameters m = material(1e8, 0.3, 1e4, 35, psi);
    const DruckerPrager law(DruckerPrager::Parameters::from(m));
    const double b = law.parameters().b;
    EXPECT_NEAR(b, 2 * std::sin(psi * deg) / (std::sqrt(3.0) * (3 - std::sin(psi * deg))), 1e-15);
    for (int i = 0; i < 100; ++i) {
      const Stress trial =
          stress_pq(-2e4, 3e4 + 1e5 * std::uniform_real_distribution<>(0, 1)(rng), rng);
      const StressUpdateResult r =
          law.update(strain_for_trial(law.parameters().elastic, trial), {});
      ASSERT_EQ(r.region, ReturnRegion::cone);
      const Strain dep = r.state.plastic_strain;
      const double ratio = trace(dep) / deviator(dep).norm();
      EXPECT_NEAR(ratio, 3 * std::sqrt(2.0) * b, 1e-12);
      // Deviatoric flow parallel to the trial deviator.
      const Stress s = deviator(trial);
      EXPECT_NEAR((deviator(dep) * s) / (deviator(dep).norm() * s.norm()), 1.0, 1e-12);
    }
    // Steady triaxial compression: plastic strain increments between two late steps.
    const MaterialPointDriver d1 = triaxial(law, 1e4, -0.01, 50);
    const MaterialPointDriver d2 = triaxial(law, 1e4, -0.02, 100);
    const Strain dep = d2.state().plastic_strain - d1.state().plastic_strain;
    const double ratio = trace(dep) / (-dep[2][2]);
    EXPECT_NEAR(ratio, 2 * std::sin(psi * deg) / (1 - std::sin(psi * deg)), 1e-9) << psi;
  }
}

// Isotropy: rotating the strain and the old plastic strain by Q rotates the stress by Q (and
// keeps region, yield value, plastic strain magnitude), to 1e-12 of the stress scale.
TEST(ReturnMap, IsotropicUnderRotation) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  for (double psi : {-1.0, 0.0}) {
    const DruckerPrager law = dp(1e8, 0.3, 1e3, 35, psi);
    for (int i = 0; i < 2000; ++i) {
      Strain eps, ep;
      for (unsigned int j = 0; j < 6; ++j) {
        eps.access_raw_entry(j) = 1e-3 * n01(rng);
        ep.access_raw_entry(j) = 1e-4 * n01(rng);
      }
      const auto Q = random_rotation(rng);
      MaterialPointState s0, s1;
      s0.plastic_strain = ep;
      s1.plastic_strain = rotate(ep, Q);
      const StressUpdateResult a = law.update(eps, s0), b = law.update(rotate(eps, Q), s1);
      const Stress expected = rotate(a.stress, Q);
      ASSERT_LE((b.stress - expected).norm(), 1e-12 * (a.stress.norm() + 1e3));
      ASSERT_EQ(a.region, b.region);
      ASSERT_NEAR(a.yield_value, b.yield_value, 1e-12 * (a.stress.norm() + 1e3));
      ASSERT_LE((b.state.plastic_strain - rotate(a.state.plastic_strain, Q)).norm(), 1e-15);
    }
  }
}

// Elastic steps are path independent: reaching a strain inside the cone through 20 random
// elastic intermediate steps gives the stress of the direct step (to rounding, 1e-13) and leaves
// the state unchanged.
TEST(ReturnMap, ElasticStepsArePathIndependent) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  const DruckerPrager law = dp(1e8, 0.3, 1e4, 35, 5);
  const ElasticModuli &el = law.parameters().elastic;
  MaterialPointState start;
  start.plastic_strain[0][1] = 2e-4;
  start.accumulated_plastic_strain = 3e-4;
  for (int i = 0; i < 200; ++i) {
    // Inside the cone: p compressive, q below half the strength at p.
    auto inside = [&] {
      const double p = -1e4 - 1e5 * u01(rng);
      const double q = 0.5 * u01(rng) * (law.parameters().k - 3 * law.parameters().s * p);
      return strain_for_trial(el, stress_pq(p, q, rng), start.plastic_strain);
    };
    const Strain target = inside();
    MaterialPointState state = start;
    for (int j = 0; j < 20; ++j) {
      const StressUpdateResult r = law.update(inside(), state);
      ASSERT_EQ(r.region, ReturnRegion::elastic);
      state = r.state;
    }
    const StressUpdateResult via = law.update(target, state), direct = law.update(target, start);
    ASSERT_LE((via.stress - direct.stress).norm(), 1e-13 * direct.stress.norm());
    ASSERT_EQ(via.state.plastic_strain, start.plastic_strain);
    ASSERT_EQ(via.state.accumulated_plastic_strain, start.accumulated_plastic_strain);
  }
}

// Robustness: C = 0, phi = 60, nu = 0.49, psi = 0, trial states 1e6 times the stiffness scale
// outside: finite results on the right surface; the apex for C = 0 is zero stress.
TEST(ReturnMap, RobustAtHardLimits) {
  for (double psi : {-1.0, 0.0}) {
    const MaterialParameters m = material(1e8, 0.49, 0, 60, psi);
    const DruckerPrager law(DruckerPrager::Parameters::from(m));
    const auto I = dealii::unit_symmetric_tensor<3>();
    // Far beyond the apex, and pure tension: zero stress exactly.
    for (double ev : {1e-12, 1e-3, 1.0, 1e3}) {
      const StressUpdateResult r = law.update(ev * I, {});
      EXPECT_EQ(r.region, ReturnRegion::apex);
      EXPECT_EQ(r.stress.norm(), 0.0);
      EXPECT_EQ(r.utilisation, 1.0);
    }
    // Zero strain on a cohesionless material: at the apex, utilisation 1, elastic.
    const StressUpdateResult z = law.update(Strain(), {});
    EXPECT_EQ(z.region, ReturnRegion::elastic);
    EXPECT_EQ(z.utilisation, 1.0);
    // Huge shear under compression: on the cone.
    Strain e = -1e-3 * I;
    e[0][1] = 10;
    const StressUpdateResult r = law.update(e, {});
    EXPECT_EQ(r.region, ReturnRegion::cone);
    EXPECT_NEAR(drucker_prager_yield(r.stress, 0, m.cone().s), 0,
                1e-12 * std::abs(first_invariant(r.stress)));
    for (unsigned int i = 0; i < 36; ++i)
      EXPECT_TRUE(std::isfinite(r.tangent.access_raw_entry(i)));
  }
}
