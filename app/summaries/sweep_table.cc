#include "app/summaries/sweep_table.h"

#include <optional>
#include <sstream>

namespace roche::app {

namespace {

std::string csv_field(const std::string &s) {
  std::string out = "\"";
  for (char c : s)
    out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(const std::optional<double> &v) {
  if (!v)
    return "";
  std::ostringstream s;
  s.precision(8);
  s << *v;
  return s.str();
}

} // namespace

std::string sweep_summary_file(const std::string &command) {
  return command == "run"        ? "summary.json"
         : command == "analytic" ? "analytic.json"
         : command == "surface"  ? "surface.json"
                                 : "dem-summary.json";
}

std::string sweep_table(const std::vector<std::string> &parameter_names,
                        const std::vector<SweepVariant> &variants) {
  std::ostringstream table;
  table << "case";
  for (const auto &n : parameter_names)
    table << "," << csv_field(n);
  table << ",status,exit_code,d_onset_RM,d_collapse_outer_RM,d_collapse_inner_RM,d_strip_RM,"
           "d_disrupt_RM,d_lift_RM,wall_s,error\n";
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const auto &v = variants[k];
    const bool ok = v.exit_code == 0;
    // The keys are looked up anywhere in the summary (the first number under the key, in file
    // order): each command's summary holds the ones it computes.
    const Json &json = v.summary;
    const auto collapse = find_bracket(json, "d_collapse_RM");
    table << k;
    for (const auto &value : v.values)
      table << "," << csv_field(value);
    table << "," << (ok ? "ok" : "failed") << "," << v.exit_code << ","
          << number(find_number(json, "d_onset_RM")) << ","
          << (collapse ? number(collapse->first) : "") << ","
          << (collapse ? number(collapse->second) : "") << ","
          << number(find_number(json, "d_strip_RM")) << ","
          << number(find_number(json, "d_disrupt_RM")) << ","
          << number(find_number(json, "d_lift_RM")) << "," << number(find_number(json, "wall_s"))
          << "," << csv_field(ok ? "" : v.error) << "\n";
  }
  return table.str();
}

} // namespace roche::app
