#include "solver/load_ramp.h"

#include <algorithm>

namespace roche::solver {

namespace {
/// The target counts as reached within this relative round-off of the summed increments.
constexpr double target_tolerance = 1e-12;
/// A full-load ramp (`run`, `solve`) gives up when the increment would fall below 1/64 of its
/// first value: the load then has no equilibrium (within the solver's means).
constexpr unsigned full_load_max_halvings = 6;
} // namespace

LoadRampSettings LoadRampSettings::to_full_load(unsigned increments) {
  LoadRampSettings s;
  s.first_increment = s.increment = 1.0 / increments;
  s.target = 1;
  s.max_halvings = full_load_max_halvings;
  return s;
}

LoadRampResult ramp_load(EquilibriumProblem &problem, const LoadRampSettings &settings,
                         const RampSolve &solve, const RampReport &report, double start) {
  LoadRampResult ramp;
  ramp.load_factor = start;
  ramp.increment = settings.first_increment;
  unsigned halvings = 0;
  while (ramp.load_factor < settings.target * (1 - target_tolerance)) {
    if (!(ramp.increment > settings.min_increment)) {
      ramp.end = RampEnd::increment_exhausted;
      return ramp;
    }
    if (ramp.attempts >= settings.max_attempts) {
      ramp.end = RampEnd::attempts_exhausted;
      return ramp;
    }
    const double next = std::min(settings.target, ramp.load_factor + ramp.increment);
    ++ramp.attempts;
    const SolveResult result = solve(next);
    if (result.converged) {
      problem.commit();
      ramp.load_factor = next;
      ramp.increment = std::min(ramp.increment, settings.increment);
      report(next, result);
    } else {
      problem.rollback();
      ramp.failed_load_factor = next;
      report(next, result);
      if (++halvings > settings.max_halvings) {
        ramp.end = RampEnd::increment_exhausted;
        return ramp;
      }
      ramp.increment *= 0.5;
    }
  }
  ramp.end = RampEnd::reached_target;
  return ramp;
}

LoadRampResult ramp_load(EquilibriumProblem &problem, double distance,
                         const LoadRampSettings &settings, const RampReport &report) {
  return ramp_load(
      problem, settings,
      [&](double load_factor) { return problem.solve_at(distance, load_factor); }, report);
}

} // namespace roche::solver
