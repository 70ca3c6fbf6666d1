// The Material section and the factory: every invalid parameter is rejected with a one-line
// InputError naming it; valid sections build the right model and report the matching.
#include "base/errors.h"
#include "material_test_support.h"
#include "materials/drucker_prager_matching.h"
#include "materials/linear_elasticity.h"
#include "materials/make_stress_update.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <functional>

using namespace roche;
using namespace roche::materials;
using namespace roche::materials::test;

namespace {

// Asserts that `f` throws InputError with a one-line message containing `needle`.
void expect_input_error(const std::function<void()> &f, const std::string &needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one mentioning '" << needle << "'";
  } catch (const InputError &e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << "message: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message: " << what;
  }
}

// Parses a Material section given as `set` lines.
MaterialParameters parse(const std::string &lines) {
  dealii::ParameterHandler prm;
  MaterialParameters::declare_parameters(prm);
  prm.parse_input_from_string("subsection Material\n" + lines + "\nend\n");
  MaterialParameters m;
  m.parse_parameters(prm);
  return m;
}

} // namespace

TEST(MaterialParameters, InvalidValuesAreRejectedWithTheParameterName) {
  auto with = [](const std::function<void(MaterialParameters &)> &change) {
    return [change] {
      MaterialParameters m = material(1e8, 0.25, 1e3, 35);
      change(m);
      make_stress_update(m);
    };
  };
  expect_input_error(with([](auto &m) { m.youngs_modulus = 0; }), "Young's modulus (MPa)");
  expect_input_error(with([](auto &m) { m.youngs_modulus = -1; }), "Young's modulus (MPa)");
  expect_input_error(with([](auto &m) { m.youngs_modulus = NAN; }), "Young's modulus (MPa)");
  expect_input_error(with([](auto &m) { m.poisson_ratio = 0.5; }), "Poisson's ratio");
  expect_input_error(with([](auto &m) { m.poisson_ratio = -1; }), "Poisson's ratio");
  expect_input_error(with([](auto &m) { m.cohesion = -1; }), "Cohesion (kPa)");
  expect_input_error(with([](auto &m) { m.friction_angle = M_PI / 2; }), "Friction angle (deg)");
  expect_input_error(with([](auto &m) { m.friction_angle = -0.1; }), "Friction angle (deg)");
  expect_input_error(with([](auto &m) { m.dilatancy_angle = 40 * deg, m.associated = false; }),
                     "Dilatancy angle (deg)");
  expect_input_error(with([](auto &m) { m.dilatancy_angle = -deg, m.associated = false; }),
                     "Dilatancy angle (deg)");
  expect_input_error(with([](auto &m) {
                       m.matching = ConeMatching::native;
                       m.native_k = -1;
                     }),
                     "Native k (kPa)");
  expect_input_error(with([](auto &m) {
                       m.softening = true;
                       m.residual_cohesion = 2e3;
                     }),
                     "Residual cohesion (kPa)");
  expect_input_error(with([](auto &m) {
                       m.softening = true;
                       m.softening_plastic_strain = 0;
                     }),
                     "Softening plastic strain");
  expect_input_error(with([](auto &m) {
                       m.softening = true;
                       m.matching = ConeMatching::native;
                       m.native_k = 1e3;
                       m.native_s = 0.2;
                     }),
                     "Cohesion softening");
  expect_input_error(with([](auto &m) {
                       m.tension_cutoff = true;
                       m.tension_cutoff_mean_stress = INFINITY;
                     }),
                     "Tension cutoff mean stress (kPa)");
  expect_input_error(with([](auto &m) { m.model = "mohr-coulomb"; }), "Model");
  expect_input_error([] { parse_cone_matching("middle"); }, "matching 'middle'");
}

