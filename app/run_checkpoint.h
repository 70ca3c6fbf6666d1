#pragma once
// The checkpoint set of `roche run` in its output folder: checkpoint-stepper.bin (where the
// orbit stepper stands, rank 0) and checkpoint-load-path.bin[.<rank>] (the FE committed state,
// one per process). Every file carries the run's id, the key of its inputs and the attempt
// index it was written at, so --resume refuses a changed case (unless --force), a damaged file
// or files of different runs or moments, each with one line (docs/run.md).
#include "solver/equilibrium_problem.h"
#include "solver/orbit_stepper.h"

#include <mpi.h>

#include <filesystem>
#include <optional>
#include <string>

namespace roche::app {

class RunCheckpoint {
public:
  /// `input_key`: of this invocation (run_input_key()).
  RunCheckpoint(const std::filesystem::path &directory, std::string input_key, MPI_Comm comm);

  /// --resume, before anything is written: reads the stepper file, checks its inputs against
  /// this invocation's (InputError unless `force`), adopts its run id and checks that the
  /// load-path files are intact and of the same run and moment. Collective.
  solver::StepperState open(bool force);
  /// A fresh run: a new run id, the same on every process. Collective.
  void start();
  /// After open(): the FE state of the same run and moment. Collective.
  void restore(solver::EquilibriumProblem &problem) const;
  /// After open(): drops the rows of steps.csv that the killed run wrote after its last
  /// checkpoint (they are computed again). Rank 0 only.
  void trim_steps_log(const std::filesystem::path &steps_csv, unsigned next_index) const;
  /// Writes the set: each process renames its FE file to
  /// checkpoint-load-path.previous.bin[.<rank>], writes the new one, then rank 0 the stepper file.
  /// A kill anywhere in between leaves, for every process, one FE file of the stepper file's moment
  /// (the new or the previous one), which open() picks. Collective.
  void save(const solver::EquilibriumProblem &problem, const solver::StepperState &state) const;

  const std::filesystem::path &stepper_file() const { return stepper_file_; }
  const std::string &run_id() const { return run_id_; }
  const std::string &input_key() const { return input_key_; }
  /// The stepper state of the last set save() wrote (or open() found), if any.
  const std::optional<solver::StepperState> &last_saved() const { return last_saved_; }

private:
  std::filesystem::path stepper_file_, load_path_file_, previous_load_path_file_;
  /// The FE file of this process that open() found at the stepper file's moment.
  std::filesystem::path chosen_load_path_file_;
  std::string input_key_;
  MPI_Comm comm_;
  std::string run_id_;
  std::uint64_t sequence_ = 0; ///< attempt index of the set that open() found
  mutable std::optional<solver::StepperState> last_saved_;
};

/// What a run's results depend on: every case parameter after parsing and --set (but Output,
/// the DEM section and Mesh/Cache, Mesh/Verbose), the mesh key (shape contents and the Mesh
/// parameters), the element degree and size after the accuracy target, the process count and
/// the code version.
std::string run_input_key(const dealii::ParameterHandler &prm, const std::string &mesh_key,
                          unsigned element_degree, double element_size, unsigned n_processes);

} // namespace roche::app
