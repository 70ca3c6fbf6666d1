#pragma once
// The `Material` section of a case file: elastic moduli and the Drucker-Prager cone.
#include "materials/drucker_prager_matching.h"

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace roche::materials {

struct MaterialParameters {
  std::string model = "drucker-prager"; ///< "drucker-prager" or "elastic"
  // Elasticity, SI after parsing. A section may give (K, G) instead (`Elastic constants = K and
  // G`); parsing converts them to the (E, nu) below, which every consumer uses.
  double youngs_modulus = 1e8;   ///< E [Pa]
  double poisson_ratio = 0.25;   ///< nu [-]
  bool bulk_shear_input = false; ///< the section gave K and G (reported by describe())
  // Strength.
  double cohesion = 0;                        ///< C [Pa]
  double friction_angle = 35.0 * M_PI / 180;  ///< phi [rad]
  double dilatancy_angle = 35.0 * M_PI / 180; ///< psi [rad]; equals phi for associated flow
  bool associated = true;
  ConeMatching matching = ConeMatching::outer;
  double native_k = 0; ///< [Pa], matching == native only
  double native_s = 0; ///< [-], matching == native only
  bool tension_cutoff = false;
  double tension_cutoff_mean_stress = 0; ///< largest mean stress I1/3 allowed [Pa]
  bool softening = false;
  double residual_cohesion = 0;           ///< [Pa]
  double softening_plastic_strain = 0.01; ///< accumulated plastic strain at which C is residual

  /// The cone constants (k [Pa], s [-]) this material uses.
  ConeConstants cone() const;
  /// The cone's k per unit cohesion (k/C) for the matching; 0 for native.
  double k_per_cohesion() const;
  /// One line: model, matching and constants with units (reported in every summary).
  std::string describe() const;

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Reads the Material section; throws InputError naming the parameter when values are
  /// impossible (nu >= 0.5, E <= 0, psi > phi, ...).
  void parse_parameters(dealii::ParameterHandler &prm);
  /// Checks the physical constraints (also usable after programmatic construction).
  void validate() const;
};

} // namespace roche::materials
