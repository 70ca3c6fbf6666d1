#include "solver/free_body_problem.h"

#include "base/errors.h"
#include "loads/body_force.h"
#include "solver/cell_strain.h"
#include "solver/free_body_problem_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/fe/mapping_fe_field.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace roche::solver {

using dealii::Point;
using dealii::SymmetricTensor;
using dealii::Tensor;

SurfaceProjection ellipsoid_projection(double a, double b, double c) {
  if (!(a > 0 && b > 0 && c > 0))
    throw InputError("ellipsoid_projection: semiaxes must be > 0");
  return [a, b, c](const Point<3> &p) {
    const double s =
        std::sqrt(p[0] * p[0] / (a * a) + p[1] * p[1] / (b * b) + p[2] * p[2] / (c * c));
    return s > 0 ? Point<3>(p / s) : p;
  };
}

namespace {

Tensor<1, 3> cross(const Tensor<1, 3> &a, const Tensor<1, 3> &b) {
  Tensor<1, 3> r;
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
  return r;
}

bool is_plastic(materials::ReturnRegion region) {
  return region != materials::ReturnRegion::elastic;
}

} // namespace

FreeBodyProblem::Impl::Impl(MPI_Comm comm_, const SolverParameters &parameters_,
                            std::shared_ptr<const materials::StressUpdate> material_,
                            BodyLoads loads_, SurfaceProjection projection_)
    : comm(comm_)
    , parameters(parameters_)
    , material(std::move(material_))
    , loads(std::move(loads_))
    , projection(std::move(projection_))
    , pcout(std::cout, dealii::Utilities::MPI::this_mpi_process(comm_) == 0)
    , timer(comm_, pcout, dealii::TimerOutput::never, dealii::TimerOutput::wall_times) {}

// ---------------------------------------------------------------------------------------------
// Setup
// ---------------------------------------------------------------------------------------------

void FreeBodyProblem::Impl::setup_mesh(const dealii::Triangulation<3> &mesh) {
  for (const auto &cell : mesh.active_cell_iterators())
    if (!cell->is_artificial() && !cell->reference_cell().is_simplex())
      throw InputError("the solver needs a mesh of tetrahedra");
  if (dynamic_cast<const dealii::parallel::TriangulationBase<3> *>(&mesh) != nullptr) {
    triangulation = &mesh;
    return;
  }
  // A serial mesh, the same on every process: partition it (METIS) and keep each process's
  // part with one layer of ghosts. Check "the same" (gmsh does not mesh identically on every
  // process; a mismatch would deadlock or silently mix two meshes).
  {
    double local[5] = {static_cast<double>(mesh.n_active_cells()),
                       static_cast<double>(mesh.n_vertices()), 0, 0, 0};
    for (const auto &v : mesh.get_vertices())
      for (int d = 0; d < 3; ++d)
        local[2 + d] += v[d] * (1 + d);
    double low[5], high[5];
    dealii::Utilities::MPI::min(dealii::ArrayView<const double>(local, 5), comm,
                                dealii::ArrayView<double>(low, 5));
    dealii::Utilities::MPI::max(dealii::ArrayView<const double>(local, 5), comm,
                                dealii::ArrayView<double>(high, 5));
    for (int i = 0; i < 5; ++i)
      if (low[i] != high[i])
        throw ComputationError("the serial mesh given to the solver differs between MPI "
                               "processes (" +
                               std::to_string(static_cast<long>(low[0])) + " vs " +
                               std::to_string(static_cast<long>(high[0])) +
                               " cells): build it on one process and send it to the others");
  }
  dealii::Triangulation<3> copy;
  copy.copy_triangulation(mesh);
  own_triangulation = std::make_unique<dealii::parallel::fullydistributed::Triangulation<3>>(comm);
  // Curved geometry travels as manifold objects (mesh/dealii_triangulation.h): copy them.
  for (const auto id : mesh.get_manifold_ids())
    if (id != dealii::numbers::flat_manifold_id)
      own_triangulation->set_manifold(id, mesh.get_manifold(id));
  const unsigned n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  if (n_ranks > 1)
    dealii::GridTools::partition_triangulation(n_ranks, copy);
  const auto description =
      dealii::TriangulationDescription::Utilities::create_description_from_triangulation(copy,
                                                                                         comm);
  own_triangulation->create_triangulation(description);
  triangulation = own_triangulation.get();
}

