#pragma once
// Checks on the FE files of a checkpoint set (FreeBodyProblem::save_checkpoint /
// load_checkpoint, solver/free_body_checkpoint.cc) that need no FE problem, so that --resume can
// refuse a damaged file or one of another run before anything is built or written.
#include "solver/equilibrium_problem.h"

#include <mpi.h>

#include <filesystem>

namespace roche::solver {

/// Every process reads its own file (`file`, or `file`.<rank> with more than one process) and
/// checks its checksum, kind, run id and sequence against `expected`; all processes throw the
/// same InputError (one line naming the file) if one file is unusable. Collective.
void check_free_body_checkpoint(const std::filesystem::path &file, const CheckpointStamp &expected,
                                MPI_Comm comm);

} // namespace roche::solver
