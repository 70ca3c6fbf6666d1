// roche run <case.prm>: the main job (design.md §1, §5). The analytic limits and the rigid-body
// lift-off of the real surface, then the elastic-plastic FE solve stepped inward from the start
// orbit: local failure onset, plastic-zone growth, the collapse bracket, failure maps.
#include "app/accuracy_target.h"
#include "app/analytic_report.h"
#include "app/case_parameters.h"
#include "app/case_system.h"
#include "app/command.h"
#include "app/finite_element_model.h"
#include "app/output_parameters.h"
#include "app/plotting.h"
#include "app/resume_key.h"
#include "app/run_checkpoint.h"
#include "app/run_outputs.h"
#include "loads/load_parameters.h"
#include "loads/surface_analysis.h"
#include "mesh/mesh_cache.h"
#include "solver/free_body_problem.h"
#include "solver/orbit_stepper.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

namespace roche::app {

namespace {

Json optional_RM(const std::optional<double> &d, double R) {
  return d ? Json(*d / R) : Json();
}

} // namespace

class RunCommand : public Command {
public:
  std::string name() const override { return "run"; }
  std::string summary() const override {
    return "the main job: step the orbit inward, find failure onset, collapse, failure maps";
  }
  std::string description() const override {
    return "Runs a case from its start orbit inward (Orbit section). First the analytic limits "
           "of its DEEVE (analytic.json) and the rigid-body lift-off distance d_lift of its real "
           "surface; then the elastic-plastic finite-element solve: the full load is ramped up "
           "at the start distance, and the orbit is stepped inward with adaptive steps, "
           "recording every step in steps.csv. Reports d_onset (the plastic volume fraction "
           "has grown by the onset threshold above its value after the ramp) and the collapse "
           "bracket d_collapse = [last converged, first failed] (Newton fails at the minimum "
           "step, or the incremental compliance diverges), writes fields (HDF5/XDMF) after the "
           "ramp, at onset and at the last converged step, failure maps (PNG) and summary.json. "
           "A killed run continues with --resume.";
  }
  std::vector<OptionSpec> options() const override {
    return {{"resume", "", "continue a killed run from its last checkpoint in the output folder"},
            resume_force_option()};
  }
  void declare_parameters(dealii::ParameterHandler &prm) const override {
    declare_case_parameters(prm);
  }
  int run(const CommandContext &context) const override;
};

int RunCommand::run(const CommandContext &context) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  std::ostream &out = std::cout;
  auto say = [&](const std::string &line) {
    if (root)
      out << line << std::endl;
  };
  auto &prm = *context.parameters;
  const auto &dir = context.output_directory;

  // Everything is parsed and checked before any work (bad input fails fast).
  const auto system = load_case_system(prm, context.case_directory);
  solver::OrbitParameters orbit;
  orbit.parse_parameters(prm);
  OutputParameters output;
  output.parse_parameters(prm);
  mesh::MeshParameters mesh_parameters;
  mesh_parameters.parse_parameters(prm);
  loads::LoadParameters load_parameters;
  load_parameters.parse_parameters(prm, context.case_directory);
  solver::SolverParameters solver_parameters;
  solver_parameters.parse_parameters(prm);
  // Accuracy/Distance tolerance (%) > 0 overrides mesh size, degree and collapse settings.
  AccuracyParameters accuracy;
  accuracy.parse_parameters(prm);
  const auto resolution =
      apply_accuracy_target(accuracy, system.shape, mesh_parameters, solver_parameters, orbit);
  const double R = system.primary.radius;
  const bool resume = context.has_option("resume");
  // The checkpoint set is checked against these inputs before anything is written.
  RunCheckpoint checkpoint(dir,
                           run_input_key(prm, mesh::mesh_cache_key(system.shape, mesh_parameters),
                                         solver_parameters.element_degree,
                                         mesh_parameters.element_size,
                                         dealii::Utilities::MPI::n_mpi_processes(comm)),
                           comm);
  if (resume && !std::filesystem::exists(checkpoint.stepper_file()))
    throw InputError("--resume: no checkpoint in " + dir.string() + " (" +
                     checkpoint.stepper_file().filename().string() + ")");
  solver::StepperState state;
  if (resume)
    state = checkpoint.open(context.has_option("force"));
  else
    checkpoint.start();

  say("roche run: case '" + context.case_name + "' -> " + dir.string() + "\n");
  if (resolution)
    say(resolution->describe() + "\n");

  // 1. Analytic references of the DEEVE.
  Json limits = analytic_limits(system, orbit);
  if (root) {
    print_analytic_table(system, limits, out);
    write_file_atomically(dir / "analytic.json", limits.dump());
    write_body_surface(system.shape.surface, dir / "body-surface.obj");
  }

