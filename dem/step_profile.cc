#include "dem/step_profile.h"

#include <cstdio>

namespace roche::dem {

std::string StepProfile::table() const {
  const double t = total();
  const double per = steps ? 1e6 / static_cast<double>(steps) : 0.0;
  std::string out;
  char line[160];
  const auto row = [&](const char *name, double s) {
    std::snprintf(line, sizeof line, "  %-14s %9.3f s  %5.1f %%  %9.2f us/step\n", name, s,
                  t > 0 ? 100 * s / t : 0.0, s * per);
    out += line;
  };
  row("neighbours", neighbours);
  row("contacts", contacts);
  row("gather", gather);
  row("gravity build", gravity_build);
  row("gravity walk", gravity_walk);
  row("integration", integration);
  row("total", t);
  std::snprintf(line, sizeof line, "  %llu steps, %llu gravity evaluations, %llu list rebuilds\n",
                static_cast<unsigned long long>(steps),
                static_cast<unsigned long long>(gravity_evaluations),
                static_cast<unsigned long long>(rebuilds));
  out += line;
  return out;
}

} // namespace roche::dem
