// Field output of FreeBodyProblem (its own translation unit: DataOut is heavy to compile).
// HDF5 + XDMF with patches of degree 1 (degree-2 simplex patches corrupt the heap in the
// HDF5 writer of deal.II 9.4, docs/developing.md#debian-stack); VTU with degree-2 patches on
// request.
#include "solver/free_body_problem.h"

#include "solver/free_body_problem_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>

#include "base/errors.h"

#include <cmath>
#include <filesystem>

namespace roche::solver {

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

  // Cell averages of the quadrature-point data.
  static const char *field_names[] = {"stress_xx",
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
                                      "yield_flag",
                                      "body_force_x",
                                      "body_force_y",
                                      "body_force_z",
                                      "subdomain"};
  constexpr unsigned n_fields = sizeof(field_names) / sizeof(field_names[0]);
  const unsigned n_cells = m.triangulation->n_active_cells();
  std::vector<dealii::Vector<float>> fields(n_fields, dealii::Vector<float>(n_cells));
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(m.comm);
  static const unsigned tensor_index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  for (const auto &cell : m.dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      const unsigned c = cell->active_cell_index();
      const unsigned first = m.cell_offset[c];
      double volume = 0;
      std::vector<double> sums(n_fields, 0.0);
      for (unsigned q = 0; q < m.n_q; ++q) {
        const auto &pt = m.points[first + q];
        const double w = pt.JxW;
        volume += w;
        for (unsigned k = 0; k < 6; ++k) {
          sums[k] += w * pt.trial.stress[tensor_index[k][0]][tensor_index[k][1]];
          sums[9 + k] +=
              w * pt.trial.history.plastic_strain[tensor_index[k][0]][tensor_index[k][1]];
        }
        sums[6] += w * dealii::trace(pt.trial.stress);
        const auto s = dealii::deviator(pt.trial.stress);
        sums[7] += w * std::sqrt(0.5 * (s * s));
        sums[8] += w * pt.trial.utilisation;
        sums[15] += w * pt.trial.history.accumulated_plastic_strain;
        sums[16] += w * (pt.trial.region != materials::ReturnRegion::elastic ? 1.0 : 0.0);
        for (unsigned d = 0; d < 3; ++d)
          sums[17 + d] += w * pt.body_force[d];
      }
      for (unsigned k = 0; k + 1 < n_fields; ++k)
        fields[k][c] = static_cast<float>(sums[k] / volume);
      fields[n_fields - 1][c] = static_cast<float>(rank);
    }
  for (unsigned k = 0; k < n_fields; ++k)
    data_out.add_data_vector(fields[k], field_names[k], dealii::DataOut<3>::type_cell_data);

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
