#include "app/case_loads.h"

#include <utility>

namespace roche::app {

CaseLoads make_case_loads(const CaseSystem &system, const loads::LoadParameters &parameters) {
  CaseLoads c;
  c.self_gravity = loads::make_self_gravity(system.shape, system.body, parameters);
  std::shared_ptr<const loads::OrbitalField> field =
      loads::make_orbital_field(system.primary, c.self_gravity->mass(), parameters);
  c.density = loads::make_density_field(system.shape, system.body, parameters);
  c.mass = loads::body_mass(system.shape, system.body, parameters);
  if (!c.density) { // homogeneous: the field about the shape's centroid, as it always was
    c.orbital_field = std::move(field);
    return c;
  }
  c.centre_of_mass = loads::centre_of_mass(system.shape, system.body, parameters);
  c.orbital_field = std::make_shared<loads::OffsetOrbitalField>(std::move(field), c.centre_of_mass);
  return c;
}

} // namespace roche::app
