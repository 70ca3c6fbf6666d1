// roche solve <case.prm> --distance 2.2: the free-body elastic-plastic equilibrium at one orbital
// distance (issue 6, docs/solver.md). Ramps the full load at that distance in increments
// (Orbit/Ramp increments, halved on failure), writes the fields and solve-summary.json.
#include "app/case_parameters.h"
#include "app/case_system.h"
#include "app/command.h"
#include "app/finite_element_model.h"
#include "app/json.h"
#include "base/errors.h"
#include "loads/load_parameters.h"
#include "materials/make_stress_update.h"
#include "mesh/mesh_parameters.h"
#include "solver/free_body_problem.h"
#include "solver/load_ramp.h"
#include "solver/orbit_parameters.h"
#include "solver/solver_parameters.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace roche::app {

namespace {

double parse_distance(const std::string &text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception &) {
    used = 0;
  }
  if (used != text.size() || !(v > 0))
    throw InputError("--distance must be a positive distance in primary radii (got '" + text +
                     "')");
  return v;
}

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

} // namespace

class SolveCommand : public Command {
public:
  std::string name() const override { return "solve"; }
  std::string summary() const override {
    return "elastic-plastic equilibrium of the free body at one orbital distance";
  }
  std::string description() const override {
    return "Meshes the case's body (Mesh section, cached), sets up the free-body finite-element "
           "problem (Solver section: P2 or P1 tetrahedra, no supports, the six rigid modes "
           "removed through the null space), and ramps self-gravity + tide + rotation at the "
           "distance given by --distance (primary radii; default Orbit/Start distance) from "
           "zero stress in Orbit/Ramp increments, halving an increment whose Newton solve "
           "fails. Writes the fields (displacement, stress, I1, sqrt(J2), utilisation, plastic "
           "strain, yield flag, body force) as fields/solve-<d>.xdmf/.h5 (and/or .pvtu, "
           "Solver/Output format) and solve-summary.json (convergence, Newton history, plastic "
           "volume fraction, utilisation, displacement, load balance, timings). Exit code 3 if "
           "the full load cannot be reached (no quasi-static equilibrium).";
  }
  std::vector<OptionSpec> options() const override {
    return {{"distance", "D", "orbital distance [primary radii]; default Orbit/Start distance"}};
  }
  void declare_parameters(dealii::ParameterHandler &prm) const override {
    declare_case_parameters(prm);
  }
  int run(const CommandContext &context) const override;
};