void FreeBodyProblem::Impl::setup_dofs() {
  const unsigned degree = parameters.element_degree;
  fe = std::make_unique<dealii::FESystem<3>>(dealii::FE_SimplexP<3>(degree), 3);
  dof_handler = std::make_unique<dealii::DoFHandler<3>>(*triangulation);
  dof_handler->distribute_dofs(*fe);
  owned_dofs = dof_handler->locally_owned_dofs();
  dealii::DoFTools::extract_locally_relevant_dofs(*dof_handler, relevant_dofs);
  constraints.clear();
  constraints.reinit(relevant_dofs);
  constraints.close();

  // GAMG block size 3 needs a node's three components at consecutive DoFs 3k, 3k+1, 3k+2 and
  // ownership ranges of whole nodes (design.md §11): check it instead of assuming it.
  if (!owned_dofs.is_contiguous() || owned_dofs.n_elements() % 3 != 0 ||
      (owned_dofs.n_elements() > 0 && owned_dofs.nth_index_in_set(0) % 3 != 0))
    throw ComputationError("DoF ownership does not consist of whole nodes: block size 3 invalid");
  std::vector<dealii::types::global_dof_index> indices(fe->n_dofs_per_cell());
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      cell->get_dof_indices(indices);
      for (unsigned i = 0; i < indices.size(); ++i)
        if (indices[i] % 3 != fe->system_to_component_index(i).first)
          throw ComputationError("DoF numbering does not interleave the three displacement "
                                 "components: block size 3 invalid");
    }

  // Node positions. Degree 2: from the mesh's manifold (mid-edge nodes of a quadratic mesh on
  // the surface; the flat manifold gives the straight positions), then boundary nodes moved
  // onto the exact surface when a projection is given. Degree 1: the vertices. The mapping is
  // the isoparametric one through these positions, so the rigid modes built from them are
  // exactly in the discrete null space.
  bool curved_manifold = false;
  for (const auto id : triangulation->get_manifold_ids())
    curved_manifold = curved_manifold || id != dealii::numbers::flat_manifold_id;
  curved = degree == 2 && parameters.curved_boundary && (projection || curved_manifold);
  if (!curved)
    projection = nullptr;
  node_positions.reinit(dof_handler->n_dofs());
  {
    dealii::MappingFE<3> linear(dealii::FE_SimplexP<3>(curved ? 2 : 1));
    dealii::Quadrature<3> support(fe->get_unit_support_points());
    dealii::FEValues<3> values(linear, *fe, support, dealii::update_quadrature_points);
    // Boundary DoFs from the faces' own DoF lists (FiniteElement::has_support_on_face() of
    // an FESystem of FE_SimplexP answers true for every DoF in deal.II 9.4).
    std::vector<bool> on_boundary;
    if (curved) {
      on_boundary.assign(dof_handler->n_dofs(), false);
      std::vector<dealii::types::global_dof_index> face_indices(fe->n_dofs_per_face(0));
      for (const auto &cell : dof_handler->active_cell_iterators())
        if (!cell->is_artificial())
          for (const unsigned f : cell->face_indices())
            if (cell->face(f)->at_boundary()) {
              cell->face(f)->get_dof_indices(face_indices);
              for (const auto i : face_indices)
                on_boundary[i] = true;
            }
    }
    for (const auto &cell : dof_handler->active_cell_iterators()) {
      if (cell->is_artificial())
        continue;
      values.reinit(cell);
      cell->get_dof_indices(indices);
      for (unsigned i = 0; i < indices.size(); ++i) {
        Point<3> p = values.quadrature_point(i);
        if (curved && projection && on_boundary[indices[i]])
          p = projection(p);
        node_positions[indices[i]] = p[fe->system_to_component_index(i).first];
      }
    }
  }
  if (curved)
    mapping = std::make_unique<dealii::MappingFEField<3, 3, dealii::Vector<double>>>(
        *dof_handler, node_positions);
  else
    mapping = std::make_unique<dealii::MappingFE<3>>(dealii::FE_SimplexP<3>(1));

  quadrature = std::make_unique<dealii::QGaussSimplex<3>>(degree + 1);
  face_quadrature = std::make_unique<dealii::QGaussSimplex<2>>(degree + 1);

  dealii::DynamicSparsityPattern dsp(relevant_dofs);
  dealii::DoFTools::make_sparsity_pattern(*dof_handler, dsp, constraints, false);
  dealii::SparsityTools::distribute_sparsity_pattern(dsp, owned_dofs, comm, relevant_dofs);
  matrix.reinit(owned_dofs, owned_dofs, dsp, comm);
  solution.reinit(owned_dofs, comm);
  committed_solution.reinit(owned_dofs, comm);
  external_load.reinit(owned_dofs, comm);
  residual.reinit(owned_dofs, comm);
  increment.reinit(owned_dofs, comm);
  previous_solution.reinit(owned_dofs, comm);
  committed_load.reinit(owned_dofs, comm);
  previous_load.reinit(owned_dofs, comm);
  ghosted.reinit(owned_dofs, relevant_dofs, comm);
}

void FreeBodyProblem::Impl::setup_quadrature_points() {
  n_q = quadrature->size();
  dealii::FEValues<3> values(*mapping, *fe, *quadrature,
                             dealii::update_quadrature_points | dealii::update_JxW_values);
  cell_offset.assign(triangulation->n_active_cells(), std::numeric_limits<unsigned>::max());
  unsigned n_owned = 0;
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned())
      cell_offset[cell->active_cell_index()] = n_q * n_owned++;
  points.assign(static_cast<std::size_t>(n_q) * n_owned, QuadraturePointData());

  double local[4] = {0, 0, 0, 0}; // volume, first moments
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      values.reinit(cell);
      const unsigned first = cell_offset[cell->active_cell_index()];
      for (unsigned q = 0; q < n_q; ++q) {
        auto &pt = points[first + q];
        pt.x = values.quadrature_point(q);
        pt.JxW = values.JxW(q);
        if (!(pt.JxW > 0))
          throw ComputationError("a mapped tetrahedron has a non-positive Jacobian (inverted "
                                 "or degenerate element)");
        local[0] += pt.JxW;
        for (int d = 0; d < 3; ++d)
          local[1 + d] += pt.x[d] * pt.JxW;
      }
    }
  double global[4];
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local, 4), comm,
                              dealii::ArrayView<double>(global, 4));
  info.volume = global[0];
  if (!loads.density_field) {
    // Uniform density: one value everywhere (kept apart from the field path below so that a
    // homogeneous body gives the same bits as before the field existed).
    const double given = loads.density;
    if (loads.mass > 0)
      loads.density = loads.mass / info.volume;
    info.mass = loads.density * global[0];
    info.centre_of_mass =
        Point<3>(global[1] / global[0], global[2] / global[0], global[3] / global[0]);
    info.density_scale = loads.density / given;
    for (auto &pt : points)
      pt.density = loads.density;
  } else {
    // Density field, evaluated once per quadrature point; mass, centre of mass (and every
    // later load, inertia and mass-weighted sum) use it. A mass correction rescales the whole
    // field by mass / int rho dV over the element geometry.
    double moments[4] = {0, 0, 0, 0}; // mass, first mass moments
    for (auto &pt : points) {
      pt.density = loads.density_field(pt.x);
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
    double total[4];
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(moments, 4), comm,
                                dealii::ArrayView<double>(total, 4));
    const double scale = loads.mass > 0 ? loads.mass / total[0] : 1.0;
    for (auto &pt : points)
      pt.density *= scale;
    info.mass = scale * total[0];
    info.density_scale = scale;
    info.centre_of_mass = Point<3>(total[1] / total[0], total[2] / total[0], total[3] / total[0]);
  }

  // Self-gravity does not depend on the distance: evaluate it once, here (design.md §3), at
  // the quadrature points, or at the nodes and interpolated with the element's own basis
  // (about 6x fewer evaluations of an exact polyhedral field for P2; docs/solver.md §3.3).
  if (loads.self_gravity) {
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
}

