// Set-up of the free-body problem: partitioning, DoFs and node positions (isoparametric
// geometry), quadrature points, rigid-body modes. Once per mesh.
#include "base/errors.h"
#include "mesh/surface_distance.h"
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
#include <deal.II/lac/sparsity_tools.h>

#include <iostream>
#include <limits>

namespace roche::solver {

using dealii::Point;
using dealii::Tensor;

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
  // ownership ranges of whole nodes (docs/solver.md §4): check it instead of assuming it.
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
      }
    }
  static_cast<DiscreteBody &>(info) =
      measure_discrete_body(points, loads.density, loads.density_field, loads.mass, comm);
  measure_depths();
}

void FreeBodyProblem::Impl::measure_depths() {
  // The surface is the mesh boundary as straight triangles through its vertices (on the shape):
  // a depth is off by at most the sagitta of a boundary face, h^2 / (8 R), ~50 m at 2 km on
  // Phobos, far below any skin depth worth asking for. Every rank needs the whole surface.
  std::vector<double> local;
  for (const auto &cell : triangulation->active_cell_iterators())
    if (cell->is_locally_owned())
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          for (unsigned v = 0; v < 3; ++v)
            for (unsigned d = 0; d < 3; ++d)
              local.push_back(cell->face(f)->vertex(v)[d]);
  std::vector<std::array<double, 3>> corners;
  for (const auto &part : dealii::Utilities::MPI::all_gather(comm, local))
    for (std::size_t i = 0; i + 2 < part.size(); i += 3)
      corners.push_back({part[i], part[i + 1], part[i + 2]});
  if (corners.empty())
    return;
  const mesh::SurfaceDistance surface(corners);
  for (auto &pt : points)
    pt.depth = surface({pt.x[0], pt.x[1], pt.x[2]});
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

} // namespace roche::solver
