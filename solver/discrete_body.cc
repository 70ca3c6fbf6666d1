#include "solver/discrete_body.h"

#include "base/errors.h"
#include "solver/quadrature_point_data.h"

#include <deal.II/base/array_view.h>
#include <deal.II/base/mpi.h>

#include <cmath>
#include <sstream>

namespace roche::solver {

namespace {

/// sum over processes of n values (one reduction).
template <std::size_t n>
std::array<double, n> sum_over(const std::array<double, n> &local, MPI_Comm comm) {
  std::array<double, n> global;
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local.data(), n), comm,
                              dealii::ArrayView<double>(global.data(), n));
  return global;
}

/// Uniform density: one value everywhere (kept apart from the field path so that a homogeneous
/// body gives the same bits as before the field existed).
void uniform_density(std::vector<QuadraturePointData> &points, double density, double target_mass,
                     double volume, const std::array<double, 4> &moments, DiscreteBody &body) {
  const double given = density;
  if (target_mass > 0)
    density = target_mass / volume;
  body.mass = density * volume;
  body.centre_of_mass =
      dealii::Point<3>(moments[1] / moments[0], moments[2] / moments[0], moments[3] / moments[0]);
  body.density_scale = density / given;
  for (auto &pt : points)
    pt.density = density;
}

/// Density field, evaluated once per quadrature point; mass, centre of mass (and every later
/// load, inertia and mass-weighted sum) use it. A mass correction rescales the whole field by
/// mass / int rho dV over the element geometry.
void field_density(std::vector<QuadraturePointData> &points,
                   const std::function<double(const dealii::Point<3> &)> &field, double target_mass,
                   MPI_Comm comm, DiscreteBody &body) {
  std::array<double, 4> moments{}; // mass, first mass moments
  for (auto &pt : points) {
    pt.density = field(pt.x);
    if (!(pt.density > 0) || !std::isfinite(pt.density)) {
      std::ostringstream m;
      m << "the density field is " << pt.density << " kg/m^3 at (" << pt.x[0] << ", " << pt.x[1]
        << ", " << pt.x[2] << ") m: it must be > 0";
      throw InputError(m.str());
    }
    moments[0] += pt.density * pt.JxW;
    for (int d = 0; d < 3; ++d)
      moments[1 + d] += pt.density * pt.x[d] * pt.JxW;
  }
  const auto total = sum_over(moments, comm);
  const double scale = target_mass > 0 ? target_mass / total[0] : 1.0;
  for (auto &pt : points)
    pt.density *= scale;
  body.mass = scale * total[0];
  body.density_scale = scale;
  body.centre_of_mass =
      dealii::Point<3>(total[1] / total[0], total[2] / total[0], total[3] / total[0]);
}

} // namespace

DiscreteBody measure_discrete_body(std::vector<QuadraturePointData> &points, double density,
                                   const std::function<double(const dealii::Point<3> &)> &field,
                                   double target_mass, MPI_Comm comm) {
  DiscreteBody body;
  std::array<double, 4> local{}; // volume, first moments
  for (const auto &pt : points) {
    local[0] += pt.JxW;
    for (int d = 0; d < 3; ++d)
      local[1 + d] += pt.x[d] * pt.JxW;
  }
  const auto global = sum_over(local, comm);
  body.volume = global[0];
  if (!field)
    uniform_density(points, density, target_mass, body.volume, global, body);
  else
    field_density(points, field, target_mass, comm, body);

  // Inertia about the discrete centre of mass, with the corrected density.
  std::array<double, 9> inertia{};
  for (const auto &pt : points) {
    const dealii::Tensor<1, 3> r = pt.x - body.centre_of_mass;
    const double w = pt.density * pt.JxW;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        inertia[3 * i + j] += w * ((i == j ? r.norm_square() : 0.0) - r[i] * r[j]);
  }
  const auto total = sum_over(inertia, comm);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      body.inertia[i][j] = total[3 * i + j];
  return body;
}

} // namespace roche::solver
