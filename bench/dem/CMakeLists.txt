# DEM benchmark (never run by ctest): the paper's low-resolution Phobos through the full protocol.
#   cmake --build build --target bench_dem_phobos      (hours)
#   python3 bench/dem/phobos_dem.py --hours 0.5         (partial run + wall-time estimate)
add_custom_target(bench_dem_phobos
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/phobos_dem.py
          --roche $<TARGET_FILE:roche> --output ${PROJECT_BINARY_DIR}/bench/dem/phobos-dem
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS roche
  USES_TERMINAL)

# The same without the CLI, for partial runs:  build/bench/dem/bench_dem_phobos --hours 0.2
add_executable(bench_dem_phobos_direct bench_dem_phobos.cc)
target_link_libraries(bench_dem_phobos_direct PRIVATE roche_dem roche_mesh)
roche_use_dealii(bench_dem_phobos_direct)
set_target_properties(bench_dem_phobos_direct PROPERTIES OUTPUT_NAME bench_dem_phobos
                                                         RUNTIME_OUTPUT_DIRECTORY
                                                         ${PROJECT_BINARY_DIR}/bench/dem)

# Kernel timings on a saved pile (minimum thread CPU time of repeats, one thread):
#   build/bench/dem/bench_dem_kernels --load-pile pile.txt
add_executable(bench_dem_kernels bench_dem_kernels.cc)
target_link_libraries(bench_dem_kernels PRIVATE roche_dem)
roche_use_dealii(bench_dem_kernels)
set_target_properties(bench_dem_kernels PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                   ${PROJECT_BINARY_DIR}/bench/dem)
