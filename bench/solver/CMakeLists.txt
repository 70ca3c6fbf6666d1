# Benchmark of the free-body FE solver (elastic Phobos at several mesh sizes, both degrees).
add_executable(bench_free_body bench_free_body.cc)
target_link_libraries(bench_free_body PRIVATE roche_solver roche_loads roche_mesh roche_materials)
roche_use_dealii(bench_free_body)

# Limit pressure of the hollow sphere by load stepping: convergence and P1 locking.
if(TARGET roche_solver_test_support)
  add_executable(bench_hollow_sphere_limit bench_hollow_sphere_limit.cc)
  target_include_directories(bench_hollow_sphere_limit PRIVATE ${PROJECT_SOURCE_DIR}/tests/solver)
  target_link_libraries(bench_hollow_sphere_limit PRIVATE roche_solver_test_support)
  roche_use_dealii(bench_hollow_sphere_limit)

  # The self-gravitating elastic sphere against its closed form, one configuration per call
  # (degree, mesh level, linear solver): the sphere rows of the speed-against-error study.
  add_executable(bench_gravitating_sphere bench_gravitating_sphere.cc)
  target_include_directories(bench_gravitating_sphere PRIVATE ${PROJECT_SOURCE_DIR}/tests/solver)
  target_link_libraries(bench_gravitating_sphere PRIVATE roche_solver_test_support)
  roche_use_dealii(bench_gravitating_sphere)
endif()
