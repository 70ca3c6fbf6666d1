#pragma once
// What the orbit stepper needs from an equilibrium solve at one orbital distance. The FE problem
// (solver/free_body_problem.h) implements it; tests implement it with small closed-form models.
#include "solver/solve_result.h"

#include <filesystem>
#include <string>

namespace roche::solver {

class EquilibriumProblem {
public:
  virtual ~EquilibriumProblem() = default;
  /// Solve for equilibrium at orbital distance `distance` [m] with the load scaled by
  /// `load_factor` in (0, 1], starting from the last committed state. Never throws for a
  /// failed solve: it returns converged = false (the stepper bisects).
  virtual SolveResult solve_at(double distance, double load_factor) = 0;
  /// Accept the last converged solve as the new history (plastic strains, displacement).
  virtual void commit() = 0;
  /// Discard the last solve; the committed state stays.
  virtual void rollback() = 0;
  /// Write fields of the last converged state (HDF5/XDMF) under `stem` (no extension).
  virtual void write_fields(const std::filesystem::path &stem, const std::string &label) const = 0;
  /// Save / restore the committed state, for --resume.
  virtual void save_checkpoint(const std::filesystem::path &file) const = 0;
  virtual void load_checkpoint(const std::filesystem::path &file) = 0;
  /// One line: degree, DOFs, linear solver, material.
  virtual std::string describe() const = 0;
};

} // namespace roche::solver