void FreeBodyProblem::Impl::setup_rigid_modes() {
  // Support points of the owned DoFs, from the same node positions the mapping uses: the modes
  // are then exactly in the discrete null space (isoparametric or affine elements).
  const unsigned n_local = owned_dofs.n_elements();
  const auto first = n_local > 0 ? owned_dofs.nth_index_in_set(0) : 0;
  std::vector<std::array<double, 3>> coordinates(n_local);
  std::vector<unsigned> components(n_local);
  for (unsigned i = 0; i < n_local; ++i) {
    const auto node = (first + i) / 3 * 3;
    coordinates[i] = {node_positions[node], node_positions[node + 1], node_positions[node + 2]};
    components[i] = (first + i) % 3;
  }
  modes = std::make_unique<RigidBodyModes>(comm, static_cast<PetscInt>(dof_handler->n_dofs()),
                                           static_cast<PetscInt>(first), coordinates, components);
  modes->attach_to(matrix);

  // Mass-weighted constraints m_k = M r_k, assembled from the interpolated modes.
  std::array<dealii::PETScWrappers::MPI::Vector, 6> mode_ghosted, mass_weighted;
  for (unsigned k = 0; k < 6; ++k) {
    dealii::PETScWrappers::MPI::Vector owned(owned_dofs, comm);
    const PetscScalar *a;
    VecGetArrayRead(modes->mode(k), &a);
    for (unsigned i = 0; i < n_local; ++i)
      owned[first + i] = a[i];
    VecRestoreArrayRead(modes->mode(k), &a);
    owned.compress(dealii::VectorOperation::insert);
    mode_ghosted[k].reinit(owned_dofs, relevant_dofs, comm);
    mode_ghosted[k] = owned;
    mass_weighted[k].reinit(owned_dofs, comm);
  }
  dealii::FEValues<3> values(*mapping, *fe, *quadrature,
                             dealii::update_values | dealii::update_JxW_values);
  const unsigned n_dofs = fe->n_dofs_per_cell();
  std::vector<dealii::types::global_dof_index> indices(n_dofs);
  dealii::Vector<double> cell_vector(n_dofs);
  std::vector<double> mode_cell(n_dofs);
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      values.reinit(cell);
      cell->get_dof_indices(indices);
      for (unsigned k = 0; k < 6; ++k) {
        cell_vector = 0;
        mode_ghosted[k].extract_subvector_to(indices.begin(), indices.end(), mode_cell.begin());
        for (unsigned q = 0; q < n_q; ++q) {
          Tensor<1, 3> r;
          for (unsigned j = 0; j < n_dofs; ++j)
            r[fe->system_to_component_index(j).first] += mode_cell[j] * values.shape_value(j, q);
          const double w =
              points[cell_offset[cell->active_cell_index()] + q].density * values.JxW(q);
          for (unsigned i = 0; i < n_dofs; ++i)
            cell_vector[i] +=
                w * r[fe->system_to_component_index(i).first] * values.shape_value(i, q);
        }
        constraints.distribute_local_to_global(cell_vector, indices, mass_weighted[k]);
      }
    }
  std::array<Vec, 6> m;
  for (unsigned k = 0; k < 6; ++k) {
    mass_weighted[k].compress(dealii::VectorOperation::add);
    m[k] = mass_weighted[k];
  }
  modes->set_mass_weighted_constraints(m);
}

// ---------------------------------------------------------------------------------------------
// Loads
// ---------------------------------------------------------------------------------------------

