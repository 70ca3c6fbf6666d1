#pragma once
// Small helpers around PETSc's C API shared by the linear-solver files (internal to solver/):
// error codes become ComputationError, options are set by name, KSP reasons read as text.
#include "base/errors.h"

#include <petscksp.h>

#include <string>

namespace roche::solver::petsc {

inline void check(PetscErrorCode ierr, const char *what) {
  if (ierr != 0)
    throw ComputationError(std::string("PETSc error in ") + what + " (code " +
                           std::to_string(ierr) + ")");
}

inline void set_option(const std::string &name, const std::string &value) {
  check(PetscOptionsSetValue(nullptr, name.c_str(), value.c_str()), "PetscOptionsSetValue");
}

inline std::string reason_string(KSPConvergedReason reason) {
  switch (reason) {
  case KSP_DIVERGED_ITS:
    return "maximum iterations reached";
  case KSP_DIVERGED_DTOL:
    return "divergence (residual grew)";
  case KSP_DIVERGED_BREAKDOWN:
    return "Krylov breakdown";
  case KSP_DIVERGED_INDEFINITE_PC:
    return "indefinite preconditioner";
  case KSP_DIVERGED_INDEFINITE_MAT:
    return "indefinite matrix";
  case KSP_DIVERGED_NANORINF:
    return "NaN or Inf in the residual";
  case KSP_DIVERGED_PC_FAILED:
    return "preconditioner setup failed";
  default:
    return "KSP reason " + std::to_string(static_cast<int>(reason));
  }
}

} // namespace roche::solver::petsc
