// parallel::fullydistributed::Triangulation of a Phobos-DEEVE ellipsoid mesh on 2 processes:
// every cell owned exactly once, the curved volume summed over owners equals the serial one.
#include "base/errors.h"
#include "mesh/body_shape.h"
#include "mesh/dealii_triangulation.h"
#include "mesh/gmsh_mesher.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>

#include <gtest/gtest.h>

using namespace roche::mesh;

TEST(DistributedTriangulation, ErrorsOnRankZeroReachEveryRank) {
  ShapeParameters s;
  s.kind = ShapeParameters::Kind::ellipsoid;
  MeshParameters p;
  p.element_size = 1; // 1 m: far too many cells, an InputError on rank 0
  p.cache = false;
  EXPECT_THROW(build_or_load_mesh(load_body_shape(s), p, "", MPI_COMM_WORLD), roche::InputError);
}

TEST(DistributedTriangulation, CellsAndCurvedVolume) {
  ShapeParameters s;
  s.kind = ShapeParameters::Kind::ellipsoid;
  MeshParameters p;
  p.element_size = 4e3;
  p.geometry = MeshParameters::Geometry::quadratic;
  // Only rank 0 meshes (gmsh gives different meshes on different ranks); the others get its
  // mesh.
  p.cache = false;
  const TetMesh rank0_mesh = build_or_load_mesh(load_body_shape(s), p, "", MPI_COMM_WORLD);

  dealii::parallel::fullydistributed::Triangulation<3> tria(MPI_COMM_WORLD);
  const TetMesh mesh = create_triangulation(rank0_mesh, tria);
  EXPECT_EQ(tria.n_global_active_cells(), mesh.n_cells());

  const dealii::MappingFE<3> mapping(dealii::FE_SimplexP<3>(2));
  dealii::FE_SimplexP<3> fe(1);
  const dealii::QGaussSimplex<3> quadrature(4);
  dealii::FEValues<3> values(mapping, fe, quadrature, dealii::update_JxW_values);
  double local = 0;
  std::size_t owned = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned()) {
      ++owned;
      values.reinit(cell);
      for (unsigned q = 0; q < quadrature.size(); ++q)
        local += values.JxW(q);
    }
  const double volume = dealii::Utilities::MPI::sum(local, MPI_COMM_WORLD);
  EXPECT_EQ(dealii::Utilities::MPI::sum(owned, MPI_COMM_WORLD), mesh.n_cells());
  EXPECT_NEAR(volume / mesh.report.mesh_volume, 1.0, 1e-12);
  if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1) {
    EXPECT_LT(owned, mesh.n_cells());
  }
}

int main(int argc, char **argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
