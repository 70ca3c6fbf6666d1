// The self-gravity cache: self-gravity does not depend on the orbital distance, so it is
// evaluated once per mesh and stored at the quadrature points (docs/solver.md §3.3).
#include "solver/free_body_problem_impl.h"

#include "base/errors.h"
#include "loads/body_force.h"

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>

#include <unordered_map>

namespace roche::solver {

using dealii::Tensor;

void FreeBodyProblem::Impl::cache_self_gravity() {
  // At the quadrature points, or at the nodes and interpolated with the element's own basis
  // (about 6x fewer evaluations of an exact polyhedral field for P2).
  if (!loads.self_gravity)
    return;
  const double t0 = MPI_Wtime();
  std::vector<loads::Vec3> xs;
  std::unordered_map<dealii::types::global_dof_index, unsigned> node_of_dof; // first DoF
  if (parameters.self_gravity_at_nodes) {
    std::vector<dealii::types::global_dof_index> indices(fe->n_dofs_per_cell());
    for (const auto &cell : dof_handler->active_cell_iterators())
      if (cell->is_locally_owned()) {
        cell->get_dof_indices(indices);
        for (const auto i : indices) {
          const auto node = i / 3 * 3;
          if (node_of_dof.emplace(node, static_cast<unsigned>(xs.size())).second)
            xs.emplace_back(node_positions[node], node_positions[node + 1],
                            node_positions[node + 2]);
        }
      }
  } else {
    xs.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      xs[i] = loads::Vec3(points[i].x[0], points[i].x[1], points[i].x[2]);
  }
  const std::vector<loads::Vec3> g = loads.self_gravity->acceleration(xs);
  if (g.size() != xs.size())
    throw ComputationError("self-gravity returned " + std::to_string(g.size()) +
                           " accelerations for " + std::to_string(xs.size()) + " points");
  if (parameters.self_gravity_at_nodes) {
    dealii::FEValues<3> shape(*mapping, *fe, *quadrature, dealii::update_values);
    std::vector<dealii::types::global_dof_index> indices(fe->n_dofs_per_cell());
    for (const auto &cell : dof_handler->active_cell_iterators())
      if (cell->is_locally_owned()) {
        shape.reinit(cell);
        cell->get_dof_indices(indices);
        const unsigned first = cell_offset[cell->active_cell_index()];
        for (unsigned q = 0; q < n_q; ++q) {
          Tensor<1, 3> gq;
          for (unsigned i = 0; i < indices.size(); ++i) {
            const unsigned c = fe->system_to_component_index(i).first;
            gq[c] += shape.shape_value(i, q) * g[node_of_dof.at(indices[i] / 3 * 3)][c];
          }
          points[first + q].self_gravity = gq;
        }
      }
  } else {
    for (std::size_t i = 0; i < points.size(); ++i)
      for (int d = 0; d < 3; ++d)
        points[i].self_gravity[d] = g[i][d];
  }
  info.self_gravity_points =
      dealii::Utilities::MPI::sum(static_cast<unsigned long>(xs.size()), comm);
  info.self_gravity_time = dealii::Utilities::MPI::max(MPI_Wtime() - t0, comm);
}

} // namespace roche::solver