LoadBalance FreeBodyProblem::Impl::assemble_external_load(double distance, double load_factor) {
  dealii::TimerOutput::Scope scope(timer, "load assembly");
  const Point<3> xc = info.centre_of_mass;

  // Body force at the quadrature points.
  for (auto &pt : points) {
    Tensor<1, 3> b = pt.self_gravity;
    if (loads.orbital_field) {
      const loads::Vec3 a =
          loads.orbital_field->acceleration(loads::Vec3(pt.x[0], pt.x[1], pt.x[2]), distance);
      for (int d = 0; d < 3; ++d)
        b[d] += a[d];
    }
    pt.body_force = load_factor * b;
  }

  // Tractions at the face quadrature points (kept for the assembly below).
  struct FacePoint {
    Point<3> x;
    double JxW;
    Tensor<1, 3> t;
  };
  std::vector<std::vector<FacePoint>> face_points;
  std::vector<std::pair<dealii::DoFHandler<3>::active_cell_iterator, unsigned>> faces;
  if (!loads.tractions.empty()) {
    dealii::FEFaceValues<3> face_values(*mapping, *fe, *face_quadrature,
                                        dealii::update_quadrature_points |
                                            dealii::update_normal_vectors |
                                            dealii::update_JxW_values);
    for (const auto &cell : dof_handler->active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            for (const auto &traction : loads.tractions)
              if (cell->face(f)->boundary_id() == traction.boundary_id) {
                face_values.reinit(cell, f);
                std::vector<FacePoint> fp(face_values.n_quadrature_points);
                for (unsigned q = 0; q < fp.size(); ++q) {
                  fp[q].x = face_values.quadrature_point(q);
                  fp[q].JxW = face_values.JxW(q);
                  fp[q].t = load_factor * traction.traction(fp[q].x, face_values.normal_vector(q));
                }
                faces.emplace_back(cell, f);
                face_points.push_back(std::move(fp));
              }
  }

  // Net force and torque about the discrete centre of mass; inertia tensor.
  double local[6 + 2 + 9] = {};
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  auto accumulate = [&](const Point<3> &x, const Tensor<1, 3> &f, double *sums) {
    const Tensor<1, 3> r = x - xc;
    const Tensor<1, 3> torque = cross(r, f);
    for (int d = 0; d < 3; ++d) {
      sums[d] += f[d];
      sums[3 + d] += torque[d];
    }
    sums[6] += f.norm();
    sums[7] += r.norm() * f.norm();
  };
  for (const auto &pt : points) {
    accumulate(pt.x, pt.density * pt.JxW * pt.body_force, local);
    const Tensor<1, 3> r = pt.x - xc;
    const double w = pt.density * pt.JxW;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        local[8 + 3 * i + j] += w * ((i == j ? r.norm_square() : 0.0) - r[i] * r[j]);
  }
  for (const auto &fp : face_points)
    for (const auto &p : fp)
      accumulate(p.x, p.JxW * p.t, local);
  double global[17];
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local, 17), comm,
                              dealii::ArrayView<double>(global, 17));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      inertia(i, j) = global[8 + 3 * i + j];

  LoadBalance balance;
  const Eigen::Vector3d force(global[0], global[1], global[2]);
  const Eigen::Vector3d torque(global[3], global[4], global[5]);
  balance.net_force = force.norm();
  balance.net_torque = torque.norm();
  balance.force_scale = global[6];
  balance.torque_scale = global[7];
  balance.removed_force_fraction = global[6] > 0 ? force.norm() / global[6] : 0;
  balance.removed_torque_fraction = global[7] > 0 ? torque.norm() / global[7] : 0;

  if (loads.equilibrate && info.mass > 0) {
    // Inertia relief: b <- b - a0 - alpha x (x - x_c), with M a0 = F and J alpha = T.
    const Eigen::Vector3d a0 = force / info.mass;
    const Eigen::Vector3d alpha = inertia.ldlt().solve(torque);
    Tensor<1, 3> a0t, alphat;
    for (int d = 0; d < 3; ++d) {
      a0t[d] = a0[d];
      alphat[d] = alpha[d];
    }
    double check_local[8] = {};
    for (auto &pt : points) {
      pt.body_force -= a0t + cross(alphat, pt.x - xc);
      accumulate(pt.x, pt.density * pt.JxW * pt.body_force, check_local);
    }
    for (const auto &fp : face_points)
      for (const auto &p : fp)
        accumulate(p.x, p.JxW * p.t, check_local);
    double check_global[8];
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(check_local, 8), comm,
                                dealii::ArrayView<double>(check_global, 8));
    balance.residual_force =
        Eigen::Vector3d(check_global[0], check_global[1], check_global[2]).norm();
    balance.residual_torque =
        Eigen::Vector3d(check_global[3], check_global[4], check_global[5]).norm();
  } else {
    balance.residual_force = balance.net_force;
    balance.residual_torque = balance.net_torque;
  }

  // Assemble F_ext.
  external_load = 0;
  const unsigned n_dofs = fe->n_dofs_per_cell();
  std::vector<dealii::types::global_dof_index> indices(n_dofs);
  dealii::Vector<double> cell_vector(n_dofs);
  dealii::FEValues<3> values(*mapping, *fe, *quadrature, dealii::update_values);
  std::vector<unsigned> component(n_dofs);
  for (unsigned i = 0; i < n_dofs; ++i)
    component[i] = fe->system_to_component_index(i).first;
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      values.reinit(cell);
      cell->get_dof_indices(indices);
      cell_vector = 0;
      const unsigned first = cell_offset[cell->active_cell_index()];
      for (unsigned q = 0; q < n_q; ++q) {
        const auto &pt = points[first + q];
        const Tensor<1, 3> f = pt.density * pt.JxW * pt.body_force;
        for (unsigned i = 0; i < n_dofs; ++i)
          cell_vector[i] += f[component[i]] * values.shape_value(i, q);
      }
      constraints.distribute_local_to_global(cell_vector, indices, external_load);
    }
  if (!faces.empty()) {
    dealii::FEFaceValues<3> face_values(*mapping, *fe, *face_quadrature, dealii::update_values);
    for (std::size_t k = 0; k < faces.size(); ++k) {
      face_values.reinit(faces[k].first, faces[k].second);
      faces[k].first->get_dof_indices(indices);
      cell_vector = 0;
      for (unsigned q = 0; q < face_points[k].size(); ++q) {
        const Tensor<1, 3> f = face_points[k][q].JxW * face_points[k][q].t;
        for (unsigned i = 0; i < n_dofs; ++i)
          cell_vector[i] += f[component[i]] * face_values.shape_value(i, q);
      }
      constraints.distribute_local_to_global(cell_vector, indices, external_load);
    }
  }
  external_load.compress(dealii::VectorOperation::add);
  // What round-off left of the rigid content goes too: the system must be consistent.
  if (loads.equilibrate)
    modes->project_out(external_load);
  return balance;
}

// ---------------------------------------------------------------------------------------------
// Residual and tangent
// ---------------------------------------------------------------------------------------------

double FreeBodyProblem::Impl::assemble_residual(const dealii::PETScWrappers::MPI::Vector &u,
                                                bool &all_elastic) {
  dealii::TimerOutput::Scope scope(timer, "residual assembly");
  ghosted = u;
  residual = 0;
  CellStrain cell_strain(*fe, *mapping, *quadrature);
  const unsigned n_dofs = cell_strain.n_dofs();
  dealii::Vector<double> cell_vector(n_dofs);
  bool elastic = true;
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      cell_strain.reinit(cell, ghosted);
      cell_vector = 0;
      const unsigned first = cell_offset[cell->active_cell_index()];
      for (unsigned q = 0; q < n_q; ++q) {
        auto &pt = points[first + q];
        pt.strain = cell_strain.at(q);
        const materials::StressUpdateResult r = material->update(pt.strain, pt.committed);
        pt.stress = r.stress;
        pt.trial = r.state;
        pt.region = r.region;
        pt.utilisation = r.utilisation;
        pt.yield_value = r.yield_value;
        elastic = elastic && !is_plastic(r.region);
        const Tensor<2, 3> sigma = r.stress;
        for (unsigned i = 0; i < n_dofs; ++i)
          cell_vector[i] -= (sigma * cell_strain.shape_grad(i))[cell_strain.component(i)] * pt.JxW;
      }
      constraints.distribute_local_to_global(cell_vector, cell_strain.dof_indices(), residual);
    }
  residual.compress(dealii::VectorOperation::add);
  residual += external_load;
  all_elastic = dealii::Utilities::MPI::min(elastic ? 1 : 0, comm) == 1;
  return residual.l2_norm();
}

