#include "app/critical_cohesion_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace roche::app {

namespace {
/// Distances equal to within this [primary radii] count as the same (the summaries hold 10
/// significant digits).
constexpr double same_distance_RM = 1e-9;

bool same_cohesion(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max({1e-12, std::abs(a), std::abs(b)});
}

/// A bracket from the runs' verdicts at one distance (pass: survived / no onset), with the
/// estimates used where no run has decided an end yet.
CohesionBracket bracket_from_verdicts(const std::vector<std::pair<double, bool>> &verdicts,
                                      double lower_estimate, double upper_estimate,
                                      const CohesionSearchSettings &settings) {
  // Estimates on the trial grid, so that a run at an estimate compares equal to it.
  lower_estimate = trial_cohesion(lower_estimate);
  upper_estimate = trial_cohesion(upper_estimate);
  CohesionBracket b;
  double min_pass = std::numeric_limits<double>::infinity();
  double max_fail = -1;
  for (const auto &[C, pass] : verdicts) {
    ++b.trials_used;
    if (pass)
      min_pass = std::min(min_pass, C);
    else
      max_fail = std::max(max_fail, C);
  }
  if (std::isfinite(min_pass)) {
    b.upper_kPa = min_pass;
    b.upper_shown = true;
  } else {
    // No run passed: the estimate, moved out past every failed run when they contradict it.
    b.upper_kPa = upper_estimate;
    while (b.upper_kPa <= max_fail)
      b.upper_kPa = trial_cohesion(std::max(b.upper_kPa, settings.first_cohesion_kPa) *
                                   settings.widening_factor);
  }
  double max_fail_below = -1;
  for (const auto &[C, pass] : verdicts)
    if (!pass) {
      if (C < b.upper_kPa)
        max_fail_below = std::max(max_fail_below, C);
      else
        b.contradicted = true;
    }
  if (max_fail_below >= 0) {
    b.lower_kPa = max_fail_below;
    b.lower_shown = true;
  } else {
    b.lower_kPa = std::min(lower_estimate, b.upper_kPa);
    // A run passed at or below the estimate: the estimate does not hold, move it in.
    if (b.upper_shown && b.lower_kPa >= b.upper_kPa)
      b.lower_kPa = trial_cohesion(b.upper_kPa / settings.widening_factor);
    if (b.lower_kPa < settings.absolute_tolerance_kPa)
      b.lower_kPa = 0;
    b.lower_shown = b.lower_kPa <= 0; // C_crit >= 0 needs no run
  }
  return b;
}
} // namespace

std::optional<bool> survives(const CohesionTrial &trial, double d_RM) {
  if (trial.collapse_RM)
    return d_RM >= *trial.collapse_RM - same_distance_RM;
  if (d_RM >= trial.end_RM - same_distance_RM)
    return true;
  return std::nullopt;
}

std::optional<bool> no_onset_before(const CohesionTrial &trial, double d_RM) {
  const auto survived = survives(trial, d_RM);
  if (!survived || !*survived)
    return survived;
  return !(trial.onset_RM && *trial.onset_RM >= d_RM - same_distance_RM);
}

CohesionBracket collapse_bracket(const std::vector<CohesionTrial> &trials, double d_RM,
                                 double average_kPa, double admissible_kPa,
                                 const CohesionSearchSettings &settings) {
  std::vector<std::pair<double, bool>> verdicts;
  for (const auto &t : trials)
    if (const auto pass = survives(t, d_RM))
      verdicts.emplace_back(t.cohesion_kPa, *pass);
  return bracket_from_verdicts(verdicts, average_kPa, admissible_kPa, settings);
}

CohesionBracket onset_bracket(const std::vector<CohesionTrial> &trials, double d_RM,
                              const CohesionBracket &collapse,
                              const CohesionSearchSettings &settings) {
  std::vector<std::pair<double, bool>> verdicts;
  for (const auto &t : trials)
    if (const auto pass = no_onset_before(t, d_RM))
      verdicts.emplace_back(t.cohesion_kPa, *pass);
  // Onset comes no later than collapse, so C_onset >= C_collapse: start above the latter.
  const double upper_estimate =
      std::max(collapse.upper_kPa, settings.first_cohesion_kPa) * settings.widening_factor;
  return bracket_from_verdicts(verdicts, collapse.lower_kPa, upper_estimate, settings);
}

bool converged(const CohesionBracket &b, const CohesionSearchSettings &settings) {
  return b.upper_kPa - b.lower_kPa <=
         std::max(settings.absolute_tolerance_kPa, settings.relative_tolerance * b.upper_kPa);
}

std::optional<double> next_trial(const CohesionBracket &b, const CohesionSearchSettings &settings,
                                 bool check_ends_first) {
  const bool done = converged(b, settings);
  if (check_ends_first || done) {
    if (!b.upper_shown)
      return trial_cohesion(b.upper_kPa);
    if (!b.lower_shown)
      return trial_cohesion(b.lower_kPa);
  }
  if (done)
    return std::nullopt;
  // Bisection in log C (the bracket spans a factor 2.5 from the start); from a lower end of 0
  // the absolute tolerance stands in for it.
  const double lower = std::max(b.lower_kPa, settings.absolute_tolerance_kPa);
  double mid = std::sqrt(lower * b.upper_kPa);
  if (!(mid > b.lower_kPa && mid < b.upper_kPa))
    mid = 0.5 * (b.lower_kPa + b.upper_kPa);
  return trial_cohesion(mid);
}

