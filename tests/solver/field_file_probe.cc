#include "field_file_probe.h"

#include <deal.II/base/tensor.h>

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>

namespace roche::solver::test {

namespace {

template <typename T>
std::vector<T> read_dataset(hid_t file, const std::string &name, hid_t type) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0)
    throw std::runtime_error("no dataset '" + name + "' in the field file");
  const hid_t space = H5Dget_space(set);
  std::vector<T> data(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Sclose(space);
  H5Dclose(set);
  return data;
}

} // namespace

FieldFileProbe::FieldFileProbe(const std::string &h5, const std::vector<std::string> &fields) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot open " + h5);
  nodes_ = read_dataset<double>(file, "nodes", H5T_NATIVE_DOUBLE);
  cells_ = read_dataset<unsigned>(file, "cells", H5T_NATIVE_UINT);
  for (const auto &name : fields)
    fields_[name] = read_dataset<double>(file, name, H5T_NATIVE_DOUBLE);
  H5Fclose(file);
}

std::vector<std::pair<std::size_t, std::array<double, 4>>>
FieldFileProbe::locate(const dealii::Point<3> &x) const {
  std::vector<std::pair<std::size_t, std::array<double, 4>>> found;
  for (std::size_t c = 0; c < cells_.size(); c += 4) {
    dealii::Point<3> v[4];
    for (unsigned k = 0; k < 4; ++k)
      for (unsigned d = 0; d < 3; ++d)
        v[k][d] = nodes_[3 * cells_[c + k] + d];
    // Barycentric coordinates: x - v0 = J (l1, l2, l3).
    dealii::Tensor<2, 3> J;
    for (unsigned k = 0; k < 3; ++k)
      for (unsigned d = 0; d < 3; ++d)
        J[d][k] = v[k + 1][d] - v[0][d];
    const dealii::Tensor<1, 3> l = dealii::invert(J) * (x - v[0]);
    const std::array<double, 4> w{1 - l[0] - l[1] - l[2], l[0], l[1], l[2]};
    if (*std::min_element(w.begin(), w.end()) > -1e-9)
      found.emplace_back(c, w);
  }
  if (found.empty())
    throw std::runtime_error("no cell of the field file contains the probe point");
  return found;
}

double FieldFileProbe::value(const std::string &name, const dealii::Point<3> &x) const {
  const auto &f = fields_.at(name);
  double sum = 0;
  const auto cells = locate(x);
  for (const auto &[c, w] : cells)
    for (unsigned k = 0; k < 4; ++k)
      sum += w[k] * f[cells_[c + k]];
  return sum / static_cast<double>(cells.size());
}

std::vector<std::string> FieldFileProbe::stress_fields() {
  return {"stress_xx", "stress_yy", "stress_zz", "stress_xy", "stress_xz", "stress_yz"};
}

dealii::SymmetricTensor<2, 3> FieldFileProbe::stress(const dealii::Point<3> &x) const {
  static const unsigned index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  const auto names = stress_fields();
  const auto cells = locate(x);
  dealii::SymmetricTensor<2, 3> s;
  for (unsigned n = 0; n < 6; ++n) {
    const auto &f = fields_.at(names[n]);
    double sum = 0;
    for (const auto &[c, w] : cells)
      for (unsigned k = 0; k < 4; ++k)
        sum += w[k] * f[cells_[c + k]];
    s[index[n][0]][index[n][1]] = sum / static_cast<double>(cells.size());
  }
  return s;
}

} // namespace roche::solver::test
