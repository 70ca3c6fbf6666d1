// A case parsed once (app/case_setup.*) from a shipped case file with --set overrides, and the
// finite-element settings resolved from it (app/finite_element_model.*): without an accuracy
// target they are the case's sections as given; with one, run and solve get the same choice.
#include "app/case_setup.h"
#include "app/finite_element_model.h"
#include "base/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace roche::app {
namespace {

const std::filesystem::path ellipsoid_case =
    std::filesystem::path(ROCHE_SOURCE_DIR) / "cases/phobos-ellipsoid/phobos-ellipsoid.prm";

TEST(CaseSetup, ParsesEverySectionOfAShippedCase) {
  const CaseSetup setup = read_case_setup(ellipsoid_case, {"Mesh/Element size (km)=4"});
  EXPECT_EQ(setup.system.primary.name, "Mars");
  EXPECT_NEAR(setup.system.primary.radius, 3389.5e3, 1e-6);
  EXPECT_EQ(setup.system.body.density, 1861);
  ASSERT_TRUE(setup.system.shape.ellipsoid_semiaxes);
  EXPECT_NEAR(setup.system.ellipsoid.a, 12.95e3, 1e-6);
  EXPECT_NEAR(setup.system.shape.volume(), 4.0 / 3.0 * M_PI * 12.95e3 * 11.30e3 * 9.16e3, 1.0);
  EXPECT_EQ(setup.orbit.start_distance, 2.76);
  EXPECT_EQ(setup.orbit.end_distance, 1.5);
  EXPECT_EQ(setup.mesh.element_size, 4e3); // the override
  EXPECT_EQ(setup.accuracy.distance_tolerance, 0);
  EXPECT_EQ(setup.output.case_name, "phobos-ellipsoid");
  EXPECT_EQ(setup.case_directory, ellipsoid_case.parent_path());
}

TEST(CaseSetup, BadInputNamesTheParameter) {
  try {
    read_case_setup(ellipsoid_case, {"Orbit/Step (primary radii)=0"});
    FAIL() << "a zero step must be refused";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("Orbit/Step (primary radii)"), std::string::npos)
        << e.what();
  }
}

TEST(FiniteElementSettings, AsGivenWithoutAnAccuracyTarget) {
  const CaseSetup setup = read_case_setup(ellipsoid_case, {"Mesh/Element size (km)=4"});
  const FiniteElementSettings settings = resolve_finite_element_settings(setup);
  EXPECT_FALSE(settings.resolution);
  EXPECT_EQ(settings.mesh.element_size, setup.mesh.element_size);
  EXPECT_EQ(settings.solver.element_degree, setup.solver.element_degree);
  EXPECT_EQ(settings.orbit.minimum_step, setup.orbit.minimum_step);
  EXPECT_EQ(settings.orbit.compliance_divergence, setup.orbit.compliance_divergence);
}

TEST(FiniteElementSettings, AccuracyTargetChoosesMeshDegreeAndCollapseSettings) {
  const CaseSetup setup = read_case_setup(
      ellipsoid_case, {"Mesh/Element size (km)=4", "Accuracy/Distance tolerance (%)=2"});
  const FiniteElementSettings settings = resolve_finite_element_settings(setup);
  ASSERT_TRUE(settings.resolution);
  const ResolutionChoice &choice = *settings.resolution;
  EXPECT_EQ(settings.mesh.element_size, choice.element_size);
  EXPECT_EQ(settings.mesh.elements_across, 0);
  EXPECT_EQ(settings.solver.element_degree, choice.degree);
  EXPECT_EQ(settings.orbit.minimum_step, choice.collapse_tolerance);
  EXPECT_EQ(settings.orbit.compliance_divergence, choice.compliance_divergence);
  // The prediction the choice rests on is within half the tolerance (app/accuracy_target.h).
  EXPECT_LE(choice.discretisation_error, 0.5 * 0.02 + 1e-12);
  // The case's own sections are left as they were read.
  EXPECT_EQ(setup.mesh.element_size, 4e3);
  // The same case gives the same settings every time (run and solve resolve it alike).
  const FiniteElementSettings again = resolve_finite_element_settings(setup);
  EXPECT_EQ(again.mesh.element_size, settings.mesh.element_size);
  EXPECT_EQ(again.solver.element_degree, settings.solver.element_degree);
}

} // namespace
} // namespace roche::app
