#pragma once
// The load ramp: raise the load factor of an equilibrium problem in increments, committing each
// converged solve and halving the increment after a failed one. The orbit stepper ramps the full
// load at the start distance with it, `roche solve` at its one distance, and the limit-load
// tests and benchmarks search the collapse load with it (docs/run.md#load-path).
#include "solver/equilibrium_problem.h"

#include <functional>
#include <limits>

namespace roche::solver {

struct LoadRampSettings {
  double first_increment = 0.2; ///< load-factor increment of the first attempt
  /// Largest increment after an accepted attempt (the first one may be larger).
  double increment = 0.2;
  /// The ramp is complete at this load factor; infinity for a search of the limit load.
  double target = 1;
  /// The ramp gives up at the failure after this many halvings of the increment.
  unsigned max_halvings = std::numeric_limits<unsigned>::max();
  /// ... or once the increment has fallen to this (a limit load bracketed to 2 x increment).
  double min_increment = 0;
  unsigned max_attempts = std::numeric_limits<unsigned>::max();

  /// The full load in `increments` equal steps; the increment is halved at most six times.
  static LoadRampSettings to_full_load(unsigned increments);
};

enum class RampEnd {
  reached_target,      ///< the target load factor converged and was committed
  increment_exhausted, ///< max_halvings or min_increment reached after a failure
  attempts_exhausted   ///< max_attempts used up
};

struct LoadRampResult {
  RampEnd end = RampEnd::reached_target;
  double load_factor = 0;        ///< of the last committed solve
  double increment = 0;          ///< when the ramp ended
  double failed_load_factor = 0; ///< of the last failed attempt (0: none failed)
  unsigned attempts = 0;
  bool reached() const { return end == RampEnd::reached_target; }
};

/// Solves at one load factor (the orbital distance fixed by the caller).
using RampSolve = std::function<SolveResult(double load_factor)>;
/// Called after every attempt, once it is committed (converged) or rolled back.
using RampReport = std::function<void(double load_factor, const SolveResult &result)>;

/// Ramp `problem` from its committed state (at load factor 0 or `start`) with `solve`.
LoadRampResult ramp_load(EquilibriumProblem &problem, const LoadRampSettings &settings,
                         const RampSolve &solve, const RampReport &report, double start = 0);
/// The same with problem.solve_at(distance, load factor).
LoadRampResult ramp_load(EquilibriumProblem &problem, double distance,
                         const LoadRampSettings &settings, const RampReport &report);

} // namespace roche::solver
