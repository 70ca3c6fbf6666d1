#pragma once
// Internal: what one quadrature point of the free-body problem carries. Geometry, density and
// loads are fixed per mesh (or per solve); the material state exists twice, committed and trial,
// so that commit and rollback are one assignment of a PointState.
#include "materials/stress_update.h"

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

namespace roche::solver {

/// The return map's answer at one point for one displacement, kept between solves as the
/// committed state (what rollback restores without a re-assembly, and what checkpoints hold).
struct PointState {
  materials::MaterialPointState history; ///< plastic strain, accumulated plastic strain
  dealii::SymmetricTensor<2, 3> strain;
  dealii::SymmetricTensor<2, 3> stress; ///< [Pa]
  double utilisation = 0;
  materials::ReturnRegion region = materials::ReturnRegion::elastic;
};

struct QuadraturePointData {
  dealii::Point<3> x; ///< mapped position [m]
  double JxW = 0;     ///< [m^3]
  double density = 0; ///< [kg m^-3], BodyLoads' density (field) here, mass-corrected
  double depth = 0;   ///< distance below the body's surface (the mesh boundary) [m], for the skin
  dealii::Tensor<1, 3> self_gravity; ///< cached once per mesh [m s^-2]
  dealii::Tensor<1, 3> body_force;   ///< equilibrated total b of the current load [m s^-2]
  PointState committed;
  PointState trial; ///< at the displacement of the last residual evaluation
  /// Consistent tangent of the same return map as `trial`: the tangent assembly reads it
  /// instead of running the return map a second time at the same displacement.
  materials::Tangent tangent;
};

} // namespace roche::solver
