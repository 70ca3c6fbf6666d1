#pragma once
// Where the orbit stepper stands, on disk: the stepper file of a checkpoint set (the FE state is
// in the load-path files, solver/free_body_checkpoint.cc). Format: base/binary_archive.h.
#include "solver/equilibrium_problem.h"
#include "solver/orbit_stepper.h"

#include <filesystem>

namespace roche::solver {

struct StepperCheckpoint {
  StepperState state;
  CheckpointStamp stamp;
};

/// Atomic (temporary file + rename). Throws ComputationError if it cannot be written.
void write_stepper_checkpoint(const std::filesystem::path &file, const StepperState &state,
                              const CheckpointStamp &stamp);
/// Throws InputError naming the file if it is missing, damaged, truncated or of another kind.
StepperCheckpoint read_stepper_checkpoint(const std::filesystem::path &file);

} // namespace roche::solver