void FreeBodyProblem::Impl::assemble_matrix(const dealii::PETScWrappers::MPI::Vector &u,
                                            bool &all_elastic) {
  dealii::TimerOutput::Scope scope(timer, "matrix assembly");
  ghosted = u;
  matrix = 0;
  CellStrain cell_strain(*fe, *mapping, *quadrature);
  const unsigned n_dofs = cell_strain.n_dofs();
  dealii::FullMatrix<double> cell_matrix(n_dofs, n_dofs);
  std::vector<double> stress_of(9 * n_dofs); // D : eps(phi_j) JxW, 3 x 3 per shape function
  const bool symmetric = material->symmetric_tangent();
  bool elastic = true;
  for (const auto &cell : dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      cell_strain.reinit(cell, ghosted);
      cell_matrix = 0;
      const unsigned first = cell_offset[cell->active_cell_index()];
      for (unsigned q = 0; q < n_q; ++q) {
        const auto &pt = points[first + q];
        const materials::StressUpdateResult r = material->update(cell_strain.at(q), pt.committed);
        elastic = elastic && !is_plastic(r.region);
        const double w = pt.JxW;
        // K_ij = eps(phi_i) : D : eps(phi_j); eps(phi_i) = sym(e_ci (x) g_i), so the double
        // contraction with the stress D : eps(phi_j) is the c_i-th entry of that stress . g_i.
        // Plain copy of D (the SymmetricTensor<4> accessors are slow in inner loops).
        double D[3][3][3][3];
        for (unsigned m = 0; m < 3; ++m)
          for (unsigned n = 0; n < 3; ++n)
            for (unsigned c = 0; c < 3; ++c)
              for (unsigned k = 0; k < 3; ++k)
                D[m][n][c][k] = r.tangent[m][n][c][k];
        // D : sym(e_c (x) g) = sum_k D[.][.][c][k] g_k (minor symmetry of D); only its row c_i
        // is needed below: s_j[c_i][k] for the three components c_i.
        for (unsigned j = 0; j < n_dofs; ++j) {
          const unsigned c = cell_strain.component(j);
          const Tensor<1, 3> &g = cell_strain.shape_grad(j);
          const double g0 = g[0] * w, g1 = g[1] * w, g2 = g[2] * w;
          for (unsigned m = 0; m < 3; ++m)
            for (unsigned n = 0; n < 3; ++n)
              stress_of[9 * j + 3 * m + n] =
                  D[m][n][c][0] * g0 + D[m][n][c][1] * g1 + D[m][n][c][2] * g2;
        }
        // K_ij += eps(phi_i) : D : eps(phi_j) = (s_j . g_i)[c_i].
        for (unsigned i = 0; i < n_dofs; ++i) {
          const unsigned ci = cell_strain.component(i);
          const Tensor<1, 3> &g = cell_strain.shape_grad(i);
          const double g0 = g[0], g1 = g[1], g2 = g[2];
          double *row = &cell_matrix(i, 0);
          for (unsigned j = symmetric ? i : 0; j < n_dofs; ++j) {
            const double *s = &stress_of[9 * j + 3 * ci];
            row[j] += s[0] * g0 + s[1] * g1 + s[2] * g2;
          }
        }
      }
      if (symmetric)
        for (unsigned i = 0; i < n_dofs; ++i)
          for (unsigned j = 0; j < i; ++j)
            cell_matrix(i, j) = cell_matrix(j, i);
      constraints.distribute_local_to_global(cell_matrix, cell_strain.dof_indices(), matrix);
    }
  matrix.compress(dealii::VectorOperation::add);
  all_elastic = dealii::Utilities::MPI::min(elastic ? 1 : 0, comm) == 1;
}

void FreeBodyProblem::Impl::compute_statistics(SolveResult &result) {
  double local_sum[4] = {0, 0, 0, 0}; // volume plastic, volume yielded, util * vol, volume
  double local_max[4] = {0, 0, 0, 0}; // util, acc, d acc, |u|
  for (const auto &pt : points) {
    local_sum[0] += is_plastic(pt.region) ? pt.JxW : 0;
    local_sum[1] += pt.trial.accumulated_plastic_strain > 0 ? pt.JxW : 0;
    local_sum[2] += pt.utilisation * pt.JxW;
    local_sum[3] += pt.JxW;
    local_max[0] = std::max(local_max[0], pt.utilisation);
    local_max[1] = std::max(local_max[1], pt.trial.accumulated_plastic_strain);
    local_max[2] = std::max(local_max[2], pt.trial.accumulated_plastic_strain -
                                              pt.committed.accumulated_plastic_strain);
  }
  {
    const PetscScalar *a;
    PetscInt n;
    VecGetLocalSize(solution, &n);
    VecGetArrayRead(solution, &a);
    for (PetscInt i = 0; i + 2 < n; i += 3)
      local_max[3] = std::max(local_max[3],
                              std::sqrt(a[i] * a[i] + a[i + 1] * a[i + 1] + a[i + 2] * a[i + 2]));
    VecRestoreArrayRead(solution, &a);
  }
  // Volume averages of |u| and |u - u_committed|.
  double local_u[2] = {0, 0};
  {
    dealii::PETScWrappers::MPI::Vector change(solution);
    change -= committed_solution;
    dealii::PETScWrappers::MPI::Vector change_ghosted(owned_dofs, relevant_dofs, comm);
    change_ghosted = change;
    ghosted = solution;
    dealii::FEValues<3> values(*mapping, *fe, *quadrature, dealii::update_values);
    const dealii::FEValuesExtractors::Vector displacement(0);
    std::vector<Tensor<1, 3>> u_q(n_q), du_q(n_q);
    for (const auto &cell : dof_handler->active_cell_iterators())
      if (cell->is_locally_owned()) {
        values.reinit(cell);
        values[displacement].get_function_values(ghosted, u_q);
        values[displacement].get_function_values(change_ghosted, du_q);
        const unsigned first = cell_offset[cell->active_cell_index()];
        for (unsigned q = 0; q < n_q; ++q) {
          local_u[0] += u_q[q].norm() * points[first + q].JxW;
          local_u[1] += du_q[q].norm() * points[first + q].JxW;
        }
      }
  }
  double sum[4], max[4], u_sum[2];
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local_u, 2), comm,
                              dealii::ArrayView<double>(u_sum, 2));
  result.displacement_norm = u_sum[0] / info.volume;
  result.displacement_increment_norm = u_sum[1] / info.volume;
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local_sum, 4), comm,
                              dealii::ArrayView<double>(sum, 4));
  dealii::Utilities::MPI::max(dealii::ArrayView<const double>(local_max, 4), comm,
                              dealii::ArrayView<double>(max, 4));
  result.plastic_volume_fraction = sum[0] / sum[3];
  result.yielded_volume_fraction = sum[1] / sum[3];
  result.mean_utilisation = sum[2] / sum[3];
  result.max_utilisation = max[0];
  result.max_accumulated_plastic_strain = max[1];
  result.max_plastic_strain_increment = max[2];
  result.max_displacement = max[3];
}

