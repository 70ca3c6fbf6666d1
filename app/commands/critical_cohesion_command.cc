// roche critical-cohesion <case.prm>: for each distance, the least bulk cohesion at which the FE
// body survives to it (collapse) and the least with no FE onset before it, beside the two
// closed-form bounds of the case's DEEVE: Holsapple's volume average C_avg(d) and the
// admissible-field bound C_adm(d) = (5/2) C_avg(d) (docs/theory.md#admissible-field-bound).
// The search is in app/critical_cohesion_search.h, the child runs in app/cohesion_trials.h.
#include "analytic/admissible_field_bound.h"
#include "analytic/holsapple.h"
#include "app/case_checks.h"
#include "app/case_parameters.h"
#include "app/case_setup.h"
#include "app/cohesion_trials.h"
#include "app/command.h"
#include "app/json.h"
#include "app/plotting.h"
#include "app/subprocess_runner.h"
#include "app/summaries/critical_cohesion_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace roche::app {

namespace {
/// `text` as a number, else an error naming `flag` (as typed: "--distances", "-j").
double parse_number(const std::string &flag, const std::string &text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception &) {
    used = 0;
  }
  if (used == 0 || text.find_first_not_of(" \t", used) != std::string::npos ||
      !std::isfinite(value))
    throw InputError(flag + ": '" + text + "' is not a number");
  return value;
}

std::vector<double> parse_distances(const std::string &text, double start_RM) {
  std::vector<double> d;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const double value = parse_number("--distances", item);
    if (!(value > 1.0 && value < start_RM))
      throw InputError("--distances: " + item +
                       " is not between 1 primary radius and the start distance " +
                       std::to_string(start_RM) + " (primary radii)");
    d.push_back(value);
  }
  if (d.empty())
    throw InputError("--distances needs at least one distance (primary radii)");
  std::sort(d.begin(), d.end(), std::greater<>());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

CohesionSearchSettings parse_settings(const CommandContext &context, const CaseSetup &setup) {
  CohesionSearchSettings s;
  if (context.has_option("tolerance"))
    s.absolute_tolerance_kPa = parse_number("--tolerance", context.options.at("tolerance"));
  if (context.has_option("relative-tolerance"))
    s.relative_tolerance =
        parse_number("--relative-tolerance", context.options.at("relative-tolerance")) / 100;
  if (!(s.absolute_tolerance_kPa > 0))
    throw InputError("--tolerance must be > 0 kPa");
  if (!(s.relative_tolerance >= 0 && s.relative_tolerance < 1))
    throw InputError("--relative-tolerance must be in [0, 100) %");
  // [C_avg, C_adm] brackets the collapse of a homogeneous ellipsoid (the case's DEEVE is then
  // the body); for any other body the ends are checked by runs before bisecting.
  s.analytic_bracket_rigorous = setup.system.shape.ellipsoid_semiaxes.has_value() &&
                                setup.loads.core == loads::LoadParameters::CoreKind::none;
  return s;
}

void print_rows(const std::vector<CriticalCohesionRow> &rows,
                const CohesionSearchSettings &settings) {
  std::cout << "\n   d [R1]   C_crit collapse [kPa] (bracket)      C_crit onset [kPa] (bracket)"
               "      Holsapple  admissible [kPa]\n";
  for (const auto &r : rows) {
    char line[240];
    std::snprintf(line, sizeof line,
                  "  %7.4f   %8.3f [%8.3f, %8.3f]   %8.3f [%8.3f, %8.3f]   %8.3f  %8.3f  %s%s\n",
                  r.distance_RM, r.collapse.upper_kPa, r.collapse.lower_kPa, r.collapse.upper_kPa,
                  r.onset.upper_kPa, r.onset.lower_kPa, r.onset.upper_kPa, r.average_kPa,
                  r.admissible_kPa, bracket_status(r.collapse, settings).c_str(),
                  bracket_status(r.onset, settings) == "converged"
                      ? ""
                      : (", onset " + bracket_status(r.onset, settings)).c_str());
    std::cout << line;
  }
}
} // namespace

