#pragma once
// table.csv of `roche sweep`: one row per variant with its swept values, its status and the
// failure distances read from the summary it wrote.
#include "app/json.h"

#include <string>
#include <vector>

namespace roche::app {

/// One variant as it came back.
struct SweepVariant {
  std::vector<std::string> values; ///< one per swept parameter
  int exit_code = 0;
  Json summary;      ///< its summary file (null when it failed or wrote none)
  std::string error; ///< the last line of its log when it failed
};

/// The summary file each sweepable command writes.
std::string sweep_summary_file(const std::string &command);

/// The whole table: header with the swept parameter names, then one row per variant.
std::string sweep_table(const std::vector<std::string> &parameter_names,
                        const std::vector<SweepVariant> &variants);

} // namespace roche::app
