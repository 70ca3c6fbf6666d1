# Tests of the free-body FE solver against closed forms (docs/solver.md §5). Small meshes; the
# larger versions are benchmarks (bench/solver).
add_library(roche_solver_test_support STATIC solver_test_support.cc field_file_probe.cc)
target_link_libraries(roche_solver_test_support PUBLIC roche_solver roche_materials roche_loads
                                                       roche_analytic)
roche_use_dealii(roche_solver_test_support)

roche_add_gtest(test_solver
  SOURCES test_main_mpi.cc test_gravitating_sphere.cc test_hollow_sphere.cc
          test_free_ellipsoid.cc test_solver_interface.cc test_layered_body.cc
  LIBS roche_solver_test_support
  DEALII
  LABELS solver)

roche_add_mpi_gtest(test_solver_mpi NP 2
  SOURCES test_main_mpi.cc test_mpi_consistency.cc test_field_output.cc
  LIBS roche_solver_test_support
  LABELS solver)

# `roche solve` end to end on a coarse ellipsoid: fields and summary written; bad distance fails
# with one line.
roche_add_cli_test(solve_ellipsoid EXPECT_FILES solve-summary.json fields/solve-2.200.xdmf
                   fields/solve-2.200.h5
                   EXPECT_OUTPUT "load 1: converged"
                   ARGS solve cases/phobos-ellipsoid/phobos-ellipsoid.prm --distance 2.2
                        --set "Mesh/Element size (km)=4" --set "Orbit/Ramp increments=2")
roche_add_cli_test(solve_bad_distance EXPECT_ERROR "--distance must be a positive distance"
                   ARGS solve cases/phobos-ellipsoid/phobos-ellipsoid.prm --distance -1)

# `roche run` of a layered body (Loads/Core shape): the coarse Phobos DEEVE with a 4 km core at
# 3000 kg/m^3 runs to the end and the elements carry the layered mass rho V + (rho_c - rho) V_c
# = 1861 (4/3 pi 12.95 11.30 9.16 km^3) + 1139 (4/3 pi 4^3 km^3) = 1.0754441e16 kg (printed to 8
# digits: the pattern holds it to 1e-7 relative).
roche_add_cli_test(run_layered_core EXPECT_FILES summary.json steps.csv
                   EXPECT_OUTPUT "layered body: mass 1\\.07544(40|41)[0-9]*e\\+16 kg \\(elements: 1\\.07544(40|41)[0-9]*e\\+16 kg"
                                 "density 1861 kg/m\\^3 outside, 3000 kg/m\\^3 in ellipsoid 4 x 4 x 4 km"
                   ARGS run cases/phobos-ellipsoid/phobos-ellipsoid.prm
                        --set "Mesh/Element size (km)=4" --set "Output/Plots=false"
                        --set "Loads/Core shape=ellipsoid" --set "Loads/Core semiaxes (km)=4, 4, 4"
                        --set "Loads/Core density (kg m-3)=3000")

# The elastic stress cycle from basis solves (roche cycle): the tidal sphere's closed form at two
# phases, the reconstruction against direct solves, the circular orbit's zero amplitude.
roche_add_gtest(test_elastic_cycle
  SOURCES test_main_mpi.cc test_elastic_cycle.cc
  LIBS roche_solver_test_support
  DEALII
  LABELS solver)
