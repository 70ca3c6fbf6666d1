#pragma once
// critical-cohesion.csv and .json of `roche critical-cohesion`: per distance the least bulk
// cohesion the FE body survives (collapse) and the least with no FE onset before it, each with
// its bracket, beside the two closed-form bounds of the case's DEEVE (Holsapple's volume
// average and the admissible-field bound, docs/theory.md#admissible-field-bound).
#include "app/critical_cohesion_search.h"
#include "app/json.h"

#include <string>
#include <vector>

namespace roche::app {

/// "converged", or why not: "estimated upper end", "estimated lower end", "open",
/// "non-monotone" (a run failed above the least cohesion that passed).
std::string bracket_status(const CohesionBracket &bracket, const CohesionSearchSettings &settings);

std::string critical_cohesion_csv(const std::vector<CriticalCohesionRow> &rows,
                                  const CohesionSearchSettings &settings);

/// The rows, the settings, and the cost: the trials (cohesion, collapse, onset, wall time) and
/// how many child runs this invocation started.
Json critical_cohesion_summary(const CohesionSearchSettings &settings,
                               const std::vector<CriticalCohesionRow> &rows,
                               const std::vector<CohesionTrial> &trials, int children_started);

} // namespace roche::app