// Values that pass the ParameterHandler patterns but not the physics, read from a section.
TEST(MaterialParameters, ParsedSectionIsValidated) {
  expect_input_error([] { parse("set Poisson's ratio = 0.5"); }, "Poisson's ratio");
  expect_input_error([] { parse("set Friction angle (deg) = 90"); }, "Friction angle (deg)");
  expect_input_error([] { parse("set Young's modulus (MPa) = 0"); }, "Young's modulus (MPa)");
  expect_input_error([] { parse("set Dilatancy angle (deg) = 40"); }, "Dilatancy angle (deg)");
  expect_input_error([] { parse("set Dilatancy angle (deg) = steep"); }, "Dilatancy angle (deg)");
  expect_input_error(
      [] {
        parse("set Cohesion softening = true\nset Cohesion (kPa) = 1\n"
              "set Residual cohesion (kPa) = 2");
      },
      "Residual cohesion (kPa)");
  // A valid section: units converted to SI, psi < phi is non-associated.
  const MaterialParameters m = parse("set Cohesion (kPa) = 0.4\nset Dilatancy angle (deg) = 10\n"
                                     "set Young's modulus (MPa) = 50");
  EXPECT_DOUBLE_EQ(m.cohesion, 400);
  EXPECT_DOUBLE_EQ(m.youngs_modulus, 5e7);
  EXPECT_FALSE(m.associated);
  EXPECT_NEAR(m.dilatancy_angle, 10 * deg, 1e-15);
}

// An empty section: the paper's outer cone, associated flow, no tension cut-off, no softening;
// the law built from it is the paper's k = 6C cos phi/(sqrt3 (3 - sin phi)) (here C = 0: k = 0),
// s = 2 sin phi/(sqrt3 (3 - sin phi)) with phi = 35 deg, and reports the matching.
TEST(MaterialParameters, DefaultsAreThePapersOuterConeWithoutOptions) {
  const MaterialParameters m = parse("");
  EXPECT_EQ(m.model, "drucker-prager");
  EXPECT_EQ(m.matching, ConeMatching::outer);
  EXPECT_TRUE(m.associated);
  EXPECT_FALSE(m.tension_cutoff);
  EXPECT_FALSE(m.softening);
  const auto law = make_stress_update(m);
  const auto &p = dynamic_cast<const DruckerPrager &>(*law).parameters();
  const double phi = 35 * deg;
  EXPECT_FALSE(p.tension_cutoff);
  EXPECT_FALSE(p.softening);
  EXPECT_EQ(p.k, 0.0);
  EXPECT_NEAR(p.s, 2 * std::sin(phi) / (std::sqrt(3.0) * (3 - std::sin(phi))), 1e-15);
  EXPECT_EQ(p.b, p.s);
  EXPECT_TRUE(law->symmetric_tangent());
  EXPECT_NE(law->describe().find("DP matching outer"), std::string::npos) << law->describe();
}

// Elasticity from (K, G) in a section: the law's moduli are K and G (to rounding of the
// conversion through E = 9KG/(3K + G), nu = (3K - 2G)/(2(3K + G))); E and nu are then ignored;
// K or G <= 0 is rejected by name.
TEST(MaterialParameters, BulkAndShearModuliInput) {
  const MaterialParameters m = parse("set Elastic constants = K and G\n"
                                     "set Bulk modulus (MPa) = 200\nset Shear modulus (MPa) = 30\n"
                                     "set Young's modulus (MPa) = 1\nset Poisson's ratio = 0.1");
  EXPECT_TRUE(m.bulk_shear_input);
  const double K = 2e8, G = 3e7;
  EXPECT_NEAR(m.youngs_modulus, 9 * K * G / (3 * K + G), 1e-15 * m.youngs_modulus);
  EXPECT_NEAR(m.poisson_ratio, (3 * K - 2 * G) / (2 * (3 * K + G)), 1e-15);
  const auto law = make_stress_update(m);
  const ElasticModuli &el = dynamic_cast<const DruckerPrager &>(*law).parameters().elastic;
  EXPECT_NEAR(el.bulk, K, 1e-12 * K);
  EXPECT_NEAR(el.shear, G, 1e-12 * G);
  EXPECT_NE(law->describe().find("from K = 200 MPa, G = 30 MPa"), std::string::npos)
      << law->describe();
  // Near-incompressible but admissible: K = 1000 G gives nu = 0.4995.
  const MaterialParameters stiff =
      parse("set Elastic constants = K and G\n"
            "set Bulk modulus (MPa) = 3e4\nset Shear modulus (MPa) = 30");
  EXPECT_NEAR(stiff.poisson_ratio, (3e3 - 2) / (2 * (3e3 + 1)), 1e-15);
  EXPECT_NO_THROW(make_stress_update(stiff));
  expect_input_error([] { parse("set Elastic constants = K and G\nset Shear modulus (MPa) = 30"); },
                     "Material/Bulk modulus (MPa) must be > 0");
  expect_input_error([] { parse("set Elastic constants = K and G\nset Bulk modulus (MPa) = 30"); },
                     "Material/Shear modulus (MPa) must be > 0");
  // The default ignores K and G.
  EXPECT_FALSE(parse("set Bulk modulus (MPa) = 30").bulk_shear_input);
  EXPECT_DOUBLE_EQ(parse("set Bulk modulus (MPa) = 30").youngs_modulus, 1e8);
}

