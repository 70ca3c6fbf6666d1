#include "app/summaries/solve_summary.h"

#include "app/summaries/run_summary.h"

#include <vector>

namespace roche::app {

namespace {

Json history_json(const solver::SolveResult &r) {
  Json h = Json::array();
  for (const auto &it : r.history) {
    Json j = Json::object();
    j["iteration"] = it.iteration;
    j["relative_residual"] = it.relative_residual;
    j["step_length"] = it.step_length;
    j["increment_m"] = it.increment;
    j["linear_iterations"] = it.linear_iterations;
    j["tangent_reused"] = it.tangent_reused;
    h.push_back(j);
  }
  return h;
}

Json load_balance_json(const solver::SolveResult &last) {
  Json balance = Json::object();
  balance["net_force_N"] = last.load_balance.net_force;
  balance["net_torque_Nm"] = last.load_balance.net_torque;
  balance["removed_force_fraction"] = last.load_balance.removed_force_fraction;
  balance["removed_torque_fraction"] = last.load_balance.removed_torque_fraction;
  balance["residual_force_N"] = last.load_balance.residual_force;
  balance["residual_torque_Nm"] = last.load_balance.residual_torque;
  return balance;
}

} // namespace

Json ramp_step_json(double load_factor, const solver::SolveResult &r) {
  Json s = Json::object();
  s["load_factor"] = load_factor;
  s["converged"] = r.converged;
  s["newton_iterations"] = r.newton_iterations;
  s["final_relative_residual"] = r.final_residual;
  s["failure_reason"] = r.failure_reason;
  return s;
}

Json solve_summary(const SolveRecord &r) {
  const auto &ramp = *r.ramp;
  const auto &last = ramp.last;
  const auto &info = *r.info;
  Json j = Json::object();
  j["case"] = r.case_name;
  j["distance_RM"] = r.distance_RM;
  j["distance_m"] = r.distance_m;
  j["converged"] = ramp.reached;
  j["load_factor_reached"] = ramp.load_factor;
  j["failure"] = ramp.failure;
  j["ramp"] = ramp.steps;
  j["newton_history_last_step"] = history_json(last);
  j["plastic_volume_fraction"] = last.plastic_volume_fraction;
  j["yielded_volume_fraction"] = last.yielded_volume_fraction;
  j["max_utilisation"] = last.max_utilisation;
  j["mean_utilisation"] = last.mean_utilisation;
  j["max_displacement_m"] = last.max_displacement;
  j["mean_displacement_m"] = last.displacement_norm;
  j["max_accumulated_plastic_strain"] = last.max_accumulated_plastic_strain;
  j["load_balance"] = load_balance_json(last);
  j["material"] = r.material;
  j["solver"] = r.solver->describe();
  j["linear_solver_used"] = last.linear_solver;
  j["element_degree"] = info.degree;
  j["mapping"] = info.mapping;
  j["n_cells"] = info.n_cells;
  j["n_dofs"] = info.n_dofs;
  j["n_processes"] = info.n_processes;
  j["mesh_volume_m3"] = info.volume;
  j["mass_kg"] = info.mass;
  j["density_scale"] = info.density_scale;
  j["centre_of_mass_km"] = std::vector<double>{
      info.centre_of_mass[0] / 1e3, info.centre_of_mass[1] / 1e3, info.centre_of_mass[2] / 1e3};
  j["setup_seconds"] = info.setup_time;
  j["wall_seconds"] = r.wall_seconds;
  j["fields"] = r.fields;
  // Last, so the keys before it read as they always have; null when the target is off.
  j["accuracy_target"] = accuracy_target_json(*r.resolution);
  return j;
}

} // namespace roche::app
