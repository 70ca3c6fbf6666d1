// The Distance-tolerance rule (app/accuracy_target.*): the choice must satisfy the fitted model
// it claims to use, pick the degree that can reach the tolerance, stay inside the model's range
// and refuse an unreachable tolerance with one line naming the parameter. The tolerances are
// derived from the model's own range, so the checks hold whatever constants a rerun of
// bench/run-all pastes in.
#include "app/accuracy_target.h"
#include "base/errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace roche::app {
namespace {

// The Phobos DEEVE: length along x 2a, volume 4/3 pi abc.
ResolutionRequest deeve_request(double tolerance) {
  ResolutionRequest r;
  r.tolerance = tolerance;
  r.body_length = 2 * 12.95e3;
  r.body_volume = 4.0 / 3.0 * M_PI * 12.95e3 * 11.30e3 * 9.16e3;
  r.end_distance = 1.5;
  r.collapse_tolerance = 1e-3;
  r.compliance_divergence = 25;
  return r;
}

// Smallest tolerance degree k can reach: half of it goes to the discretisation.
double reachable(unsigned degree, bool analytic_shape = true) {
  return 2 * predicted_distance_error(degree, model_range(degree).finest_across, analytic_shape);
}

void expect_consistent(const ResolutionChoice &c, const ResolutionRequest &r) {
  const double budget = 0.5 * r.tolerance;
  // The size is the one the model needs: within the budget, and a 5 % coarser mesh is not
  // (unless the size sits at the coarsest mesh studied, where the error is below budget).
  EXPECT_NEAR(c.elements_across * c.element_size, r.body_length, 1e-6 * r.body_length);
  const bool analytic = r.analytic_shape;
  EXPECT_LE(predicted_distance_error(c.degree, c.elements_across, analytic), budget * (1 + 1e-9));
  EXPECT_NEAR(c.discretisation_error,
              predicted_distance_error(c.degree, c.elements_across, analytic), 1e-12);
  const ModelRange range = model_range(c.degree);
  EXPECT_GE(c.elements_across, range.coarsest_across * (1 - 1e-12));
  EXPECT_LE(c.elements_across, range.finest_across * (1 + 1e-12));
  if (c.coarsest_studied) {
    EXPECT_NEAR(c.elements_across, range.coarsest_across, 1e-9 * range.coarsest_across);
  } else {
    EXPECT_GT(predicted_distance_error(c.degree, c.elements_across / 1.05, analytic), budget);
  }
  // Collapse criterion and bracket take at most their quarters.
  EXPECT_LE(c.compliance_bias, 0.25 * r.tolerance * (1 + 1e-12));
  EXPECT_NEAR(c.compliance_bias, compliance_criterion_bias(c.compliance_divergence), 1e-15);
  EXPECT_GE(c.compliance_divergence, r.compliance_divergence);
  EXPECT_LE(c.collapse_tolerance, 0.25 * r.tolerance * r.end_distance * (1 + 1e-12));
  EXPECT_LE(c.collapse_tolerance, r.collapse_tolerance);
  EXPECT_NEAR(c.predicted_dofs, predicted_dofs(c.degree, r.body_volume, c.element_size),
              1e-9 * c.predicted_dofs);
}

TEST(AccuracyTarget, ModelErrorFallsWithRefinement) {
  for (unsigned k : {1u, 2u}) {
    const ModelRange range = model_range(k);
    EXPECT_LT(range.coarsest_across, range.finest_across);
    EXPECT_GT(predicted_distance_error(k, range.coarsest_across),
              predicted_distance_error(k, range.finest_across));
  }
}

TEST(AccuracyTarget, ToleranceOnlyOneDegreeReachesGetsThatDegree) {
  // Between the smallest tolerances the two degrees reach, only one qualifies: the rule must
  // take it, whichever it is for the constants compiled in.
  const unsigned better = reachable(2) < reachable(1) ? 2 : 1, other = 3 - better;
  ASSERT_NE(reachable(better), reachable(other));
  const double tolerance = std::sqrt(reachable(better) * reachable(other));
  const auto request = deeve_request(tolerance);
  const ResolutionChoice c = choose_resolution(request);
  EXPECT_EQ(c.degree, better);
  expect_consistent(c, request);
}

TEST(AccuracyTarget, ShapeFileGetsQuadraticElements) {
  // A tolerance P1 would reach easily on the ellipsoid: a real shape still gets P2, the degree
  // its error factor was measured with.
  const double tolerance = 2 * reachable(2, false);
  auto request = deeve_request(tolerance);
  request.analytic_shape = false;
  const ResolutionChoice c = choose_resolution(request);
  EXPECT_EQ(c.degree, 2u);
  expect_consistent(c, request);
}

TEST(AccuracyTarget, TighterToleranceGivesFinerMesh) {
  const double best = std::min(reachable(1), reachable(2));
  const double tight = 1.5 * best, loose = 2 * std::max(reachable(1), reachable(2));
  const auto a = choose_resolution(deeve_request(tight));
  const auto b = choose_resolution(deeve_request(2 * tight));
  expect_consistent(a, deeve_request(tight));
  expect_consistent(b, deeve_request(2 * tight));
  if (a.degree == b.degree) {
    EXPECT_LT(a.element_size, b.element_size);
  }
  const auto c = choose_resolution(deeve_request(loose));
  expect_consistent(c, deeve_request(loose));
}

TEST(AccuracyTarget, LooseToleranceStaysOnTheCoarsestStudiedMesh) {
  const auto request = deeve_request(0.5); // 50 %: any mesh of the study is good enough
  const ResolutionChoice c = choose_resolution(request);
  EXPECT_TRUE(c.coarsest_studied);
  EXPECT_NEAR(c.elements_across, model_range(c.degree).coarsest_across, 1e-9);
  // The user's collapse settings already suffice: kept.
  EXPECT_EQ(c.compliance_divergence, 25);
  EXPECT_EQ(c.collapse_tolerance, 1e-3);
  expect_consistent(c, request);
}

TEST(AccuracyTarget, TightToleranceRaisesTheCollapseCriterionAndNarrowsTheBracket) {
  const double tolerance = 1.2 * std::min(reachable(1), reachable(2));
  ASSERT_GT(compliance_criterion_bias(25), 0.25 * tolerance)
      << "the default criterion's bias fits a quarter of the tightest tolerance: this test "
         "no longer exercises the raise";
  const auto request = deeve_request(tolerance);
  const ResolutionChoice c = choose_resolution(request);
  EXPECT_GT(c.compliance_divergence, 25);
  EXPECT_LT(c.collapse_tolerance, 1e-3);
  expect_consistent(c, request);
}

TEST(AccuracyTarget, RealShapeIsNeverMeshedCoarserThanTheEllipsoid) {
  // The real-shape factor (>= 1, measured on Phobos) only ever asks for more resolution.
  EXPECT_GE(predicted_distance_error(2, 10, false), predicted_distance_error(2, 10, true));
  const double tolerance = 2 * reachable(2, false);
  auto ellipsoid = deeve_request(tolerance), real = deeve_request(tolerance);
  real.analytic_shape = false;
  const ResolutionChoice e = choose_resolution(ellipsoid), r = choose_resolution(real);
  expect_consistent(e, ellipsoid);
  expect_consistent(r, real);
  if (e.degree == r.degree) {
    EXPECT_LE(r.element_size, e.element_size * (1 + 1e-12));
  }
}

TEST(AccuracyTarget, UnreachableToleranceIsOneLineNamingTheParameter) {
  const double tolerance = 0.5 * std::min(reachable(1), reachable(2));
  try {
    choose_resolution(deeve_request(tolerance));
    FAIL() << "a tolerance below what the model reaches was accepted";
  } catch (const InputError &e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("Accuracy/Distance tolerance (%)"), std::string::npos) << message;
    EXPECT_NE(message.find("smallest reachable tolerance"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // Just above the reachable limit it is accepted.
  const double limit = std::min(reachable(1), reachable(2));
  EXPECT_NO_THROW(choose_resolution(deeve_request(1.01 * limit)));
}

} // namespace
} // namespace roche::app

TEST(AccuracyTarget, CoversOnlyTheOnsetThatConverges) {
  // The 1 % plastic-volume onset of a cohesive body elastic after the ramp (section 3c of
  // docs/performance.md); not a cohesionless cone, a plastic skin, or a first-yield headline.
  roche::solver::OrbitParameters orbit;
  orbit.onset_measure = roche::solver::OnsetMeasure::automatic;
  EXPECT_TRUE(roche::app::accuracy_target_covers_onset(orbit, 0.0));
  EXPECT_FALSE(roche::app::accuracy_target_covers_onset(orbit, 0.035));
  orbit.cohesionless = true;
  EXPECT_FALSE(roche::app::accuracy_target_covers_onset(orbit, 0.0));
  orbit.onset_measure = roche::solver::OnsetMeasure::plastic_volume_growth;
  EXPECT_FALSE(roche::app::accuracy_target_covers_onset(orbit, 0.0)); // the 4 km cohesionless DEEVE
  orbit.cohesionless = false;
  EXPECT_TRUE(roche::app::accuracy_target_covers_onset(orbit, 0.0));
  orbit.onset_measure = roche::solver::OnsetMeasure::yield_below_skin;
  EXPECT_FALSE(roche::app::accuracy_target_covers_onset(orbit, 0.0));
}
