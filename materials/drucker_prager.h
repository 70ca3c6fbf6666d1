#pragma once
// Elastic-perfectly plastic Drucker-Prager material with closed-form return mapping
// (docs/theory.md#material, docs/materials.md). Yield function f = sqrt(J2) + s I1 - k, flow
// potential g = sqrt(J2) + b I1 (b = s: associated; b < s: non-associated), tension positive.
// Regions: elastic, cone, apex (stress k/(3s) I), and with the optional tension cut-off
// (mean stress I1/3 <= T) the cut-off plane and its corner with the cone (reported as
// tension_cutoff). Optional linear cohesion softening with the accumulated plastic strain.
#include "materials/elastic_moduli.h"
#include "materials/stress_update.h"

#include <string>

namespace roche::materials {

struct MaterialParameters;

class DruckerPrager final : public StressUpdate {
public:
  struct Parameters {
    ElasticModuli elastic;
    double k = 0; ///< cone constant [Pa] (with softening: at zero plastic strain)
    double s = 0; ///< cone slope [-]
    double b = 0; ///< slope of the flow potential [-]; b = s is associated flow
    bool tension_cutoff = false;
    double cutoff_mean_stress = 0; ///< T [Pa]: largest admissible I1/3
    bool softening = false;
    double residual_k = 0;               ///< k [Pa] reached at softening_plastic_strain
    double softening_plastic_strain = 0; ///< accumulated plastic strain [-] where k is residual
    std::string label;                   ///< what describe() reports (filled by `from`)

    /// The constants of a `Material` section: k, s by its matching; b by the same matching
    /// applied to the dilatancy angle psi (for `native`: b = s sin-ratio of the outer matching,
    /// s_outer(psi)/s_outer(phi)); softening in k through the matching's k per unit cohesion.
    /// Throws InputError for invalid values (MaterialParameters::validate and the checks below).
    static Parameters from(const MaterialParameters &material);
    /// Throws InputError naming the parameter unless the constants are admissible.
    void validate() const;
  };

  explicit DruckerPrager(const Parameters &parameters);

  StressUpdateResult update(const Strain &strain,
                            const MaterialPointState &old_state) const override;
  /// The same, writing into `result` (no virtual call, no allocation).
  void update(const Strain &strain, const MaterialPointState &old_state,
              StressUpdateResult &result) const;

  /// Associated flow without softening (the tension cut-off keeps the symmetry).
  bool symmetric_tangent() const override;
  Tangent elastic_tangent() const override { return stiffness_; }
  std::string describe() const override;

  const Parameters &parameters() const { return p_; }
  /// k [Pa] at the accumulated plastic strain (softening law; constant without softening).
  double k_at(double accumulated_plastic_strain) const;
  /// Mean stress I1/3 of the apex, k/(3s) [Pa]; +infinity when s = 0.
  double apex_mean_stress(double accumulated_plastic_strain = 0) const;

private:
  Parameters p_;
  Tangent stiffness_;
  double softening_modulus_ = 0; ///< -dk/d(accumulated plastic strain) [Pa] while softening
};

} // namespace roche::materials
