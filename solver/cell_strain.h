#pragma once
// The strain of the displacement at the quadrature points of one cell, and the shape-function
// gradients there: the part the residual and the tangent assembly share (solver/assembly.cc).

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/petsc_vector.h>

#include <vector>

namespace roche::solver {

class CellStrain {
public:
  CellStrain(const dealii::FESystem<3> &fe, const dealii::Mapping<3> &mapping,
             const dealii::Quadrature<3> &quadrature)
      : values(mapping, fe, quadrature, dealii::update_gradients)
      , n_dofs_(fe.n_dofs_per_cell())
      , indices(n_dofs_)
      , u_cell(n_dofs_)
      , grad(n_dofs_)
      , component_(n_dofs_) {
    for (unsigned i = 0; i < n_dofs_; ++i)
      component_[i] = fe.system_to_component_index(i).first;
  }

  /// Moves to `cell` and reads its displacement values from the ghosted vector `u`.
  void reinit(const dealii::DoFHandler<3>::active_cell_iterator &cell,
              const dealii::PETScWrappers::MPI::Vector &u) {
    values.reinit(cell);
    cell->get_dof_indices(indices);
    u.extract_subvector_to(indices.begin(), indices.end(), u_cell.begin());
  }

  /// Moves to `cell` without reading a displacement (the tangent needs only the gradients).
  void reinit(const dealii::DoFHandler<3>::active_cell_iterator &cell) {
    values.reinit(cell);
    cell->get_dof_indices(indices);
  }

  /// The shape-function gradients at quadrature point q into shape_grad(i).
  void gradients_at(unsigned q) {
    for (unsigned i = 0; i < n_dofs_; ++i)
      grad[i] = values.shape_grad(i, q);
  }

  /// The strain at quadrature point q; afterwards shape_grad(i) holds the gradients there.
  dealii::SymmetricTensor<2, 3> at(unsigned q) {
    dealii::Tensor<2, 3> du;
    for (unsigned i = 0; i < n_dofs_; ++i) {
      grad[i] = values.shape_grad(i, q);
      du[component_[i]] += u_cell[i] * grad[i];
    }
    return dealii::symmetrize(du);
  }

  const dealii::Tensor<1, 3> &shape_grad(unsigned i) const { return grad[i]; }
  unsigned component(unsigned i) const { return component_[i]; }
  unsigned n_dofs() const { return n_dofs_; }
  const std::vector<dealii::types::global_dof_index> &dof_indices() const { return indices; }

private:
  dealii::FEValues<3> values;
  unsigned n_dofs_;
  std::vector<dealii::types::global_dof_index> indices;
  std::vector<double> u_cell;
  std::vector<dealii::Tensor<1, 3>> grad;
  std::vector<unsigned> component_;
};

} // namespace roche::solver