class CriticalCohesionCommand : public Command {
public:
  std::string name() const override { return "critical-cohesion"; }
  std::string summary() const override {
    return "least bulk cohesion that survives each distance (FEM bisection vs Holsapple)";
  }
  std::string description() const override {
    return "For each distance of --distances (primary radii, default 2.3, 2.2, ..., 1.5) finds "
           "the least bulk cohesion (Material/Cohesion) with which the FE body survives from the "
           "start orbit to that distance (collapse), and the least with no FE onset before it, "
           "beside the closed-form bounds of the case's DEEVE: Holsapple's volume average and "
           "the admissible-field bound (5/2 of it), which bracket the collapse of an "
           "ellipsoid. Each trial is one `roche run` to the smallest distance (or its "
           "collapse), so it informs every distance; trials run -j at a time on one shared "
           "mesh, bisecting in log C from the analytic bracket (checked by runs first for a "
           "body that is not a homogeneous ellipsoid). A rerun reuses the finished trials in "
           "<output>/trials. Writes critical-cohesion.csv, .json and .png.";
  }
  std::vector<OptionSpec> options() const override {
    return {{"distances", "D1,D2,...", "distances [primary radii]"},
            {"tolerance", "KPA", "absolute bisection tolerance on cohesion [kPa] (default 0.05)"},
            {"relative-tolerance", "PCT",
             "relative bisection tolerance on cohesion [%] (default 2); the looser one stops"},
            {"j", "N", "trial runs at the same time (default 1)"}};
  }
  /// Finished trial runs are reused by the key of their inputs (docs/run.md).
  std::vector<std::string> reused_entries() const override { return {"trials"}; }
  void declare_parameters(dealii::ParameterHandler &prm) const override {
    declare_case_parameters(prm);
  }
  int run(const CommandContext &context) const override;
};

int CriticalCohesionCommand::run(const CommandContext &context) const {
  const CaseSetup setup = parse_case_setup(context);
  const auto &system = setup.system;
  const double R = system.primary.radius;
  const analytic::DruckerPragerCone cone{system.material.k_per_cohesion(),
                                         system.material.cone().s};
  if (!(cone.k_per_cohesion > 0))
    throw InputError("critical-cohesion needs a cohesion-based cone (not native k, s)");
  const std::vector<double> distances =
      context.has_option("distances")
          ? parse_distances(context.options.at("distances"), setup.orbit.start_distance)
          : std::vector<double>{2.3, 2.2, 2.1, 2.0, 1.9, 1.8, 1.7, 1.6, 1.5};
  const CohesionSearchSettings settings = parse_settings(context, setup);
  const unsigned jobs = parallel_jobs(context);

  std::vector<double> average, admissible;
  for (double d : distances) {
    average.push_back(analytic::critical_cohesion(system.ellipsoid, cone, d * R) / 1e3);
    admissible.push_back(analytic::admissible_critical_cohesion(system.ellipsoid, cone, d * R) /
                         1e3);
  }
  CohesionTrialRunner runner(context, distances.back(), jobs);
  std::vector<CohesionTrial> trials = runner.finished();
  if (!trials.empty())
    std::cout << "critical-cohesion: reusing " << trials.size() << " finished trial runs in "
              << runner.trials_folder().string() << std::endl;
  const auto rows = search_critical_cohesion(
      distances, average, admissible, settings, jobs, trials,
      [&](const std::vector<double> &C) { return runner.run(C); }, std::cout);
  print_rows(rows, settings);
  double wall = 0;
  for (const auto &t : trials)
    wall += t.wall_s;
  std::cout << "\n  " << trials.size() << " trial runs (" << runner.children_started()
            << " started by this invocation), " << std::lround(wall) << " s of run wall time"
            << std::endl;
  const auto csv = context.output_directory / "critical-cohesion.csv";
  write_file_atomically(csv, critical_cohesion_csv(rows, settings));
  write_json_file(context.output_directory / "critical-cohesion.json",
                  critical_cohesion_summary(settings, rows, trials, runner.children_started()));
  if (setup.output.plots)
    run_plot_script("critical_cohesion.py",
                    {csv.string(), (context.output_directory / "critical-cohesion.png").string(),
                     system.body.name});
  return 0;
}

ROCHE_REGISTER_COMMAND(CriticalCohesionCommand, "critical-cohesion");

} // namespace roche::app
