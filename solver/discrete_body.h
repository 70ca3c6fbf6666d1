#pragma once
// The discrete body: volume, mass, centre of mass, density scale (mass correction) and inertia
// tensor of the body as the elements integrate it (mapped geometry, quadrature, per-point
// density). One record, measured once per mesh; inertia relief, the load balance and the
// reports (ProblemInfo, summaries) all read it (docs/solver.md, "Discrete body").
//
// Two centres of mass exist on purpose, and this record holds the second:
// - the closed-form one of the shape and its layers (loads::centre_of_mass, used by
//   app/case_loads.cc to centre the tide and the rotation): the physical body's centre, which
//   must not move with the element size;
// - the discrete one below (sum rho x dV / sum rho dV over the quadrature points): the point
//   about which the discrete load's net torque is taken and removed by inertia relief, so that
//   the discrete load is exactly self-equilibrated. They differ by the discretisation error.
//
// Two density scales exist too: mesh/ reports TetMesh::density_scale = V_shape / V_mesh of the
// straight-sided mesh before any element exists (`roche mesh`); the one used by the solve is
// density_scale below, over the geometry the elements actually integrate (isoparametric P2
// boundary on the surface, per-point density of a layered body), see
// app/finite_element_model.cc.
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <mpi.h>

#include <functional>
#include <vector>

namespace roche::solver {

struct DiscreteBody {
  double volume = 0; ///< of the mapped mesh, sum JxW [m^3]
  double mass = 0;   ///< [kg], sum rho JxW (density mass-corrected)
  /// Factor the mass correction applied to the given density (field); 1 without one.
  double density_scale = 1;
  dealii::Point<3> centre_of_mass; ///< discrete, mass-weighted [m] (see above)
  /// Inertia tensor about centre_of_mass, sum rho dV (|r|^2 I - r r) [kg m^2].
  dealii::Tensor<2, 3> inertia;
};

struct QuadraturePointData; // solver/quadrature_point_data.h

/// Measures the discrete body over the locally owned quadrature points (collective on comm)
/// and sets their density: `density_field(x)` if given (must be > 0, else InputError), else
/// `density`; both scaled so that the body carries `target_mass` if that is > 0.
DiscreteBody measure_discrete_body(std::vector<QuadraturePointData> &points, double density,
                                   const std::function<double(const dealii::Point<3> &)> &field,
                                   double target_mass, MPI_Comm comm);

} // namespace roche::solver
