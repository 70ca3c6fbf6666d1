#include "app/summaries/error_estimate.h"

#include <cmath>
#include <optional>

namespace roche::app {

namespace {

/// The value and half-width of a distance in a summary: a scalar with its bracket
/// (d_onset_RM / d_onset_bracket_RM) or a bracket alone (d_collapse_RM).
struct Located {
  double value = 0;
  double half_width = 0;
};

std::optional<Located> bracket_of(const Json &bracket) {
  if (!bracket.is_array() || bracket.size() != 2 || !bracket[0].is_number() ||
      !bracket[1].is_number())
    return std::nullopt;
  const double a = bracket[0].get<double>(), b = bracket[1].get<double>();
  return Located{0.5 * (a + b), 0.5 * std::abs(a - b)};
}

std::optional<Located> located(const Json &summary, const std::string &name) {
  const auto value = summary.find("d_" + name + "_RM");
  if (value == summary.end())
    return std::nullopt;
  if (value->is_array())
    return bracket_of(*value);
  if (!value->is_number())
    return std::nullopt;
  Located l{value->get<double>(), 0};
  const auto bracket = summary.find("d_" + name + "_bracket_RM");
  if (bracket != summary.end())
    if (const auto b = bracket_of(*bracket))
      l.half_width = b->half_width;
  return l;
}

} // namespace

void add_error_estimates(Json &summary, const Json *coarse, double refinement_ratio,
                         const ConvergenceOrders &orders) {
  Json estimate = Json::object();
  estimate["method"] = coarse ? "two-mesh" : "bracket";
  estimate["note"] = coarse ? "half-width of the located bracket + |d_fine - d_coarse| / (r^p - 1)"
                            : "half-width of the located bracket only; no discretisation error "
                              "(Accuracy/Error estimate = two-mesh adds it)";
  if (coarse) {
    estimate["refinement_ratio"] = refinement_ratio;
    const auto mesh = coarse->find("mesh");
    if (mesh != coarse->end() && mesh->contains("element_size_km"))
      estimate["coarse_element_size_km"] = (*mesh)["element_size_km"];
  }
  Json assumed = Json::object();
  for (const auto &[name, order] : {std::pair<std::string, double>{"onset", orders.onset},
                                    {"yield", orders.yield},
                                    {"collapse", orders.collapse}}) {
    const std::string key = "d_" + name + "_error_RM";
    const auto fine = located(summary, name);
    if (!fine) {
      summary[key] = Json();
      continue;
    }
    double error = fine->half_width;
    if (coarse) {
      const auto other = located(*coarse, name);
      estimate["d_" + name + "_coarse_RM"] = other ? Json(other->value) : Json();
      if (!other) {
        summary[key] = Json(); // found on one mesh only: no estimate
        continue;
      }
      error += std::abs(fine->value - other->value) / (std::pow(refinement_ratio, order) - 1);
      assumed[name] = order;
    }
    summary[key] = error;
  }
  if (coarse)
    estimate["assumed_orders"] = assumed;
  summary["error_estimate"] = estimate;
}

} // namespace roche::app