  // 2. Self-gravity once per shape; rigid-body lift-off of the real surface.
  //    With a core: layered gravity and density, tide and rotation about the centre of mass.
  const CaseLoads case_loads = make_case_loads(system, load_parameters);
  const loads::SurfaceAnalysis surface(system.shape.surface, *case_loads.self_gravity,
                                       *case_loads.orbital_field, system.material.friction_angle);
  const auto lift =
      surface.lift_off(R + system.ellipsoid.a, 2.0 * orbit.start_distance * R, 1e-4 * R);
  {
    std::ostringstream s;
    s << "\n  rigid-body lift-off of the real surface d_lift = "
      << (lift.distance ? std::to_string(*lift.distance / R) + " R1" : lift.explanation());
    say(s.str());
  }

  // 3. Mesh and finite-element problem (set up once; self-gravity at quadrature points cached).
  const auto model =
      build_finite_element_model(system, mesh_parameters, solver_parameters, case_loads, dir, comm);
  const mesh::TetMesh &tet = model->mesh;
  solver::FreeBodyProblem &fe = *model->problem;
  const auto info = fe.info();
  say("  " + fe.describe());
  if (const std::string layered = describe_layered_body(case_loads, info); !layered.empty())
    say("  " + layered);
  say("  mesh: " + std::to_string(tet.n_cells()) + " tetrahedra, element size " +
      std::to_string(tet.report.element_size / 1e3) + " km; " + std::to_string(info.n_dofs) +
      " DOFs on " + std::to_string(info.n_processes) + " process(es)\n");

  // 4. The orbit stepper, writing as it goes.
  if (resume) {
    say("  resuming from the checkpoint at d = " + std::to_string(state.distance / R) + " R1");
    checkpoint.restore(fe);
    if (root)
      checkpoint.trim_steps_log(dir / "steps.csv", state.next_index);
  }
  StepsLog log(dir / "steps.csv", resume, root);
  const auto fields_dir = dir / "fields";
  if (root)
    std::filesystem::create_directories(fields_dir);
  bool ramp_written = resume, onset_written = resume && state.onset_distance.has_value();
  solver::OrbitStepper stepper(fe, orbit, R);
  state = stepper.run(
      [&](const solver::StepRecord &record, const solver::StepperState &s) {
        say(step_line(record, R));
        log.add(record, R);
        if (!record.accepted)
          return;
        if (!ramp_written && s.ramp_done) {
          fe.write_fields(fields_dir / "after-ramp", "after ramp");
          ramp_written = true;
        }
        if (!onset_written && s.onset_distance) {
          fe.write_fields(fields_dir / "onset", "onset");
          write_quadrature_points(fe, dir / "failure-map-onset.csv");
          onset_written = true;
        }
        checkpoint.save(fe, s);
      },
      state);
  if (!ramp_written && state.ramp_done)
    fe.write_fields(fields_dir / "after-ramp", "after ramp");
  // The committed state is the last converged one (rejected trials were rolled back).
  fe.rollback();
  fe.write_fields(fields_dir / "last-converged", "last converged");
  write_quadrature_points(fe, dir / "failure-map-collapse.csv");
  checkpoint.save(fe, state);