// ---------------------------------------------------------------------------------------------
// Public interface
// ---------------------------------------------------------------------------------------------

FreeBodyProblem::FreeBodyProblem(MPI_Comm comm, const dealii::Triangulation<3, 3> &mesh,
                                 const SolverParameters &parameters,
                                 std::shared_ptr<const materials::StressUpdate> material,
                                 BodyLoads loads, SurfaceProjection surface_projection)
    : impl_(std::make_unique<Impl>(comm, parameters, std::move(material), std::move(loads),
                                   std::move(surface_projection))) {
  const double t0 = MPI_Wtime();
  parameters.validate();
  if (!impl_->material)
    throw InputError("FreeBodyProblem: no material");
  if (!(impl_->loads.density > 0) && !impl_->loads.density_field)
    throw InputError("FreeBodyProblem: density must be > 0 (or a density field given)");
  {
    dealii::TimerOutput::Scope scope(impl_->timer, "setup");
    impl_->setup_mesh(mesh);
    impl_->setup_dofs();
  }
  {
    dealii::TimerOutput::Scope scope(impl_->timer, "setup quadrature + self-gravity");
    impl_->setup_quadrature_points();
  }
  {
    dealii::TimerOutput::Scope scope(impl_->timer, "setup rigid modes + solver");
    impl_->setup_rigid_modes();
    impl_->linear_solver = std::make_unique<LinearSolver>(
        comm, impl_->parameters, *impl_->modes, static_cast<PetscInt>(impl_->dof_handler->n_dofs()),
        impl_->material->symmetric_tangent());
  }
  auto &info = impl_->info;
  info.n_processes = dealii::Utilities::MPI::n_mpi_processes(comm);
  info.n_cells = impl_->triangulation->n_global_active_cells();
  info.n_dofs = impl_->dof_handler->n_dofs();
  info.n_quadrature_points =
      dealii::Utilities::MPI::sum(static_cast<unsigned long>(impl_->points.size()), comm);
  info.degree = parameters.element_degree;
  info.mapping = impl_->curved ? "quadratic (isoparametric, boundary nodes on the surface)"
                               : "linear (straight-sided)";
  info.linear_solver = to_string(impl_->linear_solver->chosen_kind());
  info.setup_time = dealii::Utilities::MPI::max(MPI_Wtime() - t0, comm);
}

FreeBodyProblem::~FreeBodyProblem() = default;

StepResult FreeBodyProblem::solve_at(double distance, double load_factor) {
  const SolveResult r = solve(distance, load_factor);
  StepResult s;
  s.converged = r.converged;
  s.failure_reason = r.failure_reason;
  s.newton_iterations = r.newton_iterations;
  s.linear_iterations = r.linear_iterations;
  s.final_residual = r.final_residual;
  s.plastic_volume_fraction = r.plastic_volume_fraction;
  s.max_utilisation = r.max_utilisation;
  s.mean_utilisation = r.mean_utilisation;
  s.max_displacement = r.max_displacement;
  s.displacement_norm = r.displacement_norm;
  s.displacement_increment_norm = r.displacement_increment_norm;
  s.plastic_strain_increment = r.max_plastic_strain_increment;
  s.max_accumulated_plastic_strain = r.max_accumulated_plastic_strain;
  s.predictor_factor = r.predictor_factor;
  s.assembly_seconds = r.assembly_time;
  s.linear_solve_seconds = r.solve_time;
  return s;
}

const SolveResult &FreeBodyProblem::last_solve() const {
  return impl_->last_solve;
}

namespace {
constexpr double predictor_residual_slack = 3;
} // namespace

