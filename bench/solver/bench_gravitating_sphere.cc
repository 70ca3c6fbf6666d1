// Error of the self-gravitating elastic sphere against its closed form (docs/solver.md §6.1,
// §7.1) at one element degree, one mesh level and one linear solver, with wall times and peak
// memory: one configuration of the speed-against-error study (bench/run-all, docs/performance.md).
// The mesh and the closed form are those of tests/solver/test_gravitating_sphere.cc, so the
// study and the test measure the same thing; the test asserts the rates, this program times them.
//
//   mpirun -np 2 bench_gravitating_sphere --degree 2 --level 2 --solver cg-gamg
//
// Prints one JSON object on one line (rank 0): DOFs, h, the relative L2 stress error, the max
// nodal displacement error, volume error, iterations, wall times, summed peak memory.
#include "solver/free_body_problem.h"
#include "solver_test_support.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/tria.h>

#include <sys/resource.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

using namespace roche;

namespace {

// The sphere of the test: R = 10 km, Phobos' density, E = 100 MPa, nu = 0.25.
constexpr double R = 10e3, rho = 1861, E = 1e8, nu = 0.25;

double summed_peak_memory_mb(MPI_Comm comm) {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return dealii::Utilities::MPI::sum(usage.ru_maxrss / 1024.0, comm);
}

int usage_error(const std::string &message) {
  std::cerr << "bench_gravitating_sphere: " << message
            << "\nusage: bench_gravitating_sphere --degree 1|2 --level N "
               "[--solver cg-gamg|mumps|...]\n";
  return 2;
}

} // namespace

int main(int argc, char **argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  unsigned degree = 2, level = 1;
  std::string solver_name = "cg-gamg";
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (i + 1 >= argc)
      return usage_error("missing value after " + key);
    const std::string value = argv[i + 1];
    if (key == "--degree")
      degree = static_cast<unsigned>(std::stoul(value));
    else if (key == "--level")
      level = static_cast<unsigned>(std::stoul(value));
    else if (key == "--solver")
      solver_name = value;
    else
      return usage_error("unknown option " + key);
  }
  if (degree < 1 || degree > 2)
    return usage_error("--degree must be 1 or 2");

  const double t0 = MPI_Wtime();
  dealii::Triangulation<3> mesh;
  solver::test::make_ball(mesh, R, level);
  solver::SolverParameters prm;
  prm.element_degree = degree;
  prm.linear_solver = solver::parse_linear_solver(solver_name);
  solver::BodyLoads loads;
  loads.density = rho;
  loads.self_gravity = std::make_shared<solver::test::SphereGravity>(rho);
  const double t_mesh = MPI_Wtime() - t0;
  solver::FreeBodyProblem problem(comm, mesh, prm, solver::test::elastic_law(E, nu), loads,
                                  solver::ellipsoid_projection(R, R, R));
  const solver::SolveResult result = problem.solve(0, 1);
  const double wall = MPI_Wtime() - t0;

  // Errors over the locally owned cells and nodes, reduced over the processes.
  double e2 = 0, s2 = 0, du = 0, umax = 0;
  problem.for_each_quadrature_point([&](const solver::QuadraturePointView &p) {
    const auto exact = solver::test::gravitating_sphere_stress(p.x, R, rho, nu);
    e2 += dealii::Utilities::fixed_power<2>((p.stress - exact).norm()) * p.JxW;
    s2 += dealii::Utilities::fixed_power<2>(exact.norm()) * p.JxW;
  });
  problem.for_each_node([&](const dealii::Point<3> &x, const dealii::Tensor<1, 3> &u) {
    const auto exact = solver::test::gravitating_sphere_displacement(x, R, rho, E, nu);
    du = std::max(du, (u - exact).norm());
    umax = std::max(umax, exact.norm());
  });
  e2 = dealii::Utilities::MPI::sum(e2, comm);
  s2 = dealii::Utilities::MPI::sum(s2, comm);
  du = dealii::Utilities::MPI::max(du, comm);
  umax = dealii::Utilities::MPI::max(umax, comm);
  const double memory = summed_peak_memory_mb(comm);
  const auto info = problem.info();

  if (root) {
    std::ostringstream json;
    json << std::setprecision(10) << "{\"degree\": " << degree << ", \"level\": " << level
         << ", \"solver\": \"" << result.linear_solver
         << "\", \"n_processes\": " << info.n_processes << ", \"n_cells\": " << info.n_cells
         << ", \"n_dofs\": " << info.n_dofs
         << ", \"h_m\": " << std::cbrt(info.volume / info.n_cells)
         << ", \"converged\": " << (result.converged ? "true" : "false")
         << ", \"stress_error\": " << std::sqrt(e2 / s2)
         << ", \"displacement_error\": " << du / umax
         << ", \"volume_error\": " << info.volume / (4.0 / 3 * M_PI * R * R * R) - 1
         << ", \"linear_iterations\": " << result.linear_iterations << ", \"mesh_s\": " << t_mesh
         << ", \"setup_s\": " << info.setup_time << ", \"assembly_s\": " << result.assembly_time
         << ", \"solve_s\": " << result.solve_time << ", \"wall_s\": " << wall
         << ", \"peak_memory_mb\": " << memory << "}";
    std::cout << json.str() << std::endl;
  }
  return result.converged ? 0 : 1;
}
