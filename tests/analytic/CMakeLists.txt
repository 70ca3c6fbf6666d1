roche_add_gtest(test_analytic
  SOURCES test_shape_integrals.cc test_roche_limits.cc test_holsapple.cc
          test_admissible_field_bound.cc test_elastic_first_yield.cc
  LIBS roche_analytic roche_materials roche_loads
  DEALII
  LABELS analytic)

# The roche binary end to end on the analytic commands, against closed forms recomputed in
# Debian's Python with numpy (check_analytic_cli.py): analytic.json keys and values, d_disrupt
# null with a reason, the default output folder, the 200 x 200 map's values, the map PNGs,
# print-parameters with allowed values, one-line errors naming file:line or the --set.
foreach(_check json_values bounds no_root default_output map_values map_png print_parameters
        error_locations)
  add_test(NAME analytic_cli.${_check}
           COMMAND ${ROCHE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_analytic_cli.py
                   --roche $<TARGET_FILE:roche> --source ${PROJECT_SOURCE_DIR}
                   --workdir ${PROJECT_BINARY_DIR}/tests/analytic-cli-output/${_check} ${_check}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(analytic_cli.${_check} PROPERTIES LABELS "cli;analytic" TIMEOUT 300)
endforeach()
