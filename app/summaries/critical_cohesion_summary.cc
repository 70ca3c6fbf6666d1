#include "app/summaries/critical_cohesion_summary.h"

#include <algorithm>
#include <sstream>

namespace roche::app {

std::string bracket_status(const CohesionBracket &b, const CohesionSearchSettings &settings) {
  if (b.contradicted)
    return "non-monotone";
  if (!b.upper_shown)
    return "estimated upper end";
  if (!b.lower_shown)
    return "estimated lower end";
  return converged(b, settings) ? "converged" : "open";
}

std::string critical_cohesion_csv(const std::vector<CriticalCohesionRow> &rows,
                                  const CohesionSearchSettings &settings) {
  std::ostringstream csv;
  csv << "d_RM,C_crit_collapse_kPa,C_crit_collapse_lower_kPa,C_crit_onset_kPa,"
         "C_crit_onset_lower_kPa,C_crit_average_kPa,C_crit_admissible_kPa,C_crit_elastic_kPa,"
         "collapse_status,onset_status\n";
  for (const auto &r : rows)
    csv << r.distance_RM << "," << r.collapse.upper_kPa << "," << r.collapse.lower_kPa << ","
        << r.onset.upper_kPa << "," << r.onset.lower_kPa << "," << r.average_kPa << ","
        << r.admissible_kPa << "," << r.elastic_kPa << "," << bracket_status(r.collapse, settings)
        << "," << bracket_status(r.onset, settings) << "\n";
  return csv.str();
}

namespace {
Json bracket_json(const CohesionBracket &b, const CohesionSearchSettings &settings) {
  Json j = Json::object();
  j["C_crit_kPa"] = b.upper_kPa;
  j["bracket_kPa"] = std::vector<double>{b.lower_kPa, b.upper_kPa};
  j["status"] = bracket_status(b, settings);
  j["trials_used"] = b.trials_used;
  return j;
}
} // namespace

Json critical_cohesion_summary(const CohesionSearchSettings &settings,
                               const std::vector<CriticalCohesionRow> &rows,
                               const std::vector<CohesionTrial> &trials, int children_started) {
  Json list = Json::array();
  for (const auto &r : rows) {
    Json row = Json::object();
    row["d_RM"] = r.distance_RM;
    row["collapse"] = bracket_json(r.collapse, settings);
    row["onset"] = bracket_json(r.onset, settings);
    row["C_crit_average_kPa"] = r.average_kPa;
    row["C_crit_admissible_kPa"] = r.admissible_kPa;
    row["C_crit_elastic_kPa"] = r.elastic_kPa;
    list.push_back(row);
  }
  auto sorted = trials;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto &a, const auto &b) { return a.cohesion_kPa < b.cohesion_kPa; });
  Json runs = Json::array();
  double wall = 0;
  for (const auto &t : sorted) {
    Json run = Json::object();
    run["cohesion_kPa"] = t.cohesion_kPa;
    run["d_collapse_last_converged_RM"] = t.collapse_RM ? Json(*t.collapse_RM) : Json();
    run["d_onset_RM"] = t.onset_RM ? Json(*t.onset_RM) : Json();
    run["wall_s"] = t.wall_s;
    wall += t.wall_s;
    runs.push_back(run);
  }
  Json j = Json::object();
  j["absolute_tolerance_kPa"] = settings.absolute_tolerance_kPa;
  j["relative_tolerance"] = settings.relative_tolerance;
  j["analytic_bracket_rigorous"] = settings.analytic_bracket_rigorous;
  j["rows"] = list;
  j["trials"] = runs;
  j["n_trials"] = static_cast<int>(trials.size());
  j["n_children_started"] = children_started;
  j["trials_wall_s"] = wall;
  return j;
}

} // namespace roche::app
