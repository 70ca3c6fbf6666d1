// roche critical-cohesion <case.prm>: for each distance, the least bulk cohesion at which the
// FEM body still has an equilibrium there (bisection on C, each trial a full `roche run` from
// the start orbit), beside Holsapple's volume-averaged C_crit(d).
#include "analytic/holsapple.h"
#include "app/case_parameters.h"
#include "app/case_setup.h"
#include "app/command.h"
#include "app/json.h"
#include "app/subprocess_runner.h"
#include "app/summaries/critical_cohesion_summary.h"
#include "app/summaries/run_outcome.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace roche::app {

namespace {
std::vector<double> parse_distances(const std::string &text) {
  std::vector<double> d;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      d.push_back(std::stod(item));
    } catch (const std::exception &) {
      throw InputError("--distances: '" + item + "' is not a number (primary radii)");
    }
  }
  if (d.empty())
    throw InputError("--distances needs at least one distance (primary radii)");
  return d;
}

/// Survival of each (d, C): a child `roche run` from the start orbit to d with cohesion C [kPa]
/// that finds no collapse (1) or collapses (0). A child that fails is an error.
std::vector<int> run_trials(const CommandContext &context,
                            const std::vector<std::pair<double, double>> &trials, unsigned jobs) {
  std::vector<ChildRun> children;
  for (const auto &[d, C] : trials) {
    char tag[64];
    std::snprintf(tag, sizeof tag, "d%.4f-C%.4f", d, C);
    const auto folder = context.output_directory / "trials" / tag;
    std::filesystem::create_directories(folder);
    ChildRun child;
    child.arguments = {"run",
                       "--output",
                       folder.string(),
                       "--set",
                       "Orbit/End distance (primary radii)=" + std::to_string(d),
                       "--set",
                       "Material/Cohesion (kPa)=" + std::to_string(C),
                       "--set",
                       "Output/Plots=false"};
    for (const auto &o : context.overrides)
      child.arguments.insert(child.arguments.end(), {"--set", o});
    child.arguments.push_back(std::filesystem::absolute(context.parameter_file).string());
    child.log = folder / "log.txt";
    children.push_back(child);
  }
  run_children(children, jobs);
  std::vector<int> survived;
  for (std::size_t i = 0; i < children.size(); ++i) {
    const auto folder = children[i].log.parent_path();
    if (children[i].exit_code != 0)
      throw ComputationError("trial run " + folder.string() +
                             " failed: " + last_line(children[i].log));
    survived.push_back(survived_without_collapse(read_json_file(folder / "summary.json")) ? 1 : 0);
  }
  return survived;
}
} // namespace

class CriticalCohesionCommand : public Command {
public:
  std::string name() const override { return "critical-cohesion"; }
  std::string summary() const override {
    return "least bulk cohesion that survives each distance (FEM bisection vs Holsapple)";
  }
  std::string description() const override {
    return "For each distance of --distances (primary radii, default 2.2, 2.0, 1.9, 1.8, 1.7), "
           "finds by "
           "bisection on Material/Cohesion the least bulk cohesion with which the FEM run from "
           "the start orbit reaches that distance without collapse. Each trial is a separate "
           "`roche run` (the mesh is cached and shared). Writes critical-cohesion.csv and .json "
           "with Holsapple's volume-averaged C_crit(d) beside it.";
  }
  std::vector<OptionSpec> options() const override {
    return {{"distances", "D1,D2,...", "distances [primary radii]"},
            {"tolerance", "KPA", "bisection tolerance on cohesion [kPa] (default 0.1)"},
            {"j", "N", "distances solved at the same time (default 1)"}};
  }
  void declare_parameters(dealii::ParameterHandler &prm) const override {
    declare_case_parameters(prm);
  }
  int run(const CommandContext &context) const override;
};

