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
      b.upper_kPa = std::max(b.upper_kPa, settings.first_cohesion_kPa) * settings.widening_factor;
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
      b.lower_kPa = b.upper_kPa / settings.widening_factor;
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
  auto informs = [&](double C) {
    int n = 0;
    for (const auto &b : brackets)
      n += (C > b.lower_kPa && C < b.upper_kPa) ||
           (!b.upper_shown && same_cohesion(C, b.upper_kPa)) ||
           (!b.lower_shown && same_cohesion(C, b.lower_kPa));
    return n;
  };
  std::vector<std::pair<int, double>> scored;
  for (double C : proposals) {
    const bool seen =
        std::any_of(done.begin(), done.end(), [&](double x) { return same_cohesion(x, C); }) ||
        std::any_of(scored.begin(), scored.end(),
                    [&](const auto &s) { return same_cohesion(s.second, C); });
    if (!seen)
      scored.emplace_back(informs(C), C);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto &a, const auto &b) { return a.first > b.first; });
  std::vector<double> chosen;
  for (const auto &[n, C] : scored)
    if (chosen.size() < count)
      chosen.push_back(C);
  return chosen;
}

double trial_cohesion(double kPa) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", kPa);
  return std::stod(text);
}

} // namespace roche::app
