#include "app/analytic_report.h"

#include "analytic/admissible_field_bound.h"
#include "analytic/elastic_first_yield.h"
#include "analytic/holsapple.h"
#include "analytic/roche_limits.h"
#include "analytic/shape_integrals.h"
#include "base/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace roche::app {

namespace {
/// Smallest and largest distances searched for d_disrupt, in primary radii: from the primary's
/// surface (plus the body) to far beyond any tidal effect.
constexpr double disrupt_search_max_RM = 100.0;
} // namespace

Json analytic_limits(const CaseSystem &system, const solver::OrbitParameters &orbit) {
  const auto &s = system.ellipsoid;
  const double R = s.primary_radius;
  const auto A = analytic::shape_integrals(s.a, s.b, s.c);
  const analytic::DruckerPragerCone cone{system.material.k_per_cohesion(),
                                         system.material.cone().s};
  // A native cone has no cohesion: express its k as an equivalent through k_per_cohesion = 1.
  const bool native = system.material.matching == materials::ConeMatching::native;
  const analytic::DruckerPragerCone search_cone =
      native ? analytic::DruckerPragerCone{1.0, cone.s} : cone;
  const double strength = native ? system.material.native_k : system.material.cohesion;

  Json j = Json::object();
  j["d_rrl_RM"] = analytic::rigid_roche_limit(s) / R;
  j["d_rrl_rotating_RM"] = analytic::rigid_roche_limit_rotating(s) / R;
  j["d_frl_RM"] = analytic::fluid_roche_limit(s) / R;
  j["d_strip_RM"] = analytic::strip_distance(s) / R;
  analytic::DisruptionDistance disrupt;
  try {
    j["d_strip_full_RM"] = analytic::strip_distance_full(s) / R;
    disrupt =
        analytic::disruption_distance(s, search_cone, strength, R + s.a, disrupt_search_max_RM * R);
  } catch (const InputError &error) {
    // Only a body and primary far outside the plausible ranges (allowed by --force) leave the
    // searches no range: name the parameters that did it.
    char values[200];
    std::snprintf(values, sizeof values,
                  "Body/Density (kg m-3) = %.4g, Primary/GM (m3 s-2) = %.4g, Primary/Radius (km) "
                  "= %.4g",
                  s.density, s.primary_GM, R / 1e3);
    throw InputError(std::string("the analytic limits have no distance range to search with ") +
                     values + " (" + error.what() + ")");
  }
  j["d_disrupt_RM"] = disrupt.distance ? Json(*disrupt.distance / R) : Json();
  std::string status = disrupt.explanation();
  if (!disrupt.distance) {
    char range[96];
    std::snprintf(range, sizeof range, " (searched d = %.4g to %.4g R1)", disrupt.search_min / R,
                  disrupt.search_max / R);
    status += range;
  }
  j["d_disrupt_status"] = status;
  // The limit-analysis bracket of the ellipsoid's collapse (docs/theory.md#admissible-field-bound):
  // the volume-averaged distance is d_disrupt itself, the admissible-field bound its (5/2) twin.
  j["d_bound_average_RM"] = j["d_disrupt_RM"];
  const auto admissible = analytic::admissible_bound_distance(s, search_cone, strength, R + s.a,
                                                              disrupt_search_max_RM * R);
  j["d_bound_admissible_RM"] = admissible.distance ? Json(*admissible.distance / R) : Json();
  j["d_bound_admissible_status"] = admissible.explanation();
  // The exact elastic field is statically admissible too, so its first yield is both the
  // closed-form first yield of a cohesive ellipsoid and a second safe bound on its collapse
  // (docs/theory.md#d-yield-elastic).
  const auto first_yield = analytic::elastic_first_yield(
      s, search_cone, strength, system.material.youngs_modulus, system.material.poisson_ratio,
      R + s.a, disrupt_search_max_RM * R);
  const auto &fy = first_yield.search;
  j["d_yield_elastic_RM"] = fy.distance ? Json(*fy.distance / R) : Json();
  j["d_yield_elastic_status"] = fy.explanation();
  j["yield_elastic_point_km"] =
      fy.distance
          ? Json(std::array<double, 3>{first_yield.point[0] / 1e3, first_yield.point[1] / 1e3,
                                       first_yield.point[2] / 1e3})
          : Json();
  j["elastic_utilisation_far_RM"] = disrupt_search_max_RM;
  j["elastic_utilisation_far"] = first_yield.utilisation_at_start;
  j["deeve_km"] = std::array<double, 3>{s.a / 1e3, s.b / 1e3, s.c / 1e3};
  j["deeve_source"] = system.deeve_source;
  j["A"] = A;

  Json ccrit = Json::array();
  if (!native) {
    const int n = static_cast<int>(
        std::floor((orbit.start_distance - orbit.end_distance) / orbit.step + 1e-9));
    for (int i = 0; i <= n; ++i) {
      const double d = orbit.start_distance - i * orbit.step;
      Json row = Json::object();
      row["d_RM"] = d;
      row["C_crit_kPa"] = analytic::critical_cohesion(s, cone, d * R) / 1e3;
      row["C_crit_admissible_kPa"] = analytic::admissible_critical_cohesion(s, cone, d * R) / 1e3;
      ccrit.push_back(row);
    }
  }
  j["critical_cohesion"] = ccrit;

  Json inputs = Json::object();
  inputs["primary"] = system.primary.name;
  inputs["primary_GM_m3_s2"] = s.primary_GM;
  inputs["primary_radius_km"] = R / 1e3;
  inputs["primary_density_kg_m3"] = s.primary_density();
  inputs["body"] = system.body.name;
  inputs["density_kg_m3"] = s.density;
  inputs["volume_km3"] = system.shape.volume() / 1e9;
  inputs["cohesion_kPa"] = system.material.cohesion / 1e3;
  inputs["friction_angle_deg"] = system.material.friction_angle * 180 / M_PI;
  inputs["dp_matching"] = materials::to_string(system.material.matching);
  inputs["dp_k_kPa"] = system.material.cone().k / 1e3;
  inputs["dp_s"] = cone.s;
  j["inputs"] = inputs;
  return j;
}

