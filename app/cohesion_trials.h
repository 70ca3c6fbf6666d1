#pragma once
// The child runs of `roche critical-cohesion`: one `roche run` per cohesion, from the start
// orbit to the smallest distance asked (or its collapse), in <output>/trials/C<value>kPa/, all
// on one mesh (built once by `roche mesh` in <output>/trials/mesh and linked into every trial
// folder). A finished trial leaves trial.json with the key of its inputs; a rerun with the same
// inputs reuses it instead of running it again.
#include "app/command.h"
#include "app/critical_cohesion_search.h"
#include "app/json.h"

#include <filesystem>
#include <string>
#include <vector>

namespace roche::app {

class CohesionTrialRunner {
public:
  /// Trials of the case in `context`, run to `end_RM`, at most `jobs` at a time.
  CohesionTrialRunner(const CommandContext &context, double end_RM, unsigned jobs);

  /// The finished trials already in the trials folder with this runner's inputs.
  std::vector<CohesionTrial> finished() const;
  /// Run the trials at these cohesions [kPa] (in parallel) and return what they found, in the
  /// same order. A child that fails is an error naming its folder and its last log line.
  std::vector<CohesionTrial> run(const std::vector<double> &cohesions_kPa);

  /// Child processes started so far by this runner (reused trials not counted).
  int children_started() const { return children_started_; }
  std::filesystem::path trials_folder() const;
  static std::filesystem::path folder_of(const std::filesystem::path &trials_folder, double kPa);

private:
  std::vector<std::string> child_arguments(double kPa, const std::filesystem::path &folder) const;
  void prepare_shared_mesh();
  CohesionTrial read_trial(const std::filesystem::path &folder, double kPa) const;

  const CommandContext &context_;
  double end_RM_;
  unsigned jobs_;
  std::string key_;
  bool mesh_ready_ = false;
  int children_started_ = 0;
};

} // namespace roche::app