TEST(MaterialParameters, LowLevelConstantsAreValidated) {
  DruckerPrager::Parameters p;
  p.elastic = ElasticModuli::from_youngs_poisson(1e8, 0.3);
  p.k = 1e3;
  p.s = 0.2;
  p.b = 0.1;
  EXPECT_NO_THROW(DruckerPrager{p});
  auto bad = [&](const std::function<void(DruckerPrager::Parameters &)> &change,
                 const std::string &needle) {
    DruckerPrager::Parameters q = p;
    change(q);
    expect_input_error([&] { DruckerPrager law(q); }, needle);
  };
  bad([](auto &q) { q.k = -1; }, "k must be");
  bad([](auto &q) { q.s = NAN; }, "s must be");
  bad([](auto &q) { q.b = -0.1; }, "dilatancy slope b");
  bad([](auto &q) { q.elastic.shear = 0; }, "shear modulus");
  bad([](auto &q) { q.elastic.bulk = -1; }, "bulk modulus");
  bad([](auto &q) { q.softening = true, q.residual_k = 2e3, q.softening_plastic_strain = 1; },
      "Residual cohesion");
  expect_input_error([] { ElasticModuli::from_bulk_shear(1e8, -1); }, "shear modulus");
}

// The factory: model by name, the matching reported, b from psi by the same matching.
TEST(MakeStressUpdate, BuildsTheModelAndReportsTheMatching) {
  MaterialParameters m = material(1e8, 0.25, 400, 35, 10, ConeMatching::inner);
  const auto law = make_stress_update(m);
  ASSERT_NE(dynamic_cast<const DruckerPrager *>(law.get()), nullptr);
  EXPECT_FALSE(law->symmetric_tangent());
  EXPECT_NE(law->describe().find("DP matching inner"), std::string::npos) << law->describe();
  EXPECT_NE(law->describe().find("non-associated"), std::string::npos);
  const auto &p = dynamic_cast<const DruckerPrager &>(*law).parameters();
  // inner: b = 2 sin psi / (sqrt3 (3 + sin psi)).
  EXPECT_NEAR(p.b, 2 * std::sin(10 * deg) / (std::sqrt(3.0) * (3 + std::sin(10 * deg))), 1e-15);
  EXPECT_NEAR(p.k, m.cone().k, 1e-12);
  // native: b = s * s_outer(psi) / s_outer(phi).
  m.matching = ConeMatching::native;
  m.native_k = 1e3;
  m.native_s = 0.3;
  const auto native = make_stress_update(m);
  const double ratio = match_cone(ConeMatching::outer, 0, 10 * deg).s /
                       match_cone(ConeMatching::outer, 0, 35 * deg).s;
  EXPECT_NEAR(dynamic_cast<const DruckerPrager &>(*native).parameters().b, 0.3 * ratio, 1e-15);

  m.model = "elastic";
  const auto elastic = make_stress_update(m);
  ASSERT_NE(dynamic_cast<const LinearElasticity *>(elastic.get()), nullptr);
  EXPECT_TRUE(elastic->symmetric_tangent());
  EXPECT_NE(elastic->describe().find("linear elastic"), std::string::npos);
}