namespace {
std::string fmt(const char *format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
} // namespace

void print_analytic_table(const CaseSystem &system, const Json &limits, std::ostream &out) {
  const auto &s = system.ellipsoid;
  const double R = s.primary_radius / 1e3;
  const auto A = analytic::shape_integrals(s.a, s.b, s.c);
  const auto cone = system.material.cone();
  out << "Analytic limits: " << system.body.name << " around " << system.primary.name << "\n"
      << "  primary   R1 = " << fmt("%.1f", R) << " km, rho1 = " << fmt("%.0f", s.primary_density())
      << " kg/m^3\n"
      << "  body      rho2 = " << fmt("%.0f", s.density) << " kg/m^3, volume "
      << fmt("%.0f", system.shape.volume() / 1e9) << " km^3\n"
      << "  ellipsoid a, b, c = " << fmt("%.3f", s.a / 1e3) << ", " << fmt("%.3f", s.b / 1e3)
      << ", " << fmt("%.3f", s.c / 1e3) << " km (" << system.deeve_source << ")\n"
      << "  shape     A_x, A_y, A_z = " << fmt("%.6f", A[0]) << ", " << fmt("%.6f", A[1]) << ", "
      << fmt("%.6f", A[2]) << "\n"
      << "  material  C = " << fmt("%g", system.material.cohesion / 1e3)
      << " kPa, phi = " << fmt("%g", system.material.friction_angle * 180 / M_PI) << " deg, "
      << materials::to_string(system.material.matching)
      << " cone (k = " << fmt("%.4g", cone.k / 1e3) << " kPa, s = " << fmt("%.4f", cone.s)
      << ")\n\n";
  struct Row {
    const char *label;
    const char *key;
  };
  const Row rows[] = {
      {"classic rigid Roche limit (2 rho1/rho2)^(1/3) R1", "d_rrl_RM"},
      {"rigid limit with rotation (3 rho1/rho2)^(1/3) R1", "d_rrl_rotating_RM"},
      {"fluid Roche limit 2.455 (rho1/rho2)^(1/3) R1", "d_frl_RM"},
      {"d_strip, second-order rigid limit (paper Eq. 16)", "d_strip_RM"},
      {"d_strip, full balance before expansion (paper Eq. 12)", "d_strip_full_RM"},
      {"d_disrupt, Holsapple volume-averaged DP", "d_disrupt_RM"},
      {"d_bound_average: no equilibrium closer (= d_disrupt)", "d_bound_average_RM"},
      {"d_bound_admissible: safe farther out (5/2 sigma_bar)", "d_bound_admissible_RM"},
      {"d_yield_elastic: exact elastic field first at yield", "d_yield_elastic_RM"}};
  std::size_t width = 0;
  for (const auto &row : rows)
    width = std::max(width, std::string(row.label).size());
  out << "  " << std::string(width, ' ') << "   d [R1]     d [km]\n";
  for (const auto &row : rows) {
    const auto value = limits.find(row.key);
    out << "  " << row.label << std::string(width - std::string(row.label).size(), ' ');
    if (value == limits.end() || !value->is_number())
      out << "   none\n";
    else
      out << fmt("%9.4f", value->get<double>()) << fmt("%11.0f", value->get<double>() * R) << "\n";
  }
  const auto d_disrupt = limits.find("d_disrupt_RM");
  const auto status = limits.find("d_disrupt_status");
  if (d_disrupt != limits.end() && d_disrupt->is_null() && status != limits.end() &&
      status->is_string())
    out << "  d_disrupt: " << status->get<std::string>() << "\n";
  const auto d_admissible = limits.find("d_bound_admissible_RM");
  const auto admissible_status = limits.find("d_bound_admissible_status");
  if (d_admissible != limits.end() && d_admissible->is_null() &&
      admissible_status != limits.end() && admissible_status->is_string())
    out << "  d_bound_admissible: " << admissible_status->get<std::string>() << "\n";
  const auto d_elastic = limits.find("d_yield_elastic_RM");
  const auto elastic_status = limits.find("d_yield_elastic_status");
  if (d_elastic != limits.end() && d_elastic->is_null() && elastic_status != limits.end() &&
      elastic_status->is_string())
    out << "  d_yield_elastic: " << elastic_status->get<std::string>() << "\n";
  // The bracket is a theorem for the homogeneous ellipsoid only
  // (docs/theory.md#limit-analysis-bracket).
  if (system.shape.ellipsoid_semiaxes)
    out << "  collapse bracket (ellipsoid, quadrupole tide, associated flow): d_bound_average <= "
           "d_collapse <= min(d_bound_admissible, d_yield_elastic)\n"
           "  d_yield_elastic: where a cohesive ellipsoid's FE first yield (skin depth 0) "
           "converges\n";
  else
    out << "  d_bound_*: the collapse bracket of the DEEVE (quadrupole tide, associated flow), not "
           "a bound for this shape\n";
}

} // namespace roche::app