std::vector<double> choose_trials(const std::vector<double> &proposals,
                                  const std::vector<CohesionBracket> &brackets,
                                  const std::vector<double> &done, unsigned count) {
  auto inside = [](const CohesionBracket &b, double C) {
    return C > b.lower_kPa && C < b.upper_kPa;
  };
  auto checks_end = [](const CohesionBracket &b, double C) {
    return (!b.upper_shown && same_cohesion(C, b.upper_kPa)) ||
           (!b.lower_shown && same_cohesion(C, b.lower_kPa));
  };
  // Candidates: the proposals, and the log-midpoints of where two open brackets overlap (one
  // run there narrows both).
  std::vector<double> candidates = proposals;
  for (std::size_t i = 0; i < brackets.size(); ++i)
    for (std::size_t j = i + 1; j < brackets.size(); ++j) {
      const double lo = std::max(brackets[i].lower_kPa, brackets[j].lower_kPa);
      const double hi = std::min(brackets[i].upper_kPa, brackets[j].upper_kPa);
      if (lo > 0 && hi > lo)
        candidates.push_back(trial_cohesion(std::sqrt(lo * hi)));
    }
  // Worst-case narrowing (in log C) a run at C gives the brackets in `open`; an end check counts
  // as one halving.
  std::vector<bool> open(brackets.size(), true);
  auto gain = [&](double C) {
    double g = 0;
    for (std::size_t i = 0; i < brackets.size(); ++i) {
      const auto &b = brackets[i];
      if (!open[i])
        continue;
      if (checks_end(b, C))
        g += 1;
      else if (inside(b, C) && b.lower_kPa > 0)
        g += std::min(std::log(C / b.lower_kPa), std::log(b.upper_kPa / C)) /
             std::log(b.upper_kPa / b.lower_kPa);
      else if (inside(b, C))
        g += 0.5;
    }
    return g;
  };
  std::vector<double> chosen;
  auto is_done = [&](double C) {
    return std::any_of(done.begin(), done.end(), [&](double x) { return same_cohesion(x, C); }) ||
           std::any_of(chosen.begin(), chosen.end(), [&](double x) { return same_cohesion(x, C); });
  };
  while (chosen.size() < count) {
    double best = 0, best_gain = 0;
    for (double C : candidates)
      if (!is_done(C)) {
        const double g = gain(C);
        if (g > best_gain + 1e-12)
          best = C, best_gain = g;
      }
    if (best_gain <= 0)
      break;
    chosen.push_back(best);
    // The next run of this round goes where this one does not already inform.
    for (std::size_t i = 0; i < brackets.size(); ++i)
      if (inside(brackets[i], best) || checks_end(brackets[i], best))
        open[i] = false;
  }
  return chosen;
}

double trial_cohesion(double kPa) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", kPa);
  return std::stod(text);
}

std::vector<CriticalCohesionRow> critical_cohesion_rows(const std::vector<double> &distances,
                                                        const std::vector<double> &average_kPa,
                                                        const std::vector<double> &admissible_kPa,
                                                        const std::vector<CohesionTrial> &trials,
                                                        const CohesionSearchSettings &settings) {
  std::vector<CriticalCohesionRow> rows;
  for (std::size_t i = 0; i < distances.size(); ++i) {
    CriticalCohesionRow r;
    r.distance_RM = distances[i];
    r.average_kPa = average_kPa[i];
    r.admissible_kPa = admissible_kPa[i];
    r.collapse =
        collapse_bracket(trials, distances[i], average_kPa[i], admissible_kPa[i], settings);
    r.onset = onset_bracket(trials, distances[i], r.collapse, settings);
    rows.push_back(r);
  }
  return rows;
}

std::vector<CriticalCohesionRow> search_critical_cohesion(
    const std::vector<double> &distances, const std::vector<double> &average_kPa,
    const std::vector<double> &admissible_kPa, const CohesionSearchSettings &settings,
    unsigned jobs, std::vector<CohesionTrial> &trials, const CohesionTrialRun &run,
    std::ostream &log) {
  const bool check_ends_first = !settings.analytic_bracket_rigorous;
  for (int round = 1;; ++round) {
    const auto rows =
        critical_cohesion_rows(distances, average_kPa, admissible_kPa, trials, settings);
    std::vector<double> proposals;
    std::vector<CohesionBracket> brackets;
    for (const auto &r : rows) {
      // Only the brackets that still want a run count when choosing the runs.
      if (const auto C = next_trial(r.collapse, settings, check_ends_first)) {
        proposals.push_back(*C);
        brackets.push_back(r.collapse);
      }
      // The onset has no analytic bracket: its estimated ends are always checked first.
      if (const auto C = next_trial(r.onset, settings, true)) {
        proposals.push_back(*C);
        brackets.push_back(r.onset);
      }
    }
    std::vector<double> done;
    for (const auto &t : trials)
      done.push_back(t.cohesion_kPa);
    const auto chosen = choose_trials(proposals, brackets, done, std::max(1u, jobs));
    if (chosen.empty())
      return rows;
    log << "  round " << round << ": trial runs at";
    for (double C : chosen)
      log << " " << C;
    log << " kPa" << std::endl;
    for (auto &t : run(chosen))
      trials.push_back(t);
  }
}

} // namespace roche::app
