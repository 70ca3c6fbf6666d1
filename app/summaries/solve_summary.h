#pragma once
// solve-summary.json of `roche solve`: convergence of the load ramp at one distance, the Newton
// history of its last step, the state reached and the discrete body it was solved on.
#include "app/accuracy_target.h"
#include "app/json.h"
#include "solver/free_body_problem.h"
#include "solver/solver_parameters.h"

#include <optional>
#include <string>

namespace roche::app {

/// The load ramp of `roche solve` at one distance, as it went.
struct LoadRampOutcome {
  bool reached = true;        ///< the full load converged
  double load_factor = 0;     ///< the last converged load factor
  std::string failure;        ///< why the ramp stopped (empty when reached)
  Json steps = Json::array(); ///< one object per attempted increment
  solver::SolveResult last;   ///< the last converged solve (the failed one when not reached)
};

/// One entry of LoadRampOutcome::steps.
Json ramp_step_json(double load_factor, const solver::SolveResult &result);

struct SolveRecord {
  std::string case_name;
  double distance_RM = 0;
  double distance_m = 0;
  const LoadRampOutcome *ramp = nullptr;
  std::string material; ///< the stress update's description
  const solver::SolverParameters *solver = nullptr;
  const std::optional<ResolutionChoice> *resolution = nullptr;
  const solver::ProblemInfo *info = nullptr;
  double wall_seconds = 0;
  std::string fields; ///< fields/<tag>, empty when Solver/Output format = none
};

Json solve_summary(const SolveRecord &record);

} // namespace roche::app
