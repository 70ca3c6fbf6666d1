// The search of `roche critical-cohesion` (app/critical_cohesion_search.h) on model bodies whose
// collapse and onset distances are known functions of the cohesion, so the exact C_crit(d) is
// known: the brackets must contain it, converge to the tolerance, reuse every run for every
// distance and widen an analytic end that does not hold.
#include "app/critical_cohesion_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace roche::app {
namespace {

/// A model body shaped like the 4 km DEEVE's FE results (collapse at 1.99, 1.90, 1.42 R_M for
/// 0.4, 4, 40 kPa): collapse at d_c(C) = 2.0 - 0.05 C^0.7 [R_M, C in kPa], onset 0.3 R_M
/// farther out; both decrease with C, as the search assumes.
struct ModelBody {
  double collapse(double C) const { return 2.0 - 0.05 * std::pow(C, 0.7); }
  double onset(double C) const { return collapse(C) + 0.3; }
  /// The exact least cohesion that survives d: the inverse of collapse(C).
  double critical(double d) const { return d >= 2.0 ? 0.0 : std::pow((2.0 - d) / 0.05, 1 / 0.7); }
  double critical_onset(double d) const { return critical(d - 0.3); }
  CohesionTrial trial(double C, double end_RM) const {
    CohesionTrial t;
    t.cohesion_kPa = C;
    t.end_RM = end_RM;
    if (collapse(C) > end_RM)
      t.collapse_RM = collapse(C);
    if (onset(C) > end_RM && onset(C) < 2.76)
      t.onset_RM = onset(C);
    return t;
  }
};

struct SearchResult {
  std::vector<CriticalCohesionRow> rows;
  std::vector<CohesionTrial> trials;
};

SearchResult search(const ModelBody &body, const std::vector<double> &distances,
                    const CohesionSearchSettings &settings, double bound_scale) {
  // Analytic bounds around the model's collapse: [C/1.6, 1.6 C] x bound_scale.
  std::vector<double> average, admissible;
  for (double d : distances) {
    average.push_back(body.critical(d) / 1.6 * bound_scale);
    admissible.push_back(body.critical(d) * 1.6 * bound_scale);
  }
  SearchResult r;
  std::ostringstream log;
  auto run = [&](const std::vector<double> &cohesions) {
    EXPECT_LE(cohesions.size(), 2u); // -j 2
    std::vector<CohesionTrial> out;
    for (double C : cohesions)
      out.push_back(body.trial(C, distances.back()));
    return out;
  };
  r.rows =
      search_critical_cohesion(distances, average, admissible, settings, 2, r.trials, run, log);
  if (::testing::Test::HasFailure() || std::getenv("ROCHE_TEST_VERBOSE"))
    std::cout << log.str();
  if (std::getenv("ROCHE_TEST_VERBOSE"))
    for (const auto &row : r.rows)
      std::cout << row.distance_RM << " collapse [" << row.collapse.lower_kPa
                << (row.collapse.lower_shown ? "" : "?") << ", " << row.collapse.upper_kPa
                << (row.collapse.upper_shown ? "" : "?") << "] onset [" << row.onset.lower_kPa
                << (row.onset.lower_shown ? "" : "?") << ", " << row.onset.upper_kPa
                << (row.onset.upper_shown ? "" : "?") << "]\n";
  return r;
}

const std::vector<double> distances = {1.9, 1.8, 1.7, 1.6, 1.5};

void expect_brackets_hold_the_truth(const SearchResult &r, const ModelBody &body,
                                    const CohesionSearchSettings &settings) {
  for (const auto &row : r.rows) {
    const double exact = body.critical(row.distance_RM);
    EXPECT_LE(row.collapse.lower_kPa, exact) << "d = " << row.distance_RM;
    EXPECT_GE(row.collapse.upper_kPa, exact) << "d = " << row.distance_RM;
    EXPECT_TRUE(row.collapse.upper_shown && row.collapse.lower_shown);
    EXPECT_TRUE(converged(row.collapse, settings)) << "d = " << row.distance_RM;
    const double exact_onset = body.critical_onset(row.distance_RM);
    EXPECT_LE(row.onset.lower_kPa, exact_onset) << "onset, d = " << row.distance_RM;
    EXPECT_GE(row.onset.upper_kPa, exact_onset) << "onset, d = " << row.distance_RM;
    EXPECT_TRUE(converged(row.onset, settings)) << "onset, d = " << row.distance_RM;
    EXPECT_FALSE(row.collapse.contradicted || row.onset.contradicted);
  }
}

TEST(CriticalCohesionSearch, ConvergesInsideARigorousBracketAndSharesRuns) {
  const ModelBody body;
  CohesionSearchSettings settings;
  settings.analytic_bracket_rigorous = true;
  const auto r = search(body, distances, settings, 1.0);
  expect_brackets_hold_the_truth(r, body, settings);
  // Each run informs every distance: fewer runs than searching each distance on its own (which
  // costs about 6 runs per bracket, bisecting a factor 2.56 down to 2 %).
  std::size_t separate = 0;
  for (double d : distances)
    separate += search(body, {d}, settings, 1.0).trials.size();
  std::cout << "runs: " << r.trials.size() << " shared, " << separate << " separately\n";
  EXPECT_LT(r.trials.size(), separate * 0.85);
}

TEST(CriticalCohesionSearch, WidensAnAnalyticBracketThatDoesNotHold) {
  // Bounds 3x too low (a shape that is not the ellipsoid they were computed for): every upper
  // end fails when checked and has to be widened; the result must still hold the truth.
  const ModelBody body;
  CohesionSearchSettings settings;
  settings.analytic_bracket_rigorous = false;
  const auto r = search(body, distances, settings, 1.0 / 3);
  expect_brackets_hold_the_truth(r, body, settings);
  // And 3x too high: the lower ends are the ones that move.
  const auto high = search(body, distances, settings, 3.0);
  expect_brackets_hold_the_truth(high, body, settings);
}

TEST(CriticalCohesionSearch, CohesionlessSurvivalNeedsOneRun) {
  // Farther out than the cohesionless collapse both bounds are 0: one run at C = 0 shows it.
  const ModelBody body;
  CohesionSearchSettings settings;
  settings.analytic_bracket_rigorous = true;
  const auto r = search(body, {2.3, 2.2, 2.1}, settings, 1.0);
  for (const auto &row : r.rows) {
    EXPECT_EQ(row.collapse.upper_kPa, 0.0);
    EXPECT_TRUE(row.collapse.upper_shown);
  }
  expect_brackets_hold_the_truth(r, body, settings);
}

TEST(CriticalCohesionSearch, ARunInformsEveryDistance) {
  const ModelBody body;
  CohesionTrial t = body.trial(4.0, 1.5); // collapses at 2.0 - 0.12 ln 3 = 1.868 R_M
  EXPECT_EQ(survives(t, 1.9), std::optional<bool>(true));
  EXPECT_EQ(survives(t, 1.8), std::optional<bool>(false));
  EXPECT_EQ(no_onset_before(t, 2.2), std::optional<bool>(true)); // onset at 2.168
  EXPECT_EQ(no_onset_before(t, 2.1), std::optional<bool>(false));
  EXPECT_EQ(no_onset_before(t, 1.8), std::optional<bool>(false)); // collapsed before
  CohesionTrial strong = body.trial(1e4, 1.5);                    // survives to its end
  EXPECT_EQ(survives(strong, 1.5), std::optional<bool>(true));
  EXPECT_EQ(survives(strong, 1.4), std::nullopt); // it did not go there
}

TEST(CriticalCohesionSearch, FlagsANonMonotoneBody) {
  // A run that fails above the least cohesion that passed breaks the assumption; say so.
  CohesionTrial pass, fail;
  pass.cohesion_kPa = 2;
  pass.end_RM = 1.5;
  fail.cohesion_kPa = 3;
  fail.end_RM = 1.5;
  fail.collapse_RM = 1.95;
  const CohesionSearchSettings settings;
  const auto b = collapse_bracket({pass, fail}, 1.8, 1, 4, settings);
  EXPECT_TRUE(b.contradicted);
  EXPECT_EQ(b.upper_kPa, 2.0);
}

} // namespace
} // namespace roche::app
