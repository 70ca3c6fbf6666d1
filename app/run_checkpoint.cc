#include "app/run_checkpoint.h"

#include "app/resume_key.h"
#include "base/binary_archive.h"
#include "base/errors.h"
#include "base/input_key.h"
#include "solver/free_body_checkpoint.h"
#include "solver/stepper_checkpoint.h"

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace roche::app {

namespace {

std::string broadcast(const std::string &text, MPI_Comm comm) {
  unsigned long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, comm);
  std::string out = text;
  out.resize(n);
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
  return out;
}

/// The file of this process for the set's FE file `file` (as solver/free_body_checkpoint.cc
/// names them).
std::filesystem::path rank_file(const std::filesystem::path &file, MPI_Comm comm) {
  const unsigned size = dealii::Utilities::MPI::n_mpi_processes(comm);
  return size == 1 ? file
                   : std::filesystem::path(
                         file.string() + "." +
                         std::to_string(dealii::Utilities::MPI::this_mpi_process(comm)));
}

/// The run id and the attempt index the FE file `file` (of this process) was written at, if it
/// can be read.
std::optional<std::pair<std::string, std::uint64_t>> written_at(const std::filesystem::path &file) {
  try {
    const auto r = ArchiveReader::read(file, "fe-load-path", 1);
    return std::make_pair(r.header().run_id, r.get<std::uint64_t>("sequence"));
  } catch (const std::exception &) {
    return std::nullopt;
  }
}

} // namespace

RunCheckpoint::RunCheckpoint(const std::filesystem::path &directory, std::string input_key,
                             MPI_Comm comm)
    : stepper_file_(directory / "checkpoint-stepper.bin")
    , load_path_file_(directory / "checkpoint-load-path.bin")
    , previous_load_path_file_(directory / "checkpoint-load-path.previous.bin")
    , chosen_load_path_file_(load_path_file_)
    , input_key_(std::move(input_key))
    , comm_(comm) {}

solver::StepperState RunCheckpoint::open(bool force) {
  // Every process reads the stepper file (small) and so reaches the same verdict.
  const auto checkpoint = solver::read_stepper_checkpoint(stepper_file_);
  // With --force only rank 0 prints the note; without, every process stops.
  if (!force || dealii::Utilities::MPI::this_mpi_process(comm_) == 0)
    check_resume_key(input_key_, checkpoint.stamp.input_key, stepper_file_, force);
  run_id_ = checkpoint.stamp.run_id;
  sequence_ = checkpoint.stamp.sequence;
  if (sequence_ != checkpoint.state.next_index)
    throw InputError(stepper_file_.string() + " is malformed: its attempt index differs from "
                                              "the one it was written at");
  // A kill between the FE file and the stepper file leaves the previous FE file of this moment
  // (the new one intact, of this run and the next moment, or not yet there: the writes are
  // atomic). A damaged file, or one of another run, is refused, naming it.
  chosen_load_path_file_ = load_path_file_;
  const auto own = rank_file(load_path_file_, comm_);
  const auto written = written_at(own);
  const auto previous = written_at(rank_file(previous_load_path_file_, comm_));
  const bool next_moment = written && written->first == run_id_ && written->second != sequence_;
  if ((next_moment || !std::filesystem::exists(own)) && previous &&
      *previous == std::make_pair(run_id_, sequence_))
    chosen_load_path_file_ = previous_load_path_file_;
  solver::check_free_body_checkpoint(chosen_load_path_file_, {run_id_, input_key_, sequence_},
                                     comm_);
  last_saved_ = checkpoint.state;
  return checkpoint.state;
}

void RunCheckpoint::start() {
  run_id_ = broadcast(new_run_id(), comm_);
}

void RunCheckpoint::restore(solver::EquilibriumProblem &problem) const {
  problem.load_checkpoint(chosen_load_path_file_, {run_id_, input_key_, sequence_});
}

void RunCheckpoint::trim_steps_log(const std::filesystem::path &steps_csv,
                                   unsigned next_index) const {
  std::ifstream in(steps_csv);
  if (!in)
    return;
  std::ostringstream kept;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    // The header, then rows "<index>,...": keep those the checkpoint had already counted.
    bool keep = first;
    try {
      keep = keep || std::stoul(line.substr(0, line.find(','))) < next_index;
    } catch (const std::exception &) {
      // not a row of the run: dropped
    }
    if (keep)
      kept << line << '\n';
    first = false;
  }
  in.close();
  const std::filesystem::path temporary = steps_csv.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << kept.str();
    if (!out)
      throw ComputationError("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, steps_csv);
}

void RunCheckpoint::save(const solver::EquilibriumProblem &problem,
                         const solver::StepperState &state) const {
  const solver::CheckpointStamp stamp{run_id_, input_key_, state.next_index};
  std::error_code none; // no earlier FE file: nothing to keep
  std::filesystem::rename(rank_file(load_path_file_, comm_),
                          rank_file(previous_load_path_file_, comm_), none);
  problem.save_checkpoint(load_path_file_, stamp); // collective, ends with a barrier
  if (dealii::Utilities::MPI::this_mpi_process(comm_) == 0)
    solver::write_stepper_checkpoint(stepper_file_, state, stamp);
  last_saved_ = state;
}

std::string run_input_key(const dealii::ParameterHandler &prm, const std::string &mesh_key,
                          unsigned element_degree, double element_size, unsigned n_processes) {
  std::string key = case_input_key(prm, {"Output", "DEM", "Mesh/Cache", "Mesh/Verbose"});
  InputKey model;
  model.add("Mesh key (shape file contents and Mesh parameters)", mesh_key);
  model.add("Element degree used", std::to_string(element_degree));
  char size[32];
  std::snprintf(size, sizeof size, "%.17g", element_size / 1e3);
  model.add("Element size used (km)", canonical_value(size));
  model.add("Processes", std::to_string(n_processes));
  model.add("Roche version", code_version());
  return key + model.text();
}

} // namespace roche::app