  // 5. Summary.
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  Json summary = Json::object();
  summary["case"] = context.case_name;
  summary["body"] = system.body.name;
  summary["primary"] = system.primary.name;
  summary["material"] = system.material.describe();
  summary["dp_matching"] = materials::to_string(system.material.matching);
  summary["d_onset_RM"] = optional_RM(state.onset_distance, R);
  summary["d_onset_bracket_RM"] =
      state.onset_distance
          ? Json(std::vector<double>{*state.onset_upper_bound / R, *state.onset_distance / R})
          : Json();
  summary["onset_threshold"] = orbit.onset_threshold;
  summary["plastic_volume_fraction_after_ramp"] = state.fp_after_ramp;
  if (state.first_failed) {
    Json bracket = Json::array();
    bracket.push_back(optional_RM(state.last_converged, R));
    bracket.push_back(*state.first_failed / R);
    summary["d_collapse_RM"] = bracket;
  } else {
    summary["d_collapse_RM"] = Json();
  }
  summary["collapse_criterion"] = state.collapse_criterion;
  summary["collapse_tolerance_RM"] = orbit.minimum_step;
  for (const char *key : {"d_strip_RM", "d_disrupt_RM", "d_rrl_RM", "d_rrl_rotating_RM", "d_frl_RM",
                          "d_strip_full_RM"})
    summary[key] = *limits.find(key);
  summary["d_lift_RM"] = optional_RM(lift.distance, R);
  summary["d_lift_status"] = lift.explanation();
  summary["lift_point_body_km"] =
      std::vector<double>{lift.point[0] / 1e3, lift.point[1] / 1e3, lift.point[2] / 1e3};
  summary["start_distance_RM"] = orbit.start_distance;
  summary["end_distance_RM"] = orbit.end_distance;
  Json solver_json = Json::object();
  solver_json["description"] = fe.describe();
  solver_json["settings"] = solver_parameters.describe();
  solver_json["element_degree"] = solver_parameters.element_degree;
  solver_json["linear_solver"] = info.linear_solver;
  solver_json["n_processes"] = info.n_processes;
  summary["solver"] = solver_json;
  Json mesh_json = Json::object();
  mesh_json["n_cells"] = static_cast<unsigned long>(tet.n_cells());
  mesh_json["element_size_km"] = tet.report.element_size / 1e3;
  mesh_json["n_dofs"] = info.n_dofs;
  mesh_json["mesh_volume_km3"] = info.volume / 1e9;
  mesh_json["shape_volume_km3"] = system.shape.volume() / 1e9;
  // Density used on the discrete geometry / the body's density (Mesh/Mass correction).
  mesh_json["density_scale"] = info.density_scale;
  mesh_json["mass_kg"] = info.mass;
  mesh_json["centre_of_mass_km"] = std::vector<double>{
      info.centre_of_mass[0] / 1e3, info.centre_of_mass[1] / 1e3, info.centre_of_mass[2] / 1e3};
  summary["mesh"] = mesh_json;
  if (resolution) {
    Json target = Json::object();
    target["distance_tolerance_percent"] = 100 * resolution->tolerance;
    target["element_degree"] = resolution->degree;
    target["element_size_km"] = resolution->element_size / 1e3;
    target["elements_across"] = resolution->elements_across;
    target["predicted_dofs"] = resolution->predicted_dofs;
    target["predicted_discretisation_error_percent"] = 100 * resolution->discretisation_error;
    target["collapse_tolerance_RM"] = resolution->collapse_tolerance;
    target["compliance_divergence_factor"] = resolution->compliance_divergence;
    target["compliance_bias_percent"] = 100 * resolution->compliance_bias;
    target["choice"] = resolution->describe();
    summary["accuracy_target"] = target;
  } else {
    summary["accuracy_target"] = Json();
  }
  summary["n_attempts"] = state.next_index;
  summary["wall_s"] = wall;
  if (root) {
    write_file_atomically(dir / "summary.json", summary.dump());
    out << "\n"
        << (state.onset_distance
                ? "d_onset   = " + std::to_string(*state.onset_distance / R) + " R1"
                : std::string("d_onset   : none (f_p never grew by the threshold)"))
        << "\nd_collapse: "
        << (state.first_failed
                ? "[" + (state.last_converged ? std::to_string(*state.last_converged / R) : "-") +
                      ", " + std::to_string(*state.first_failed / R) + "] R1"
                : std::string("none above the end distance"))
        << " (" << state.collapse_criterion << ")\n"
        << "wall time " << wall << " s; wrote " << (dir / "summary.json").string() << "\n";
  }

  // 6. Pictures (the numbers are on disk already).
  if (output.plots && root) {
    run_plot_script("run_history.py",
                    {(dir / "steps.csv").string(), (dir / "summary.json").string(),
                     (dir / "failure-history.png").string()});
    const std::string half_width = std::to_string(0.6 * tet.report.element_size / 1e3);
    if (std::filesystem::exists(dir / "failure-map-onset.csv"))
      run_plot_script("failure_map.py", {(dir / "failure-map-onset.csv").string(),
                                         (dir / "failure-map-onset.png").string(),
                                         system.body.name + " at failure onset, d = " +
                                             std::to_string(*state.onset_distance / R) + " R1",
                                         half_width, (dir / "body-surface.obj").string()});
    run_plot_script(
        "failure_map.py",
        {(dir / "failure-map-collapse.csv").string(), (dir / "failure-map-collapse.png").string(),
         system.body.name +
             " at the last converged distance d = " + std::to_string(state.distance / R) + " R1 (" +
             (state.first_failed ? "collapse next" : "end of run") + ")",
         half_width, (dir / "body-surface.obj").string()});
    out << "wrote failure-history.png and failure maps in " << dir.string() << "\n";
  }
  return 0;
}

ROCHE_REGISTER_COMMAND(RunCommand, "run");

} // namespace roche::app
