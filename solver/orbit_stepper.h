#pragma once
// The orbit stepper (design.md §5): ramp the load at d0, step the orbit inward with adaptive
// steps, detect local failure onset, and bracket global collapse by step halving.
#include "solver/equilibrium_problem.h"
#include "solver/orbit_parameters.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace roche::solver {

/// One attempted solve, accepted or not (every attempt is a row of steps.csv).
struct StepRecord {
  unsigned index = 0;
  std::string phase;   ///< "ramp", "step", "onset-bisection"
  double distance = 0; ///< [m]
  double load_factor = 1;
  bool accepted = false;
  double compliance_ratio = 0; ///< incremental compliance / that of the first inward step
  double wall_seconds = 0;
  SolveResult result;
};

/// Where the run stands; saved with every checkpoint so --resume continues exactly.
struct StepperState {
  bool ramp_done = false;
  unsigned next_index = 0;
  double distance = 0; ///< last committed distance [m]
  double step = 0;     ///< current inward step [m]
  double fp_after_ramp = 0;
  double fp_last = 0;
  double reference_compliance = 0;  ///< of the first inward step (0 until known)
  double last_compliance_ratio = 1; ///< of the last accepted inward step
  double last_load_parameter = 0;   ///< (R1/d)^3 at the committed distance
  /// The accepted inward step before the last one: distance [m] and compliance ratio (0 until
  /// known), to extrapolate where the compliance will diverge.
  double previous_distance = 0;
  double previous_compliance_ratio = 0;
  std::optional<double> onset_distance;    ///< [m]
  std::optional<double> onset_upper_bound; ///< [m], the last distance below threshold
  bool finished = false;
  std::optional<double> last_converged; ///< [m], collapse bracket (outer end)
  std::optional<double> first_failed;   ///< [m], collapse bracket (inner end)
  /// Nearest-out distance where the incremental compliance diverged [m]. The compliance grows
  /// toward collapse, so it would diverge there from any state further in as well: later
  /// steps bisect toward it instead of trying it again.
  std::optional<double> diverged_distance;
  std::string collapse_criterion;

  std::string serialise() const;
  static StepperState deserialise(const std::string &text);
};

class OrbitStepper {
public:
  using StepCallback = std::function<void(const StepRecord &, const StepperState &)>;

  OrbitStepper(EquilibriumProblem &problem, const OrbitParameters &parameters,
               double primary_radius);

  /// Run from `state` (default: a fresh start) to collapse or the end distance. `on_step` is
  /// called after every attempt (accepted or not) with the state after it.
  StepperState run(const StepCallback &on_step, StepperState state = {});

private:
  StepRecord attempt(StepperState &state, const std::string &phase, double distance,
                     double load_factor);
  bool ramp(StepperState &state, const StepCallback &on_step);
  /// Locate the onset between `inner` (past the threshold by `excess_inner` > 0) and `outer`
  /// (the committed distance, below it) to the minimum step.
  void refine_onset(StepperState &state, double inner, double outer, double excess_inner,
                    const StepCallback &on_step);
  double load_parameter(double distance) const;
  /// Shorten the step so that it lands next to where the compliance is predicted to diverge.
  void aim_at_compliance_divergence(StepperState &state, double committed_before,
                                    double ratio) const;

  EquilibriumProblem &problem;
  OrbitParameters parameters;
  double primary_radius;
};

} // namespace roche::solver