int CriticalCohesionCommand::run(const CommandContext &context) const {
  const CaseSetup setup = parse_case_setup(*context.parameters, context.case_directory);
  const auto &system = setup.system;
  const double R = system.primary.radius;
  const analytic::DruckerPragerCone cone{system.material.k_per_cohesion(),
                                         system.material.cone().s};
  if (!(cone.k_per_cohesion > 0))
    throw InputError("critical-cohesion needs a cohesion-based cone (not native k, s)");
  std::vector<double> distances = context.has_option("distances")
                                      ? parse_distances(context.options.at("distances"))
                                      : std::vector<double>{2.2, 2.0, 1.9, 1.8, 1.7};
  const double tolerance_kPa =
      context.has_option("tolerance") ? std::stod(context.options.at("tolerance")) : 0.1;
  if (!(tolerance_kPa > 0))
    throw InputError("--tolerance must be > 0 kPa");
  unsigned jobs = context.has_option("j") ? std::stoul(context.options.at("j")) : 1;

  auto trial_runs = [&](const std::vector<std::pair<double, double>> &trials) {
    return run_trials(context, trials, jobs);
  };

  // Bisection, all distances in lockstep so -j runs them together.
  const std::size_t n = distances.size();
  std::vector<double> lo(n, 0.0), hi(n), holsapple(n);
  for (std::size_t i = 0; i < n; ++i) {
    holsapple[i] = analytic::critical_cohesion(system.ellipsoid, cone, distances[i] * R) / 1e3;
    hi[i] = std::max(1.0, 2.0 * holsapple[i]);
  }
  std::vector<std::pair<double, double>> trials;
  for (std::size_t i = 0; i < n; ++i)
    trials.emplace_back(distances[i], 0.0);
  auto zero = trial_runs(trials);
  std::vector<bool> done(n);
  for (std::size_t i = 0; i < n; ++i)
    done[i] = zero[i] == 1, hi[i] = zero[i] ? 0.0 : hi[i];
  // Make sure hi survives (double it up to 10 times).
  for (int k = 0; k < 10; ++k) {
    trials.clear();
    std::vector<std::size_t> which;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i])
        trials.emplace_back(distances[i], hi[i]), which.push_back(i);
    if (trials.empty())
      break;
    const auto s = trial_runs(trials);
    bool all = true;
    for (std::size_t t = 0; t < which.size(); ++t)
      if (!s[t])
        lo[which[t]] = hi[which[t]], hi[which[t]] *= 2, all = false;
    if (all)
      break;
  }
  for (;;) {
    trials.clear();
    std::vector<std::size_t> which;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && hi[i] - lo[i] > tolerance_kPa)
        trials.emplace_back(distances[i], 0.5 * (lo[i] + hi[i])), which.push_back(i);
    if (trials.empty())
      break;
    const auto s = trial_runs(trials);
    for (std::size_t t = 0; t < which.size(); ++t)
      (s[t] ? hi : lo)[which[t]] = trials[t].second;
    std::cout << "  bisection: " << which.size() << " distances still open" << std::endl;
  }

  std::vector<CriticalCohesionRow> rows;
  std::cout << "\n   d [R1]   C_crit FEM [kPa]   (bracket)        Holsapple C_crit [kPa]\n";
  for (std::size_t i = 0; i < n; ++i) {
    char line[200];
    std::snprintf(line, sizeof line, "  %7.4f   %10.3f   [%7.3f, %7.3f]   %10.3f\n", distances[i],
                  hi[i], lo[i], hi[i], holsapple[i]);
    std::cout << line;
    rows.push_back({distances[i], lo[i], hi[i], holsapple[i]});
  }
  write_file_atomically(context.output_directory / "critical-cohesion.csv",
                        critical_cohesion_csv(rows));
  write_json_file(context.output_directory / "critical-cohesion.json",
                  critical_cohesion_summary(tolerance_kPa, rows));
  return 0;
}

ROCHE_REGISTER_COMMAND(CriticalCohesionCommand, "critical-cohesion");

} // namespace roche::app
