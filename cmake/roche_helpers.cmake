# Helpers shared by the module and test CMakeLists.

# deal.II as an interface target (deal_ii_setup_target uses the plain link signature, which
# cannot mix with PUBLIC/PRIVATE). Release library, deal.II's flags minus debug info.
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG}) # imports deal.ii / deal.ii.g with their dependencies
endif()
if(NOT TARGET roche_dealii)
  add_library(roche_dealii INTERFACE)
  target_include_directories(roche_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
  separate_arguments(_roche_dealii_flags UNIX_COMMAND "${DEAL_II_CXX_FLAGS} ${DEAL_II_CXX_FLAGS_RELEASE}")
  list(FILTER _roche_dealii_flags EXCLUDE REGEX "^-g$|^-ffile-prefix-map|^-pedantic$|^-O2$")
  # -Wmissing-braces (in deal.II's set) flags every brace-elided std::array initialiser, which
  # C++14 made valid; it buried real warnings under ~300 false ones.
  # ROCHE_OPTIMISATION: -O2, but -O1 in the sanitized build (scripts/test-sanitized).
  set(ROCHE_OPTIMISATION -O2 CACHE STRING "Optimisation of the targets that use deal.II")
  target_compile_options(roche_dealii INTERFACE ${_roche_dealii_flags} ${ROCHE_OPTIMISATION}
                                                -Wno-missing-braces)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # deal.II's flags are GCC's; clang (the sanitized build) knows some of them under no name.
    target_compile_options(roche_dealii INTERFACE -Wno-unknown-warning-option
                                                  -Wno-ignored-optimization-argument)
  endif()
  target_compile_definitions(roche_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS}
                                                    ${DEAL_II_USER_DEFINITIONS_RELEASE})
  separate_arguments(_roche_dealii_link UNIX_COMMAND "${DEAL_II_LINKER_FLAGS}")
  target_link_options(roche_dealii INTERFACE ${_roche_dealii_link})
  target_link_libraries(roche_dealii INTERFACE ${DEAL_II_TARGET_RELEASE})
endif()

# roche_use_dealii(<target>): compile and link <target> against deal.II (flags, PETSc, MPI).
function(roche_use_dealii target)
  target_link_libraries(${target} PUBLIC roche_dealii)
endfunction()

# roche_add_gtest(<name> SOURCES <files...> LIBS <targets...> [DEALII] [LABELS <labels...>])
# Builds one GoogleTest executable and registers each of its tests with CTest.
function(roche_add_gtest name)
  cmake_parse_arguments(ARG "DEALII" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ROCHE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ROCHE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(ARG_DEALII)
    roche_use_dealii(${name})
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 120
                       TEST_LIST ${name}_TESTS)
  # Labels are set after discovery: a list in gtest_discover_tests' PROPERTIES reaches CTest
  # split (CMake 3.25), so every test kept only "unit" and `ctest -L <module>` found none.
  set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${_labels_file}
       "foreach(_test IN LISTS ${name}_TESTS)\n"
       "  set_tests_properties(\"\${_test}\" PROPERTIES LABELS \"unit;${ARG_LABELS}\")\n"
       "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
endfunction()

# roche_add_mpi_gtest(<name> NP <n> SOURCES ... LIBS ...): a GoogleTest executable run under mpirun.
function(roche_add_mpi_gtest name)
  cmake_parse_arguments(ARG "" "NP" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest)
  target_compile_definitions(${name} PRIVATE ROCHE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ROCHE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  roche_use_dealii(${name})
  add_test(NAME ${name}.np${ARG_NP}
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG}
                   ${ARG_NP} $<TARGET_FILE:${name}>)
  set_tests_properties(${name}.np${ARG_NP} PROPERTIES LABELS "mpi;${ARG_LABELS}" PROCESSORS ${ARG_NP})
endfunction()

# roche_add_cli_test(<name> EXPECT_ERROR <regex> ARGS <roche arguments...>)
# Runs the roche binary; asserts a non-zero exit and a one-line error matching <regex>.
# roche_add_cli_test(<name> EXPECT_FILES <files...> ARGS ...): asserts success and that the
# files exist afterwards (paths relative to the test's output folder).
# AFTER <test>: run in the output folder of cli.<test>, after it (a CTest fixture).
function(roche_add_cli_test name)
  cmake_parse_arguments(ARG "" "EXPECT_ERROR;AFTER" "ARGS;EXPECT_FILES;EXPECT_OUTPUT" ${ARGN})
  set(_out ${PROJECT_BINARY_DIR}/tests/cli-output/${name})
  if(ARG_AFTER)
    set(_out ${PROJECT_BINARY_DIR}/tests/cli-output/${ARG_AFTER})
  endif()
  set(_cmd ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/cli/run_cli.py --roche $<TARGET_FILE:roche>
           --workdir ${_out})
  if(ARG_AFTER)
    list(APPEND _cmd --keep-workdir)
  endif()
  if(ARG_EXPECT_ERROR)
    list(APPEND _cmd --expect-error "${ARG_EXPECT_ERROR}")
  endif()
  foreach(_f ${ARG_EXPECT_FILES})
    list(APPEND _cmd --expect-file ${_f})
  endforeach()
  foreach(_o ${ARG_EXPECT_OUTPUT})
    list(APPEND _cmd --expect-output "${_o}")
  endforeach()
  add_test(NAME cli.${name} COMMAND ${_cmd} -- ${ARG_ARGS} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
  if(ARG_AFTER)
    set_tests_properties(cli.${ARG_AFTER} PROPERTIES FIXTURES_SETUP cli_${ARG_AFTER})
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED cli_${ARG_AFTER})
  endif()
endfunction()
