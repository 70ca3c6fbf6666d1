#pragma once
// What the orbit stepper needs from an equilibrium solve at one orbital distance. The FE problem
// (solver/free_body_problem.h) implements it; tests implement it with small closed-form models.
#include <cstdint>
#include <filesystem>
#include <string>

namespace roche::solver {

/// What every file of one checkpoint set carries (solver/free_body_checkpoint.cc).
struct CheckpointStamp {
  std::string run_id;         ///< shared by the files of one run
  std::string input_key;      ///< the inputs the run was made from (base/input_key.h)
  std::uint64_t sequence = 0; ///< the moment in the run (attempt index) the set was written at
};

/// Outcome and diagnostics of one attempted equilibrium solve (not yet committed).
struct StepResult {
  bool converged = false;
  std::string failure_reason; ///< why it did not converge (empty when converged)
  unsigned newton_iterations = 0;
  unsigned linear_iterations = 0;     ///< summed over the Newton iterations
  double final_residual = 0;          ///< relative to the load norm
  double plastic_volume_fraction = 0; ///< volume fraction at yield (on the cone or apex)
  double max_utilisation = 0;         ///< max over quadrature points of sqrt(J2)/(k - s I1)
  double mean_utilisation = 0;        ///< volume average of the same
  double max_displacement = 0;        ///< [m]
  double displacement_norm = 0;       ///< volume-averaged |u| [m]
  /// Volume-averaged |u - u_committed| [m]: the incremental compliance is this over the change
  /// of the tidal load parameter (R1/d)^3.
  double displacement_increment_norm = 0;
  double plastic_strain_increment = 0; ///< max accumulated plastic strain increment of the step
  double max_accumulated_plastic_strain = 0;
  double predictor_factor = 0;     ///< secant extrapolation used for the start (0: none)
  double assembly_seconds = 0;     ///< wall time in assembly (loads, residuals, tangents) [s]
  double linear_solve_seconds = 0; ///< wall time in linear solves incl. preconditioners [s]
};

class EquilibriumProblem {
public:
  virtual ~EquilibriumProblem() = default;
  /// Solve for equilibrium at orbital distance `distance` [m] with the load scaled by
  /// `load_factor` in (0, 1], starting from the last committed state. Never throws for a
  /// failed solve: it returns converged = false (the stepper bisects).
  virtual StepResult solve_at(double distance, double load_factor) = 0;
  /// Accept the last converged solve as the new history (plastic strains, displacement).
  virtual void commit() = 0;
  /// Discard the last solve; the committed state stays.
  virtual void rollback() = 0;
  /// Write fields of the last converged state (HDF5/XDMF) under `stem` (no extension).
  virtual void write_fields(const std::filesystem::path &stem, const std::string &label) const = 0;
  /// Save / restore the committed state, for --resume. Loading refuses (InputError, one line
  /// naming the file) a damaged file or one of another run id or sequence than `expected`.
  virtual void save_checkpoint(const std::filesystem::path &file,
                               const CheckpointStamp &stamp) const = 0;
  virtual void load_checkpoint(const std::filesystem::path &file,
                               const CheckpointStamp &expected) = 0;
  /// One line: degree, DOFs, linear solver, material.
  virtual std::string describe() const = 0;
};

} // namespace roche::solver
