#include "app/summaries/run_outcome.h"

#include "base/errors.h"

namespace roche::app {

bool survived_without_collapse(const Json &run_summary) {
  const auto collapse =
      run_summary.is_object() ? run_summary.find("d_collapse_RM") : run_summary.end();
  if (!run_summary.is_object() || collapse == run_summary.end())
    throw ComputationError("a run summary without d_collapse_RM (not written by `roche run`)");
  return collapse->is_null();
}

} // namespace roche::app
