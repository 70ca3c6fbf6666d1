#pragma once
// critical-cohesion.csv and .json of `roche critical-cohesion`: per distance the least bulk
// cohesion the FEM body survives (bisection bracket) beside Holsapple's C_crit(d).
#include "app/json.h"

#include <string>
#include <vector>

namespace roche::app {

struct CriticalCohesionRow {
  double distance_RM = 0;
  double lower_kPa = 0;     ///< highest cohesion found to collapse
  double upper_kPa = 0;     ///< lowest cohesion found to survive: C_crit of the FEM
  double holsapple_kPa = 0; ///< volume-averaged C_crit(d)
};

std::string critical_cohesion_csv(const std::vector<CriticalCohesionRow> &rows);
Json critical_cohesion_summary(double tolerance_kPa, const std::vector<CriticalCohesionRow> &rows);

} // namespace roche::app
