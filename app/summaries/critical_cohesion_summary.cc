#include "app/summaries/critical_cohesion_summary.h"

#include <sstream>

namespace roche::app {

std::string critical_cohesion_csv(const std::vector<CriticalCohesionRow> &rows) {
  std::ostringstream csv;
  csv << "d_RM,C_crit_FEM_kPa,C_crit_FEM_lower_kPa,C_crit_Holsapple_kPa\n";
  for (const auto &r : rows)
    csv << r.distance_RM << "," << r.upper_kPa << "," << r.lower_kPa << "," << r.holsapple_kPa
        << "\n";
  return csv.str();
}

Json critical_cohesion_summary(double tolerance_kPa, const std::vector<CriticalCohesionRow> &rows) {
  Json list = Json::array();
  for (const auto &r : rows) {
    Json row = Json::object();
    row["d_RM"] = r.distance_RM;
    row["C_crit_FEM_kPa"] = r.upper_kPa;
    row["C_crit_FEM_bracket_kPa"] = std::vector<double>{r.lower_kPa, r.upper_kPa};
    row["C_crit_Holsapple_kPa"] = r.holsapple_kPa;
    list.push_back(row);
  }
  Json j = Json::object();
  j["tolerance_kPa"] = tolerance_kPa;
  j["rows"] = list;
  return j;
}

} // namespace roche::app