SolveResult FreeBodyProblem::solve(double distance, double load_factor) {
  Impl &m = *impl_;
  const double t_start = MPI_Wtime();
  const auto &prm = m.parameters;
  SolveResult result;
  result.distance = distance;
  result.load_factor = load_factor;
  result.linear_solver = to_string(m.linear_solver->chosen_kind());
  m.last_converged = false;
  m.has_trial = true;
  double assembly_time = 0, solve_time = 0;

  try {
    double t0 = MPI_Wtime();
    result.load_balance = m.assemble_external_load(distance, load_factor);
    result.load_norm = m.external_load.l2_norm();

    m.solution = m.committed_solution;
    bool all_elastic = false;
    double r = m.assemble_residual(m.solution, all_elastic);
    // Secant predictor: along a monotone load path the displacement change is close to the
    // previous one scaled by the load change, so most of the plastic zone's growth is
    // predicted instead of found by Newton. Kept unless its residual exceeds that of the
    // committed start by more than `predictor_residual_slack`: near collapse the guess is
    // closer to the solution although points pushed past the cone raise ||R|| (4 km DEEVE run:
    // slack 1 -> 3 cut the Newton iterations of the last 12 attempts from 46 to 33).
    if (prm.secant_predictor) {
      dealii::PETScWrappers::MPI::Vector guess(m.committed_solution);
      double factor = 0;
      if (m.secant_prediction(guess, factor)) {
        bool guess_elastic = false;
        const double r_guess = m.assemble_residual(guess, guess_elastic);
        if (std::isfinite(r_guess) && r_guess < predictor_residual_slack * r) {
          m.solution = guess;
          r = r_guess;
          all_elastic = guess_elastic;
          result.predictor_factor = factor;
        } else {
          r = m.assemble_residual(m.solution, all_elastic); // trial states back at u_committed
        }
      }
    }
    assembly_time += MPI_Wtime() - t0;
    const double reference =
        result.load_norm > 0 ? result.load_norm : std::max(r, std::numeric_limits<double>::min());
    const double target = prm.residual_tolerance * reference;
    double last_increment = std::numeric_limits<double>::infinity();
    double previous_residual = 0, forcing = prm.maximum_forcing;
    bool last_step_nonmonotone = false;
    std::string method;

    for (unsigned it = 0;; ++it) {
      NewtonIteration entry;
      entry.iteration = it;
      entry.residual = r;
      entry.relative_residual = r / reference;
      if (!std::isfinite(r)) {
        result.failure_reason = "non-finite residual at Newton iteration " + std::to_string(it);
        result.history.push_back(entry);
        break;
      }
      if (r <= target) {
        result.converged = true;
        result.convergence_criterion = "residual";
        result.history.push_back(entry);
        break;
      }
      const double u_norm = m.solution.l2_norm();
      if (it > 0 && last_increment <= prm.increment_tolerance * u_norm && r <= 100 * target) {
        result.converged = true;
        result.convergence_criterion = "increment (stagnated residual)";
        result.history.push_back(entry);
        break;
      }
      if (it >= prm.max_newton_iterations) {
        result.failure_reason = "no convergence in " + std::to_string(it) +
                                " Newton iterations (relative residual " +
                                std::to_string(r / reference) + ")";
        result.history.push_back(entry);
        break;
      }

      // Tangent: the elastic matrix (and its preconditioner) are reused while every point
      // stays elastic, so an elastic body is assembled and factorised once per mesh.
      t0 = MPI_Wtime();
      const bool reuse = m.matrix_valid && m.matrix_elastic && all_elastic;
      if (!reuse) {
        bool elastic_at_assembly = false;
        m.assemble_matrix(m.solution, elastic_at_assembly);
        m.matrix_valid = true;
        m.matrix_elastic = elastic_at_assembly;
      }
      entry.tangent_reused = reuse;
      assembly_time += MPI_Wtime() - t0;

      t0 = MPI_Wtime();
      LinearSolveReport report;
      {
        dealii::TimerOutput::Scope scope(m.timer, "linear solve");
        m.increment = 0;
        // Stop at the linear tolerance or at a tenth of the Newton target, whichever comes
        // first: solving further cannot lower the next Newton residual. Inexact Newton
        // (Eisenstat & Walker 1996, choice 2 with gamma = 0.5, alpha = 2, and their
        // safeguard): while the residual falls slowly, an accurate linear solve is wasted.
        // Every point elastic: the problem is linear there, one accurate solve finishes it.
        // Non-symmetric tangents (non-associated flow, GMRES) keep accurate solves: with
        // inexact ones Newton stalled at a relative residual of 1e-3 on the psi = 0 DEEVE
        // (hard.non_associated_psi0), a false collapse at 2.037 instead of 2.022 R_M.
        double rtol = prm.linear_tolerance;
        if (prm.adaptive_linear_tolerance && !all_elastic && m.material->symmetric_tangent()) {
          if (it > 0) {
            const double ratio = r / previous_residual;
            const double safeguard = 0.5 * forcing * forcing;
            forcing = 0.5 * ratio * ratio;
            if (safeguard > 0.1)
              forcing = std::max(forcing, safeguard);
          }
          forcing = std::min(prm.maximum_forcing, forcing);
          rtol = std::max(prm.linear_tolerance, forcing);
        }
        report = m.linear_solver->solve(m.matrix, !reuse, m.residual, m.increment, rtol,
                                        0.1 * target, it > 0);
      }
      solve_time += MPI_Wtime() - t0;
      entry.linear_iterations = report.iterations;
      result.linear_iterations += report.iterations;
      method = report.method;
      if (report.method.rfind("mumps", 0) == 0)
        m.last_multipliers = report.multipliers;
      if (!report.converged) {
        result.failure_reason = "linear solver (" + report.method + ") failed: " + report.failure;
        result.history.push_back(entry);
        break;
      }

      // Backtracking line search on ||R||. ||R|| is not a merit function Newton must decrease
      // at every step (at the start of a load step the points at yield give an elastic
      // tangent, whose full step may raise ||R|| before Newton converges): if no trial
      // decreases it, the full step is taken once, but not twice in a row.
      t0 = MPI_Wtime();
      const double du_norm = m.increment.l2_norm();
      double alpha = 1;
      bool accepted = false;
      dealii::PETScWrappers::MPI::Vector start(m.solution);
      for (unsigned ls = 0; ls <= (prm.line_search ? prm.max_line_search_steps : 0); ++ls) {
        m.solution = start;
        m.solution.add(alpha, m.increment);
        bool elastic_now = false;
        const double r_try = m.assemble_residual(m.solution, elastic_now);
        if (!prm.line_search || (std::isfinite(r_try) && r_try < (1 - 1e-4 * alpha) * r)) {
          accepted = true;
          r = r_try;
          all_elastic = elastic_now;
          break;
        }
        alpha *= 0.5;
      }
      if (!accepted && !last_step_nonmonotone) {
        alpha = 1;
        m.solution = start;
        m.solution.add(1.0, m.increment);
        bool elastic_now = false;
        const double r_full = m.assemble_residual(m.solution, elastic_now);
        if (std::isfinite(r_full)) {
          accepted = true;
          r = r_full;
          all_elastic = elastic_now;
          entry.nonmonotone = true;
        }
      }
      last_step_nonmonotone = entry.nonmonotone;
      assembly_time += MPI_Wtime() - t0;
      if (!accepted) {
        result.failure_reason = "line search: the residual did not decrease in " +
                                std::to_string(prm.max_line_search_steps + 1) +
                                " trials (after a non-decreasing full step)";
        result.history.push_back(entry);
        break;
      }
      previous_residual = entry.residual;
      entry.step_length = alpha;
      entry.increment = alpha * du_norm;
      last_increment = entry.increment;
      result.history.push_back(entry);
    }
    if (!method.empty())
      result.linear_solver = method;
    result.newton_iterations = result.history.empty() ? 0 : result.history.back().iteration;
    result.final_residual = result.history.empty() ? 0 : result.history.back().relative_residual;
    if (result.converged) {
      // Report displacements relative to the body's mean rigid motion (mass-weighted).
      m.modes->remove_rigid_motion(m.solution);
      m.compute_statistics(result);
      if (!std::isfinite(result.max_displacement) || !std::isfinite(result.max_utilisation)) {
        result.converged = false;
        result.failure_reason = "non-finite field after convergence";
      }
    }
  } catch (const std::exception &e) {
    result.converged = false;
    result.failure_reason = std::string("exception: ") + e.what();
  }
  m.last_converged = result.converged;
  result.assembly_time = assembly_time;
  result.solve_time = solve_time;
  result.wall_time = MPI_Wtime() - t_start;
  m.last_solve = result;
  return result;
}

