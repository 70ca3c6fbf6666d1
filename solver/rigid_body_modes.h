#pragma once
// The six rigid-body modes of a free body (three translations, three rotations) as PETSc
// vectors on the displacement DoFs (docs/theory.md#rigid-modes, docs/solver.md#null-space). They
// span the null space of the stiffness of an unsupported body: the linear solvers get them as null
// space (projected out of right-hand side and iterates) and as AMG near-null space; never are nodes
// pinned.
#include <petscmat.h>
#include <petscvec.h>

#include <array>
#include <vector>

namespace roche::solver {

class RigidBodyModes {
public:
  /// `support_points[i]` and `components[i]` belong to the i-th locally owned DoF (the owned
  /// DoFs are the contiguous global range [first, first + n_local)). The rotations are taken
  /// about the mean support point, then all six are orthonormalised (Euclidean inner product,
  /// modified Gram-Schmidt twice).
  RigidBodyModes(MPI_Comm comm, PetscInt n_global, PetscInt first,
                 const std::vector<std::array<double, 3>> &support_points,
                 const std::vector<unsigned> &components);
  ~RigidBodyModes();
  RigidBodyModes(const RigidBodyModes &) = delete;
  RigidBodyModes &operator=(const RigidBodyModes &) = delete;

  static constexpr unsigned n_modes = 6;

  /// Orthonormal basis r_k of the rigid motions (Euclidean).
  Vec mode(unsigned k) const { return modes_[k]; }
  MatNullSpace null_space() const { return null_space_; }

  /// Set null space, transpose null space and near-null space of `matrix`, and its block size
  /// 3 (the three components of a node are consecutive DoFs).
  void attach_to(Mat matrix) const;

  /// v <- v - sum_k (v . r_k) r_k: the part of v in the null space removed (right-hand sides).
  void project_out(Vec v) const;
  /// max_k |v . r_k| / |v|: how far v is from being orthogonal to the rigid motions.
  double relative_rigid_content(Vec v) const;

  /// Mass-weighted constraints: m_k = M r_k with the consistent mass matrix M (the caller
  /// assembles them). Afterwards remove_rigid_motion() makes the mass-weighted mean
  /// displacement and mean rotation of u vanish, i.e. sum_k c_k r_k with (m_k . r_l) c = m_k . u
  /// is subtracted: displacements are reported relative to the body's mean rigid motion.
  void set_mass_weighted_constraints(const std::array<Vec, 6> &m);
  bool has_mass_weighted_constraints() const { return mass_[0] != nullptr; }
  Vec mass_weighted_constraint(unsigned k) const { return mass_[k]; }
  void remove_rigid_motion(Vec u) const;

private:
  std::array<Vec, 6> modes_{};
  std::array<Vec, 6> mass_{};
  std::array<std::array<double, 6>, 6> gram_inverse_{}; ///< (m_k . r_l)^-1
  MatNullSpace null_space_ = nullptr;
};

} // namespace roche::solver
