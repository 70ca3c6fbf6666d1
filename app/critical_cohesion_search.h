#pragma once
// The search of `roche critical-cohesion` (docs/run.md#critical-cohesion): from child runs at
// chosen cohesions, the brackets on the least cohesion C_crit(d) that survives each distance
// (FE collapse) and the least with no onset before it (FE onset), and the next cohesions worth
// a run. Every child runs from the start orbit to the smallest distance asked (or to its
// collapse), so one run informs every distance: that is what makes the search cheap. Assumes
// that a larger cohesion never fails earlier (collapse and onset move inward with C).
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace roche::app {

/// What one child `roche run` at cohesion C found.
struct CohesionTrial {
  double cohesion_kPa = 0;
  double end_RM = 0;                 ///< the end distance it was run to
  std::optional<double> collapse_RM; ///< last converged distance before collapse; none: none
  std::optional<double> onset_RM;    ///< d_onset; none: no onset on the path it ran
  double wall_s = 0;                 ///< the run's wall time [s], for the cost report
};

/// True when the run reached d without collapse (d >= its last converged distance); nothing
/// when d is inside the run's end distance (the run says nothing there).
std::optional<bool> survives(const CohesionTrial &trial, double d_RM);
/// True when the run reached d with no onset at or before it (and without collapse).
std::optional<bool> no_onset_before(const CohesionTrial &trial, double d_RM);

/// A bracket (lower, upper] on a critical cohesion [kPa]: a run at `upper` passes (survives, or
/// has no onset), one at `lower` fails; an end that no run has shown is an estimate (from the
/// analytic bounds, or widened from a run that contradicted them).
struct CohesionBracket {
  double lower_kPa = 0, upper_kPa = 0;
  bool lower_shown = false, upper_shown = false;
  bool contradicted = false; ///< a run failed above `upper` (the monotonicity assumed is broken)
  int trials_used = 0;       ///< runs that informed this bracket
};

/// How the brackets start and when they are narrow enough.
struct CohesionSearchSettings {
  double absolute_tolerance_kPa = 0.05; ///< converged when upper - lower <= max(abs, rel upper)
  double relative_tolerance = 0.02;
  /// Trust the analytic bracket [C_avg, C_adm] until the search narrows to one of its ends (a
  /// homogeneous ellipsoid, where it is rigorous but for discretisation); otherwise every
  /// estimated end is checked by a run first.
  bool analytic_bracket_rigorous = false;
  double widening_factor = 2.5;    ///< an end that does not hold is moved out by this factor
  double first_cohesion_kPa = 1.0; ///< where widening starts from an estimate of 0 [kPa]
};

/// upper - lower <= max(absolute tolerance, relative tolerance * upper).
bool converged(const CohesionBracket &bracket, const CohesionSearchSettings &settings);

/// The collapse bracket at distance d from the runs, starting from the analytic bounds
/// [average_kPa, admissible_kPa].
CohesionBracket collapse_bracket(const std::vector<CohesionTrial> &trials, double d_RM,
                                 double average_kPa, double admissible_kPa,
                                 const CohesionSearchSettings &settings);
/// The onset bracket at d; its estimate starts above the collapse bracket's upper end.
CohesionBracket onset_bracket(const std::vector<CohesionTrial> &trials, double d_RM,
                              const CohesionBracket &collapse,
                              const CohesionSearchSettings &settings);

/// The cohesion [kPa] a bracket wants run next (an unshown end to check, or the midpoint in
/// log C), or nothing when it has converged. `check_ends_first`: estimated ends before bisection.
std::optional<double> next_trial(const CohesionBracket &bracket,
                                 const CohesionSearchSettings &settings, bool check_ends_first);

/// Up to `count` distinct cohesions [kPa] to run next, none in `done`: among the `proposals`
/// (one per open bracket) and the log-midpoints of where two open `brackets` overlap, greedily
/// the one that narrows the open brackets most in the worst case (a run informs every bracket
/// whose interval holds its cohesion), then the best among the brackets it does not inform.
std::vector<double> choose_trials(const std::vector<double> &proposals,
                                  const std::vector<CohesionBracket> &brackets,
                                  const std::vector<double> &done, unsigned count);

/// A cohesion rounded to the 6 significant digits its trial folder is named with.
double trial_cohesion(double kPa);

/// One distance of the result: the two FE brackets beside the closed-form bounds of the DEEVE.
struct CriticalCohesionRow {
  double distance_RM = 0;
  CohesionBracket collapse;  ///< FE collapse: C_crit = upper_kPa
  CohesionBracket onset;     ///< FE onset: C_onset = upper_kPa
  double average_kPa = 0;    ///< Holsapple's volume-averaged C_crit(d) of the DEEVE
  double admissible_kPa = 0; ///< admissible-field bound, (5/2) average_kPa
  /// The DEEVE's exact elastic field inside the cone (closed form, not used by the search):
  /// the least C with no first yield of the elastic ellipsoid before d, and a second safe
  /// bound on the collapse C_crit (docs/theory.md#d-yield-elastic).
  double elastic_kPa = 0;
};

/// The rows at `distances` [primary radii] from the trials so far, with the analytic bounds
/// average_kPa[i] <= admissible_kPa[i] at distances[i].
std::vector<CriticalCohesionRow> critical_cohesion_rows(const std::vector<double> &distances,
                                                        const std::vector<double> &average_kPa,
                                                        const std::vector<double> &admissible_kPa,
                                                        const std::vector<CohesionTrial> &trials,
                                                        const CohesionSearchSettings &settings);

/// Runs the trials at the given cohesions [kPa] and returns what they found, in order.
using CohesionTrialRun = std::function<std::vector<CohesionTrial>(const std::vector<double> &)>;

/// The search: rounds of at most `jobs` trials (the cohesions that inform the most open
/// brackets) appended to `trials`, until every bracket has converged or no new run can narrow
/// one. Prints one line per round to `log`. Returns the rows of the final state.
std::vector<CriticalCohesionRow> search_critical_cohesion(
    const std::vector<double> &distances, const std::vector<double> &average_kPa,
    const std::vector<double> &admissible_kPa, const CohesionSearchSettings &settings,
    unsigned jobs, std::vector<CohesionTrial> &trials, const CohesionTrialRun &run,
    std::ostream &log);

} // namespace roche::app
