#pragma once
// The coarse companion of a two-mesh error estimate (Accuracy/Error estimate = two-mesh): the
// same case run again as a child `roche run` on a mesh `ratio` times coarser, in
// <output>/error-estimate/, with the settings the main run resolved (degree, collapse
// tolerance and criterion), no plots and no estimate of its own.
#include "app/command.h"
#include "app/finite_element_model.h"
#include "app/json.h"

#include <mpi.h>

#include <optional>

namespace roche::app {

/// Runs the coarse child on rank 0 (the other ranks wait without spinning) and returns its
/// summary on rank 0; nullopt elsewhere. A failed child is a ComputationError naming its log.
std::optional<Json> run_coarse_mesh(const CommandContext &context,
                                    const FiniteElementSettings &settings, double element_size,
                                    double ratio, MPI_Comm comm);

} // namespace roche::app
