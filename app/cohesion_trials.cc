#include "app/cohesion_trials.h"

#include "app/resume_key.h"
#include "app/subprocess_runner.h"
#include "base/errors.h"

#include <cstdio>
#include <limits>

namespace roche::app {

namespace {
std::string kPa_text(double kPa) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", kPa);
  return text;
}
} // namespace

CohesionTrialRunner::CohesionTrialRunner(const CommandContext &context, double end_RM,
                                         unsigned jobs)
    : context_(context)
    , end_RM_(end_RM)
    , jobs_(jobs) {
  // Every input but the two each trial sets and the Output section, the end distance, the code:
  // a trial folder made from other inputs is not reused.
  key_ = case_input_key(*context.parameters, {"Output", "Material/Cohesion (kPa)",
                                              "Orbit/End distance (primary radii)"}) +
         "trial end distance = " + kPa_text(end_RM) + "\n" + code_version();
}

std::filesystem::path CohesionTrialRunner::trials_folder() const {
  return context_.output_directory / "trials";
}

std::filesystem::path CohesionTrialRunner::folder_of(const std::filesystem::path &trials_folder,
                                                     double kPa) {
  return trials_folder / ("C" + kPa_text(kPa) + "kPa");
}

std::vector<std::string>
CohesionTrialRunner::child_arguments(double kPa, const std::filesystem::path &folder) const {
  std::vector<std::string> a = {"run",
                                "--output",
                                folder.string(),
                                "--set",
                                "Orbit/End distance (primary radii)=" + kPa_text(end_RM_),
                                "--set",
                                "Output/Plots=false"};
  for (const auto &o : context_.overrides)
    a.insert(a.end(), {"--set", o});
  // Last, so that no --set of the command line overrides the trial's cohesion.
  a.insert(a.end(), {"--set", "Material/Cohesion (kPa)=" + kPa_text(kPa)});
  a.push_back(std::filesystem::absolute(context_.parameter_file).string());
  return a;
}

void CohesionTrialRunner::prepare_shared_mesh() {
  if (mesh_ready_)
    return;
  // One `roche mesh` builds the mesh every trial then loads from the cache: the trials differ
  // only in cohesion, and one mesh keeps them comparable (gmsh is not reproducible bit for bit
  // from process to process, docs/mesh.md).
  std::filesystem::create_directories(trials_folder());
  ChildRun mesh;
  // --overwrite: each search meshes again into the same folder (and its mesh cache).
  mesh.arguments = {"mesh",  "--overwrite",       "--output", (trials_folder() / "mesh").string(),
                    "--set", "Output/Plots=false"};
  for (const auto &o : context_.overrides)
    mesh.arguments.insert(mesh.arguments.end(), {"--set", o});
  mesh.arguments.push_back(std::filesystem::absolute(context_.parameter_file).string());
  std::filesystem::create_directories(trials_folder() / "mesh");
  mesh.log = trials_folder() / "mesh" / "log.txt";
  std::vector<ChildRun> children = {mesh};
  run_children(children, 1);
  if (children.front().exit_code != 0)
    throw ComputationError("critical-cohesion: meshing the case failed: " +
                           last_line(children.front().log));
  mesh_ready_ = true;
}

CohesionTrial CohesionTrialRunner::read_trial(const std::filesystem::path &folder,
                                              double kPa) const {
  const Json summary = read_json_file(folder / "summary.json");
  if (!summary.is_object() || !summary.contains("d_collapse_RM"))
    throw ComputationError("trial run " + folder.string() + " left no summary of `roche run`");
  CohesionTrial t;
  t.cohesion_kPa = kPa;
  t.end_RM = end_RM_;
  if (const auto collapse = find_bracket(summary, "d_collapse_RM"))
    // No converged distance at all (collapse in the ramp): it survives no distance.
    t.collapse_RM = collapse->first ? *collapse->first : std::numeric_limits<double>::infinity();
  const auto onset = summary.find("d_onset_RM");
  if (onset != summary.end() && onset->is_number())
    t.onset_RM = onset->get<double>();
  t.wall_s = find_number(summary, "wall_s").value_or(0.0);
  return t;
}

std::vector<CohesionTrial> CohesionTrialRunner::finished() const {
  std::vector<CohesionTrial> trials;
  if (!std::filesystem::is_directory(trials_folder()))
    return trials;
  for (const auto &entry : std::filesystem::directory_iterator(trials_folder())) {
    const Json record = read_json_file(entry.path() / "trial.json");
    if (!record.is_object() || record.value("key", std::string()) != key_)
      continue;
    trials.push_back(read_trial(entry.path(), record.at("cohesion_kPa").get<double>()));
  }
  return trials;
}

std::vector<CohesionTrial> CohesionTrialRunner::run(const std::vector<double> &cohesions_kPa) {
  prepare_shared_mesh();
  const auto shared_cache = std::filesystem::absolute(trials_folder() / "mesh" / "mesh-cache");
  std::vector<ChildRun> children;
  for (double kPa : cohesions_kPa) {
    const auto folder = folder_of(trials_folder(), kPa);
    // A folder left by an interrupted or different trial is started afresh.
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    if (std::filesystem::is_directory(shared_cache))
      std::filesystem::create_directory_symlink(shared_cache, folder / "mesh-cache");
    ChildRun child;
    child.arguments = child_arguments(kPa, folder);
    child.log = folder / "log.txt";
    children.push_back(child);
  }
  children_started_ += static_cast<int>(children.size());
  run_children(children, jobs_);
  std::vector<CohesionTrial> trials;
  for (std::size_t i = 0; i < children.size(); ++i) {
    const auto folder = children[i].log.parent_path();
    if (children[i].exit_code != 0)
      throw ComputationError("trial run " + folder.string() +
                             " failed: " + last_line(children[i].log));
    trials.push_back(read_trial(folder, cohesions_kPa[i]));
    Json record = Json::object();
    record["cohesion_kPa"] = cohesions_kPa[i];
    record["key"] = key_;
    write_json_file(folder / "trial.json", record);
  }
  return trials;
}

} // namespace roche::app
