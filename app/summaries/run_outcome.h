#pragma once
// Reading what a child `roche run` found, from its summary.json (critical cohesion and sweeps
// run roche on many variants and read the outcome back).
#include "app/json.h"

namespace roche::app {

/// True when the run found no collapse above its end distance (d_collapse_RM is null). Throws
/// ComputationError when the summary has no d_collapse_RM (not a summary of `roche run`).
bool survived_without_collapse(const Json &run_summary);

} // namespace roche::app