int SolveCommand::run(const CommandContext &context) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  auto say = [&](const std::string &line) {
    if (root)
      std::cout << line << std::endl;
  };
  auto &prm = *context.parameters;
  const auto &dir = context.output_directory;

  // Everything parsed and checked before any work.
  const auto system = load_case_system(prm, context.case_directory);
  solver::OrbitParameters orbit;
  orbit.parse_parameters(prm);
  mesh::MeshParameters mesh_parameters;
  mesh_parameters.parse_parameters(prm);
  loads::LoadParameters load_parameters;
  load_parameters.parse_parameters(prm, context.case_directory);
  solver::SolverParameters solver_parameters;
  solver_parameters.parse_parameters(prm);
  const double R = system.primary.radius;
  const double d_RM = context.has_option("distance")
                          ? parse_distance(context.options.at("distance"))
                          : orbit.start_distance;
  const double d = d_RM * R;

  say("roche solve: case '" + context.case_name + "' at d = " + std::to_string(d_RM) + " R1 (" +
      std::to_string(d / 1e3) + " km) -> " + dir.string());

  // Loads: self-gravity once (evaluated at the quadrature points by the problem), orbital field.
  // With a core: layered gravity and density, tide and rotation about the centre of mass.
  const CaseLoads case_loads = make_case_loads(system, load_parameters);

  // Mesh (cached, the same on every process) and the finite-element problem.
  const auto model =
      build_finite_element_model(system, mesh_parameters, solver_parameters, case_loads, dir, comm);
  const mesh::TetMesh &tet = model->mesh;
  solver::FreeBodyProblem &problem = *model->problem;
  const auto info = problem.info();
  say("  " + problem.describe());
  if (const std::string layered = describe_layered_body(case_loads, info); !layered.empty())
    say("  " + layered);
  say("  mesh: " + std::to_string(tet.n_cells()) + " tetrahedra (element size " +
      std::to_string(tet.report.element_size / 1e3) + " km, " + tet.report.geometry +
      " geometry); setup " + std::to_string(info.setup_time) + " s");

  // Ramp from zero stress; halve the increment on failure.
  Json steps = Json::array();
  solver::SolveResult last, last_failed;
  const solver::LoadRampResult ramp = solver::ramp_load(
      problem, d, solver::LoadRampSettings::to_full_load(orbit.ramp_increments),
      [&](double next, const solver::StepResult &) {
        const solver::SolveResult &r = problem.last_solve();
        std::ostringstream line;
        line << "  load " << next << ": " << (r.converged ? "converged" : "FAILED") << " in "
             << r.newton_iterations << " Newton iterations (" << r.linear_iterations << " "
             << r.linear_solver << " iterations, relative residual " << r.final_residual
             << "), f_p " << r.plastic_volume_fraction << ", max utilisation " << r.max_utilisation
             << ", max |u| " << r.max_displacement << " m" << (r.converged ? "" : ": ")
             << r.failure_reason;
        say(line.str());
        Json s = Json::object();
        s["load_factor"] = next;
        s["converged"] = r.converged;
        s["newton_iterations"] = r.newton_iterations;
        s["final_relative_residual"] = r.final_residual;
        s["failure_reason"] = r.failure_reason;
        steps.push_back(s);
        (r.converged ? last : last_failed) = r;
      });
  const bool reached = ramp.reached();
  const double factor = ramp.load_factor;
  std::string failure;
  if (!reached) {
    failure = "no equilibrium at d = " + std::to_string(d_RM) +
              " R1: the load ramp failed at load factor " +
              std::to_string(ramp.failed_load_factor) + " (" + last_failed.failure_reason + ")";
    last = last_failed;
  }

  // Fields of the last converged state.
  char tag[32];
  std::snprintf(tag, sizeof tag, "solve-%.3f", d_RM);
  problem.rollback(); // the committed state (a no-op after a converged step)
  const auto fields_dir = dir / "fields";
  problem.write_fields(fields_dir, tag, solver_parameters.output_format);

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (root) {
    Json j = Json::object();
    j["case"] = context.case_name;
    j["distance_RM"] = d_RM;
    j["distance_m"] = d;
    j["converged"] = reached;
    j["load_factor_reached"] = factor;
    j["failure"] = failure;
    j["ramp"] = steps;
    j["newton_history_last_step"] = history_json(last);
    j["plastic_volume_fraction"] = last.plastic_volume_fraction;
    j["yielded_volume_fraction"] = last.yielded_volume_fraction;
    j["max_utilisation"] = last.max_utilisation;
    j["mean_utilisation"] = last.mean_utilisation;
    j["max_displacement_m"] = last.max_displacement;
    j["mean_displacement_m"] = last.displacement_norm;
    j["max_accumulated_plastic_strain"] = last.max_accumulated_plastic_strain;
    Json balance = Json::object();
    balance["net_force_N"] = last.load_balance.net_force;
    balance["net_torque_Nm"] = last.load_balance.net_torque;
    balance["removed_force_fraction"] = last.load_balance.removed_force_fraction;
    balance["removed_torque_fraction"] = last.load_balance.removed_torque_fraction;
    balance["residual_force_N"] = last.load_balance.residual_force;
    balance["residual_torque_Nm"] = last.load_balance.residual_torque;
    j["load_balance"] = balance;
    j["material"] = materials::make_stress_update(system.material)->describe();
    j["solver"] = solver_parameters.describe();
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
    j["wall_seconds"] = wall;
    j["fields"] = solver_parameters.output_format == solver::OutputFormat::none
                      ? std::string()
                      : (std::filesystem::path("fields") / tag).string();
    write_file_atomically(dir / "solve-summary.json", j.dump());
  }
  if (root) {
    std::cout << "  timing:\n";
  }
  problem.print_timing(std::cout);
  say("  wrote " + (dir / "solve-summary.json").string() + " (" + std::to_string(wall) + " s)");
  if (!reached)
    throw ComputationError(failure);
  return 0;
}

ROCHE_REGISTER_COMMAND(SolveCommand, "solve");

} // namespace roche::app
