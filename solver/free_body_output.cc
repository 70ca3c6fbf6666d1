// Field output of FreeBodyProblem (its own translation unit: DataOut is heavy to compile).
// The quadrature-point fields are written per cell as linear functions: the L2 projection of
// the point values onto discontinuous P1 (the local 4x4 mass matrix with the element's own
// quadrature). That quadrature integrates P1 x P1 exactly on straight cells, so a field that is
// linear per cell - the stress of elastic P2 - is reproduced exactly, and a constant one (P1)
// stays constant; otherwise it is the best linear fit in L2, with the slope of sqrt(J2),
// utilisation and accumulated plastic strain limited so they keep the bounds they have at every
// point.
// `Solver/Field representation = cell average` writes one value per cell instead.
// HDF5 + XDMF with patches of degree 1 (degree-2 simplex patches corrupt the heap in the
// HDF5 writer of deal.II 9.4, docs/developing.md#debian-stack); VTU with degree-2 patches on
// request.
#include "solver/free_body_problem.h"

#include "solver/free_body_problem_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/numerics/data_out.h>

#include "base/errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <tuple>

namespace roche::solver {

namespace {

/// The fields computed at the quadrature points, in output order.
constexpr std::array<const char *, 19> point_field_names{"stress_xx",
                                                         "stress_yy",
                                                         "stress_zz",
                                                         "stress_xy",
                                                         "stress_xz",
                                                         "stress_yz",
                                                         "I1",
                                                         "sqrt_J2",
                                                         "utilisation",
                                                         "plastic_strain_xx",
                                                         "plastic_strain_yy",
                                                         "plastic_strain_zz",
                                                         "plastic_strain_xy",
                                                         "plastic_strain_xz",
                                                         "plastic_strain_yz",
                                                         "accumulated_plastic_strain",
                                                         "body_force_x",
                                                         "body_force_y",
                                                         "body_force_z"};
constexpr unsigned n_point_fields = point_field_names.size();
/// Fields bounded at every point (sqrt(J2) >= 0, 0 <= U <= 1, accumulated plastic strain >= 0):
/// their projection keeps the bounds.
constexpr std::array<std::tuple<unsigned, double, double>, 3> bounded_fields{
    {{7, 0.0, std::numeric_limits<double>::infinity()},
     {8, 0.0, 1.0},
     {15, 0.0, std::numeric_limits<double>::infinity()}}};
using PointValues = std::array<double, n_point_fields>;

PointValues point_values(const QuadraturePointData &pt) {
  static const unsigned tensor_index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  PointValues v{};
  for (unsigned k = 0; k < 6; ++k) {
    v[k] = pt.trial.stress[tensor_index[k][0]][tensor_index[k][1]];
    v[9 + k] = pt.trial.history.plastic_strain[tensor_index[k][0]][tensor_index[k][1]];
  }
  v[6] = dealii::trace(pt.trial.stress);
  const auto s = dealii::deviator(pt.trial.stress);
  v[7] = std::sqrt(0.5 * (s * s));
  v[8] = pt.trial.utilisation;
  v[15] = pt.trial.history.accumulated_plastic_strain;
  for (unsigned d = 0; d < 3; ++d)
    v[16 + d] = pt.body_force[d];
  return v;
}

/// Scale the deviations of the vertex values c(., k) from the cell average (itself within
/// [low, high]) by the largest factor <= 1 that brings every vertex inside [low, high]. Where
/// the point data jump inside the cell (plastic at some points, elastic at others), the L2
/// projection overshoots; this limiter keeps the cell average (on straight cells the mean of
/// the vertex values) and the slope's direction.
void limit_to_bounds(dealii::FullMatrix<double> &c, unsigned k, double average, double low,
                     double high) {
  average = std::clamp(average, low, high);
  double theta = 1;
  for (unsigned i = 0; i < c.m(); ++i) {
    const double d = c(i, k) - average;
    if (c(i, k) > high)
      theta = std::min(theta, (high - average) / d);
    else if (c(i, k) < low)
      theta = std::min(theta, (low - average) / d);
  }
  for (unsigned i = 0; i < c.m(); ++i) // the clamp only removes round-off
    c(i, k) = std::clamp(average + theta * (c(i, k) - average), low, high);
}

/// The quadrature-point fields as DataOut data: linear per cell (a discontinuous P1 DoF
/// handler) or cell averages, plus the yield flag (the fraction of the cell's points at yield:
/// a fraction, so a cell value in both representations) and the owning rank.
class PointFields {
public:
  explicit PointFields(const FreeBodyProblem::Impl &m);
  void add_to(dealii::DataOut<3> &data_out) const;

private:
  void project_linear(const FreeBodyProblem::Impl &m);
  const bool linear;
  std::vector<dealii::Vector<float>> cell_fields; ///< averages; then yield flag, subdomain
  dealii::FESystem<3> fe{dealii::FE_SimplexDGP<3>(1), n_point_fields};
  dealii::DoFHandler<3> dof_handler;
  dealii::LinearAlgebra::distributed::Vector<double> values; ///< the P1 coefficients, owned
};

} // namespace

PointFields::PointFields(const FreeBodyProblem::Impl &m)
    : linear(m.parameters.field_representation == FieldRepresentation::linear)
    , cell_fields(n_point_fields + 2, dealii::Vector<float>(m.triangulation->n_active_cells())) {
  const float rank = static_cast<float>(dealii::Utilities::MPI::this_mpi_process(m.comm));
  for (const auto &cell : m.dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      const unsigned c = cell->active_cell_index();
      const unsigned first = m.cell_offset[c];
      double volume = 0, at_yield = 0;
      PointValues sums{};
      for (unsigned q = 0; q < m.n_q; ++q) {
        const auto &pt = m.points[first + q];
        const PointValues v = point_values(pt);
        volume += pt.JxW;
        for (unsigned k = 0; k < n_point_fields; ++k)
          sums[k] += pt.JxW * v[k];
        at_yield += pt.trial.region != materials::ReturnRegion::elastic ? pt.JxW : 0.0;
      }
      for (unsigned k = 0; k < n_point_fields; ++k)
        cell_fields[k][c] = static_cast<float>(sums[k] / volume);
      cell_fields[n_point_fields][c] = static_cast<float>(at_yield / volume);
      cell_fields[n_point_fields + 1][c] = rank;
    }
  if (linear)
    project_linear(m);
}

void PointFields::project_linear(const FreeBodyProblem::Impl &m) {
  dof_handler.reinit(*m.triangulation);
  dof_handler.distribute_dofs(fe);
  values.reinit(dof_handler.locally_owned_dofs(), m.comm);
  // P1 shape values at the reference quadrature points: the same for every cell, curved or
  // not; the mapping enters through JxW.
  const auto &base = fe.base_element(0);
  const unsigned n_shape = base.n_dofs_per_cell();
  dealii::FullMatrix<double> shape(m.n_q, n_shape);
  for (unsigned q = 0; q < m.n_q; ++q)
    for (unsigned i = 0; i < n_shape; ++i)
      shape(q, i) = base.shape_value(i, m.quadrature->point(q));
  dealii::FullMatrix<double> mass(n_shape, n_shape), rhs(n_shape, n_point_fields),
      coefficients(n_shape, n_point_fields);
  std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->is_locally_owned()) {
      const unsigned first = m.cell_offset[cell->active_cell_index()];
      mass = 0;
      rhs = 0;
      for (unsigned q = 0; q < m.n_q; ++q) {
        const auto &pt = m.points[first + q];
        const PointValues v = point_values(pt);
        for (unsigned i = 0; i < n_shape; ++i) {
          const double w = shape(q, i) * pt.JxW;
          for (unsigned j = 0; j < n_shape; ++j)
            mass(i, j) += w * shape(q, j);
          for (unsigned k = 0; k < n_point_fields; ++k)
            rhs(i, k) += w * v[k];
        }
      }
      // Constants are in P1 (sum_i phi_i = 1): the sums of M and of the right-hand side are
      // the cell's volume and integrals, i.e. the cell averages that the limiter keeps.
      double volume = 0;
      for (unsigned i = 0; i < n_shape; ++i)
        for (unsigned j = 0; j < n_shape; ++j)
          volume += mass(i, j);
      mass.gauss_jordan();
      mass.mmult(coefficients, rhs);
      for (const auto &[k, low, high] : bounded_fields) {
        double average = 0;
        for (unsigned i = 0; i < n_shape; ++i)
          average += rhs(i, k) / volume;
        limit_to_bounds(coefficients, k, average, low, high);
      }
      cell->get_dof_indices(dofs);
      for (unsigned k = 0; k < n_point_fields; ++k)
        for (unsigned i = 0; i < n_shape; ++i)
          values[dofs[fe.component_to_system_index(k, i)]] = coefficients(i, k);
    }
}

