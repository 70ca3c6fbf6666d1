// The body-force fields of a case (self-gravity, tide and rotation, density of a layered body),
// made once from the case's Loads section for every command that needs them.
#pragma once

#include "app/case_system.h"
#include "loads/body_force.h"
#include "loads/layered_density.h"
#include "loads/load_parameters.h"

#include <memory>

namespace roche::app {

/// The loads of a case, built once from the Loads section: `roche run`, `solve` (and `sweep`
/// through them) and `roche surface` see the same fields.
struct CaseLoads {
  std::shared_ptr<const loads::SelfGravity> self_gravity; ///< layered with a core
  /// Tide + rotation about the body's centre of mass (loads::centre_of_mass: off the origin for
  /// a core file of another density).
  std::shared_ptr<const loads::OrbitalField> orbital_field;
  std::shared_ptr<const loads::LayeredDensity> density; ///< null: homogeneous body
  loads::Vec3 centre_of_mass = loads::Vec3::Zero();     ///< body frame [m]
  double mass = 0; ///< rho V + (rho_c - rho) V_c [kg], what the mass correction aims at
};

/// Self-gravity, orbital field (centred on the centre of mass) and density field of the case.
/// Throws InputError for a core outside the body or a missing core file.
CaseLoads make_case_loads(const CaseSystem &system, const loads::LoadParameters &parameters);

} // namespace roche::app
