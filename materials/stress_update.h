#pragma once
// The constitutive contract (docs/theory.md#return-map; step-42's constitutive-law class, MOOSE's
// stress update): total strain + old state at a material point -> stress, consistent tangent, new
// state, diagnostics. Finite-element assembly sees only this interface.
#include <deal.II/base/symmetric_tensor.h>

#include <string>

namespace roche::materials {

using Strain = dealii::SymmetricTensor<2, 3>;
using Stress = dealii::SymmetricTensor<2, 3>;
/// d(stress)/d(strain). Minor symmetries always; major symmetry only for associated flow.
using Tangent = dealii::SymmetricTensor<4, 3>;

/// History carried by a material point between load steps.
struct MaterialPointState {
  Strain plastic_strain;                 ///< [-]
  double accumulated_plastic_strain = 0; ///< equivalent plastic strain, sqrt(2/3 ep:ep) summed
};

enum class ReturnRegion { elastic, cone, apex, tension_cutoff };
std::string to_string(ReturnRegion region);

struct StressUpdateResult {
  Stress stress;            ///< [Pa], tension positive
  Tangent tangent;          ///< consistent (algorithmic) tangent [Pa]
  MaterialPointState state; ///< new state (commit it only when the load step converges)
  ReturnRegion region = ReturnRegion::elastic;
  double yield_value = 0; ///< f(trial stress) [Pa]; > 0 means a return was needed
  double utilisation = 0; ///< sqrt(J2) / (k - s I1) of the returned stress, 1 on the cone
};

class StressUpdate {
public:
  virtual ~StressUpdate() = default;
  /// Stress for the total strain `strain` given the state at the end of the last converged step.
  virtual StressUpdateResult update(const Strain &strain,
                                    const MaterialPointState &old_state) const = 0;
  /// True when the tangent has major symmetry (associated flow or elastic): CG may be used.
  virtual bool symmetric_tangent() const = 0;
  /// The elastic stiffness, for the first Newton iteration and for elastic-only runs.
  virtual Tangent elastic_tangent() const = 0;
  /// One line naming the model and its constants with units, for logs and summaries.
  virtual std::string describe() const = 0;
};

} // namespace roche::materials
