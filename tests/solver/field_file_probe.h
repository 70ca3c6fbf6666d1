#pragma once
// Reads back a field file written by FreeBodyProblem::write_fields (HDF5, duplicate vertices
// kept: every tetrahedron has its own four nodes, so discontinuous fields survive) and evaluates
// its fields at a point the way a viewer does: linear interpolation in the tetrahedron that
// contains it.
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace roche::solver::test {

class FieldFileProbe {
public:
  /// Reads the mesh ("nodes", "cells") and the scalar datasets `fields` of `h5`.
  FieldFileProbe(const std::string &h5, const std::vector<std::string> &fields);
  unsigned long n_cells() const { return cells_.size() / 4; }
  /// Node indices of the tetrahedra, four per cell.
  const std::vector<unsigned> &cells() const { return cells_; }
  /// The values of a dataset read at construction, one per node.
  const std::vector<double> &field(const std::string &name) const { return fields_.at(name); }
  /// Field `name` at x, averaged over every tetrahedron that contains x (a point on a shared
  /// face, edge or vertex lies in several). Throws std::runtime_error when none contains it.
  double value(const std::string &name, const dealii::Point<3> &x) const;
  /// The stress tensor from the six datasets stress_xx ... stress_yz, the same way.
  dealii::SymmetricTensor<2, 3> stress(const dealii::Point<3> &x) const;

  /// The names of the six stress datasets, in the order xx, yy, zz, xy, xz, yz.
  static std::vector<std::string> stress_fields();

private:
  std::vector<double> nodes_;
  std::vector<unsigned> cells_;
  std::map<std::string, std::vector<double>> fields_;
  /// The weights of the vertices of every cell containing x: (first node, barycentric).
  std::vector<std::pair<std::size_t, std::array<double, 4>>>
  locate(const dealii::Point<3> &x) const;
};

} // namespace roche::solver::test
