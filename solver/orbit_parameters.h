#pragma once
// The `Orbit` section: where the run starts and ends, and how it steps inward
// (docs/theory.md#load-path).
#include "solver/failure_criteria.h"

#include <deal.II/base/parameter_handler.h>

namespace roche::solver {

struct OrbitParameters {
  double start_distance = 2.76;  ///< d0 [primary radii]; default: Phobos today (9376 km)
  double end_distance = 1.5;     ///< [primary radii]
  double step = 0.02;            ///< initial (coarse) inward step [primary radii]
  double minimum_step = 1e-3;    ///< collapse bracket tolerance [primary radii]
  unsigned ramp_increments = 5;  ///< load increments of the ramp at d0
  double maximum_step = 0.1;     ///< largest inward step while elastic [primary radii]
  double onset_threshold = 0.01; ///< growth of the plastic volume fraction that marks onset
  /// What d_onset (the headline onset) is; d_yield is always measured as well.
  OnsetMeasure onset_measure = OnsetMeasure::plastic_volume_growth;
  double onset_skin_depth = 0; ///< [km]: yield shallower than this does not count for d_yield
  /// The cone has no cohesion (k = 0): set by the case from its material, for 'auto'.
  bool cohesionless = false;
  double target_plastic_growth = 0.05; ///< plastic volume fraction growth per step to aim at
  /// Incremental compliance / initial one that counts as collapse; 0: off (collapse is the loss
  /// of equilibrium, located with steps aimed at the compliance's pole).
  double compliance_divergence = 0;
  bool refine_onset = true; ///< bisect the step in which onset happened
  /// Eccentric orbit and forced libration (docs/theory.md#eccentric-orbit). With e > 0 the
  /// distances above are semi-major axes.
  double eccentricity = 0;        ///< e in [0, 0.9]
  double libration_amplitude = 0; ///< gamma [deg]: theta - M = gamma sin(M + phase)
  double libration_phase = 0;     ///< [deg]
  unsigned phases_per_orbit = 24; ///< mean anomalies sampled per orbit (`roche cycle`)
  /// The elastic-plastic cycles of `roche run`: nonlinear solves per orbit, most orbits per
  /// distance, and the least inward distance between two cycled distances [primary radii].
  unsigned plastic_cycle_phases = 12;
  unsigned cycle_orbits = 4;
  double cycle_spacing = 0.02;
  bool is_cyclic() const { return eccentricity > 0 || libration_amplitude != 0; }

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Throws InputError naming the parameter on impossible values (end >= start, step <= 0).
  void parse_parameters(dealii::ParameterHandler &prm);
};

} // namespace roche::solver