void FreeBodyProblem::commit() {
  Impl &m = *impl_;
  if (!m.last_converged)
    throw ComputationError("commit(): the last solve did not converge");
  m.previous_solution = m.committed_solution;
  m.previous_load = m.committed_load;
  m.committed_solution = m.solution;
  m.committed_load = m.external_load;
  ++m.n_commits;
  for (auto &pt : m.points) {
    pt.committed = pt.trial;
    pt.committed_strain = pt.strain;
    pt.committed_stress = pt.stress;
    pt.committed_utilisation = pt.utilisation;
    pt.committed_region = pt.region;
  }
  m.has_trial = false;
}

bool FreeBodyProblem::Impl::secant_prediction(dealii::PETScWrappers::MPI::Vector &guess,
                                              double &factor) const {
  if (n_commits < 2)
    return false;
  // Load change of this step against that of the last step: extrapolate only along (nearly)
  // the same direction, e.g. not from the load ramp at d0 into the first orbital step.
  dealii::PETScWrappers::MPI::Vector change(external_load), last_change(committed_load);
  change -= committed_load;
  last_change -= previous_load;
  const double last_norm2 = last_change * last_change;
  const double norm2 = change * change;
  if (!(last_norm2 > 0) || !(norm2 > 0))
    return false;
  const double dot = change * last_change;
  if (dot < 0.95 * std::sqrt(norm2 * last_norm2))
    return false;
  factor = dot / last_norm2;
  if (!(factor > 0) || factor > 4)
    return false;
  guess = committed_solution;
  guess.add(factor, committed_solution);
  guess.add(-factor, previous_solution);
  return true;
}

void FreeBodyProblem::rollback() {
  Impl &m = *impl_;
  m.solution = m.committed_solution;
  m.last_converged = false;
  for (auto &pt : m.points) {
    pt.trial = pt.committed;
    pt.strain = pt.committed_strain;
    pt.stress = pt.committed_stress;
    pt.utilisation = pt.committed_utilisation;
    pt.region = pt.committed_region;
  }
  m.has_trial = false;
}

void FreeBodyProblem::for_each_quadrature_point(
    const std::function<void(const QuadraturePointView &)> &f) const {
  const Impl &m = *impl_;
  QuadraturePointView view;
  for (const auto &cell : m.dof_handler->active_cell_iterators())
    if (cell->is_locally_owned()) {
      const unsigned first = m.cell_offset[cell->active_cell_index()];
      view.cell = cell->id();
      for (unsigned q = 0; q < m.n_q; ++q) {
        const auto &pt = m.points[first + q];
        view.q = q;
        view.x = pt.x;
        view.JxW = pt.JxW;
        view.density = pt.density;
        view.strain = pt.strain;
        view.stress = pt.stress;
        view.state = pt.trial;
        view.region = pt.region;
        view.utilisation = pt.utilisation;
        view.body_force = pt.body_force;
        f(view);
      }
    }
}

void FreeBodyProblem::for_each_node(
    const std::function<void(const Point<3> &, const Tensor<1, 3> &)> &f) const {
  const Impl &m = *impl_;
  const unsigned n_local = m.owned_dofs.n_elements();
  if (n_local == 0)
    return;
  const auto first = m.owned_dofs.nth_index_in_set(0);
  const PetscScalar *a;
  VecGetArrayRead(m.solution, &a);
  for (unsigned i = 0; i + 2 < n_local; i += 3) {
    const auto g = first + i;
    const Point<3> x(m.node_positions[g], m.node_positions[g + 1], m.node_positions[g + 2]);
    Tensor<1, 3> u;
    for (int d = 0; d < 3; ++d)
      u[d] = a[i + d];
    f(x, u);
  }
  VecRestoreArrayRead(m.solution, &a);
}

void FreeBodyProblem::set_linear_solver(LinearSolverKind kind) {
  impl_->linear_solver->set_kind(kind);
  impl_->info.linear_solver = to_string(impl_->linear_solver->chosen_kind());
}

std::array<double, 6> FreeBodyProblem::last_multipliers() const {
  return impl_->last_multipliers;
}

ProblemInfo FreeBodyProblem::info() const {
  return impl_->info;
}

const SolverParameters &FreeBodyProblem::parameters() const {
  return impl_->parameters;
}

MPI_Comm FreeBodyProblem::communicator() const {
  return impl_->comm;
}

std::string FreeBodyProblem::describe() const {
  const auto &i = impl_->info;
  std::ostringstream s;
  s << i.n_cells << " tetrahedra, P" << i.degree << " (" << i.n_dofs << " DOFs, "
    << i.n_quadrature_points << " quadrature points), " << i.mapping << " geometry, "
    << i.n_processes << " MPI process" << (i.n_processes > 1 ? "es" : "") << ", linear solver "
    << i.linear_solver << "; material: " << impl_->material->describe();
  return s.str();
}

void FreeBodyProblem::print_timing(std::ostream &out) const {
  const auto data = impl_->timer.get_summary_data(dealii::TimerOutput::total_wall_time);
  const bool root = dealii::Utilities::MPI::this_mpi_process(impl_->comm) == 0;
  for (const auto &[section, seconds] : data) {
    const double t = dealii::Utilities::MPI::max(seconds, impl_->comm);
    if (root)
      out << "  " << section << ": " << t << " s\n";
  }
}

} // namespace roche::solver