void PointFields::add_to(dealii::DataOut<3> &data_out) const {
  if (linear) {
    const std::vector<std::string> names(point_field_names.begin(), point_field_names.end());
    const std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation> scalar(
        n_point_fields, dealii::DataComponentInterpretation::component_is_scalar);
    data_out.add_data_vector(dof_handler, values, names, scalar);
    data_out.add_data_vector(cell_fields[n_point_fields], "yield_flag",
                             dealii::DataOut<3>::type_cell_data);
  } else
    // The order of the files before the linear representation existed.
    for (unsigned k = 0; k < n_point_fields; ++k) {
      if (k == 16)
        data_out.add_data_vector(cell_fields[n_point_fields], "yield_flag",
                                 dealii::DataOut<3>::type_cell_data);
      data_out.add_data_vector(cell_fields[k], point_field_names[k],
                               dealii::DataOut<3>::type_cell_data);
    }
  data_out.add_data_vector(cell_fields[n_point_fields + 1], "subdomain",
                           dealii::DataOut<3>::type_cell_data);
}

void FreeBodyProblem::write_fields(const std::filesystem::path &directory,
                                   const std::string &basename, OutputFormat format) const {
  if (format == OutputFormat::none)
    return;
  const Impl &m = *impl_;
  dealii::TimerOutput::Scope scope(m.timer, "output");
  if (dealii::Utilities::MPI::this_mpi_process(m.comm) == 0)
    std::filesystem::create_directories(directory);
  MPI_Barrier(m.comm);

  dealii::PETScWrappers::MPI::Vector displacement(m.owned_dofs, m.relevant_dofs, m.comm);
  displacement = m.solution;

  dealii::DataOut<3> data_out;
  data_out.attach_dof_handler(*m.dof_handler);
  const std::vector<std::string> names(3, "displacement");
  const std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
      interpretation(3, dealii::DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(displacement, names, dealii::DataOut<3>::type_dof_data, interpretation);

  // Kept alive until the patches are built: DataOut holds references.
  PointFields point_fields(m);
  point_fields.add_to(data_out);

  if (format == OutputFormat::hdf5 || format == OutputFormat::both) {
    data_out.build_patches(*m.mapping, 1);
    // Keep duplicate vertices: the cell-wise fields are discontinuous.
    dealii::DataOutBase::DataOutFilter filter(dealii::DataOutBase::DataOutFilterFlags(false, true));
    data_out.write_filtered_data(filter);
    const std::string h5 = basename + ".h5";
    data_out.write_hdf5_parallel(filter, (directory / h5).string(), m.comm);
    std::vector<dealii::XDMFEntry> entries{data_out.create_xdmf_entry(filter, h5, 0.0, m.comm)};
    data_out.write_xdmf_file(entries, (directory / (basename + ".xdmf")).string(), m.comm);
  }
  if (format == OutputFormat::vtu || format == OutputFormat::both) {
    data_out.build_patches(*m.mapping, m.parameters.element_degree);
    data_out.write_vtu_with_pvtu_record(directory.string() + "/", basename, 0, m.comm, 4);
  }
}

void FreeBodyProblem::write_fields(const std::filesystem::path &stem,
                                   const std::string &label) const {
  (void)label; // the stem already names the state (e.g. fields-onset)
  write_fields(stem.parent_path().empty() ? std::filesystem::path(".") : stem.parent_path(),
               stem.filename().string(), impl_->parameters.output_format);
}

} // namespace roche::solver
