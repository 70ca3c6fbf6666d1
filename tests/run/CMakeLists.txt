# `roche run` and `roche sweep` end to end on coarse meshes (tests/run/check_run.py);
# two_mesh_error_estimate: the error bars of Accuracy/Error estimate = two-mesh;
# resume_integrity: --resume refuses a changed case (unless --force), a damaged checkpoint and
# files of two runs, each with one line.
foreach(_check cohesionless_ellipsoid cohesion_ordering determinism_and_resume
               resume_integrity sweep_with_impossible_case two_mesh_error_estimate)
  add_test(NAME run.${_check}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py
                   $<TARGET_FILE:roche> ${_check} ${PROJECT_BINARY_DIR}/tests/run-output/${_check}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(run.${_check} PROPERTIES LABELS "run" TIMEOUT 1500)
endforeach()

# Bad input fails before any work, with one line.
roche_add_cli_test(run_error_unreadable_shape EXPECT_ERROR "no/such/shape.obj"
                   ARGS run --set "Body/Shape file=no/such/shape.obj" cases/phobos/phobos.prm)
roche_add_cli_test(run_error_end_beyond_start EXPECT_ERROR "Orbit/End distance"
                   ARGS run --set "Orbit/End distance (primary radii)=3" cases/phobos/phobos.prm)
roche_add_cli_test(run_error_resume_without_checkpoint EXPECT_ERROR "--resume: no checkpoint"
                   ARGS run --resume cases/phobos-ellipsoid/phobos-ellipsoid.prm)

# The limit-analysis bracket of the ellipsoid against the FE collapse at 4 and 40 kPa,
# `roche critical-cohesion` on the 4 km DEEVE at one distance, and the cohesive first yield of P1
# and P2 against the exact elastic ellipsoid (tests/run/check_bounds.py).
foreach(_check collapse_within_bounds critical_cohesion_deeve first_yield_exact)
  add_test(NAME run.${_check}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_bounds.py
                   $<TARGET_FILE:roche> ${_check} ${PROJECT_BINARY_DIR}/tests/run-output/${_check}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(run.${_check} PROPERTIES LABELS "run" TIMEOUT 600)
endforeach()

# critical-cohesion: bad options fail before any run, with one line naming the option.
roche_add_cli_test(critical_cohesion_error_distance_text EXPECT_ERROR "--distances: 'two'"
                   ARGS critical-cohesion --distances 1.8,two
                        cases/phobos-ellipsoid/phobos-ellipsoid.prm)
roche_add_cli_test(critical_cohesion_error_distance_range EXPECT_ERROR "--distances: 3.5"
                   ARGS critical-cohesion --distances 3.5
                        cases/phobos-ellipsoid/phobos-ellipsoid.prm)
roche_add_cli_test(critical_cohesion_error_jobs EXPECT_ERROR "-j: '0'"
                   ARGS critical-cohesion -j 0 cases/phobos-ellipsoid/phobos-ellipsoid.prm)
roche_add_cli_test(critical_cohesion_error_jobs_text EXPECT_ERROR "-j: 'two'"
                   ARGS critical-cohesion -j two cases/phobos-ellipsoid/phobos-ellipsoid.prm)

# `roche cycle` on the 4 km DEEVE (tests/run/check_cycle.py): e = 0 gives zero amplitude and the
# static stress of `roche solve`; the amplitude is linear in small e (ratio within 1 %); N vs 2N
# phases agree within the sampling bound 1 - cos(pi/N).
foreach(_check circular_is_static linear_in_e phase_convergence)
  add_test(NAME run.cycle_${_check}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cycle.py
                   $<TARGET_FILE:roche> ${_check} ${PROJECT_BINARY_DIR}/tests/run-output/cycle_${_check}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(run.cycle_${_check} PROPERTIES LABELS "run" TIMEOUT 600)
endforeach()

# roche cycle: bad options fail before any work, with one line.
roche_add_cli_test(cycle_error_bad_distance EXPECT_ERROR "--distance must be a positive"
                   ARGS cycle --distance abc cases/phobos-ellipsoid/phobos-ellipsoid.prm)
# Without --distance the start distance is the semi-major axis; 0.9 R1 is inside the primary
# (refused for every command of a case, naming the parameter: app/case_checks.*).
roche_add_cli_test(cycle_error_start_inside_primary
                   EXPECT_ERROR "Orbit/Start distance \\(primary radii\\) = 0.9 puts the body inside Mars"
                   ARGS cycle --set "Orbit/Start distance (primary radii)=0.9"
                        --set "Orbit/End distance (primary radii)=0.5"
                        cases/phobos-ellipsoid/phobos-ellipsoid.prm)
roche_add_cli_test(cycle_error_negative_distance EXPECT_ERROR "--distance must be a positive"
                   ARGS cycle --distance -2 cases/phobos-ellipsoid/phobos-ellipsoid.prm)
roche_add_cli_test(cycle_error_inside_primary EXPECT_ERROR "periapsis .* is inside the primary"
                   ARGS cycle --distance 1.01 --set "Orbit/Eccentricity=0.05"
                        cases/phobos-ellipsoid/phobos-ellipsoid.prm)
roche_add_cli_test(cycle_error_phases EXPECT_ERROR "--phases must be a whole number"
                   ARGS cycle --distance 2.76 --phases 3 cases/phobos-ellipsoid/phobos-ellipsoid.prm)

# `roche run` on an eccentric orbit (tests/run/check_cyclic_run.py): the static path unchanged,
# the cyclic onset and collapse between d and d / (1 - e), bisected to the tolerance.
add_test(NAME run.cyclic_run
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cyclic_run.py
                 $<TARGET_FILE:roche> ${PROJECT_BINARY_DIR}/tests/run-output/cyclic_run
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(run.cyclic_run PROPERTIES LABELS "run" TIMEOUT 900)
