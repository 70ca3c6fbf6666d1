#pragma once
// Matching of the Drucker-Prager cone f = sqrt(J2) + s I1 - k (tension positive) to a
// Mohr-Coulomb material of cohesion C and friction angle phi (docs/theory.md#dp-matching).
#include <string>

namespace roche::materials {

enum class ConeMatching {
  outer,        ///< through the MC compression meridian (Agrusa & Michel 2026, Eq. 18; default)
  inner,        ///< through the MC extension meridian
  plane_strain, ///< same collapse load as MC in plane strain
  native        ///< k and s given directly
};

/// "outer", "inner", "plane strain", "native" -> ConeMatching; throws InputError otherwise.
ConeMatching parse_cone_matching(const std::string &name);
std::string to_string(ConeMatching matching);

/// The two cone constants. k [Pa], s [-].
struct ConeConstants {
  double k = 0;
  double s = 0;
};

/// k and s for cohesion C [Pa] and friction angle phi [rad] under the given matching
/// (not for `native`). Formulas:
///   outer:        k = 6 C cos(phi) / (sqrt3 (3 - sin phi)),  s = 2 sin(phi) / (sqrt3 (3 - sin
///   phi)) inner:        k = 6 C cos(phi) / (sqrt3 (3 + sin phi)),  s = 2 sin(phi) / (sqrt3 (3 +
///   sin phi)) plane strain: k = 3 C / sqrt(9 + 12 tan^2 phi),          s = tan(phi) / sqrt(9 + 12
///   tan^2 phi)
ConeConstants match_cone(ConeMatching matching, double cohesion, double friction_angle);

} // namespace roche::materials
