// Limit pressure of the thick hollow sphere (a = 1, b = 2) under internal pressure by load
// stepping, for both element degrees and several meshes: the convergence of the collapse load
// and the locking of linear tetrahedra under isochoric flow (phi = 0, i.e. von Mises / Tresca,
// where P1 overestimates the limit load) compared with dilatant flow (phi = 30 deg).
//   bench_hollow_sphere_limit [--levels 0,1,2] [--degrees 1,2] [--phi 0,30]
#include "bench/common/parse_list.h"
#include "materials/make_stress_update.h"
#include "solver/free_body_problem.h"
#include "solver/load_ramp.h"
#include "solver_test_support.h"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace roche;

namespace {
using bench::parse_list;
} // namespace

int main(int argc, char **argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::vector<double> levels = {0, 1}, degrees = {1, 2}, phis = {0, 30};
  bool verbose = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--levels")
      levels = parse_list(argv[i + 1]);
    else if (key == "--degrees")
      degrees = parse_list(argv[i + 1]);
    else if (key == "--phi")
      phis = parse_list(argv[i + 1]);
    else if (key == "--verbose")
      verbose = std::string(argv[i + 1]) == "yes";
  }
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  constexpr double a = 1, b = 2, C = 1e5;
  if (root)
    std::cout << "# phi[deg]  degree  level  DOFs  p_FE/p_MC bracket  Newton total  wall[s]"
              << std::endl;
  for (const double phi_deg : phis)
    for (const double degree : degrees)
      for (const double level : levels) {
        const double t0 = MPI_Wtime();
        const double phi = phi_deg * M_PI / 180;
        dealii::Triangulation<3> mesh;
        solver::test::make_shell(mesh, a, b, static_cast<unsigned>(level));
        materials::MaterialParameters m;
        m.youngs_modulus = 1e8;
        m.poisson_ratio = 0.3;
        m.cohesion = C;
        m.friction_angle = m.dilatancy_angle = phi;
        const double p = solver::test::mohr_coulomb_sphere_limit_pressure(a, b, C, phi);
        solver::BodyLoads loads;
        loads.density = 1000;
        loads.tractions.push_back(
            {0, [p](const dealii::Point<3> &, const dealii::Tensor<1, 3> &n) { return -p * n; }});
        solver::SolverParameters prm;
        prm.element_degree = static_cast<unsigned>(degree);
        prm.max_newton_iterations = 25;
        solver::FreeBodyProblem problem(MPI_COMM_WORLD, mesh, prm, materials::make_stress_update(m),
                                        loads, solver::test::shell_projection(a, b));
        // 0.4 p_MC, then 0.2, halved on failure; locking elements may carry any load: give up
        // at 3 p_MC.
        solver::LoadRampSettings search;
        search.first_increment = 0.4;
        search.increment = 0.2;
        search.target = 3;
        search.min_increment = 0.002;
        unsigned newton = 0;
        const auto ramp = solver::ramp_load(
            problem, 0, search, [&](double load_factor, const solver::SolveResult &r) {
              newton += r.newton_iterations;
              if (!verbose || !root)
                return;
              std::cout << "    p/p_MC " << load_factor << (r.converged ? " ok" : " failed: ")
                        << r.failure_reason << "  f_p " << r.plastic_volume_fraction << "\n";
              for (const auto &it : r.history)
                std::cout << "      " << it.iteration << " " << it.relative_residual << " alpha "
                          << it.step_length << " its " << it.linear_iterations << "\n";
            });
        const double factor = ramp.load_factor, step = ramp.increment;
        if (root)
          std::cout << "  " << phi_deg << "  P" << degree << "  " << level << "  "
                    << problem.info().n_dofs << "  [" << std::setprecision(4) << factor << ", "
                    << factor + 2 * step << "]  " << newton << "  " << std::setprecision(3)
                    << MPI_Wtime() - t0 << std::endl;
      }
  return 0;
}
