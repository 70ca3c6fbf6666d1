# Fuzz targets, one per reader (docs/developing.md#fuzzing). Each target file is linked either
# with Roche's seeded mutation driver (ROCHE_FUZZ_ENGINE=mutation, the default: any compiler,
# the normal build and CI's scripts/test) or with libFuzzer (ROCHE_FUZZ_ENGINE=libfuzzer: clang
# with -fsanitize=fuzzer, the ASan + UBSan build of scripts/test-sanitized). Either way CTest
# runs each target for ROCHE_FUZZ_SECONDS on the committed corpus (corpus/<target>, small text
# files) and the target's built-in seeds; what it generates goes to the build tree.
set(ROCHE_FUZZ_ENGINE "mutation" CACHE STRING "Fuzzing engine of the fuzz targets: mutation or libfuzzer")
set_property(CACHE ROCHE_FUZZ_ENGINE PROPERTY STRINGS mutation libfuzzer)
set(ROCHE_FUZZ_SECONDS 15 CACHE STRING "Time budget of each fuzz test [s]")
# libFuzzer stops after this many inputs (or at the time budget, whichever comes first): with
# -seed=1 the inputs are then the same on every machine, so a faster CI machine does not explore
# further than the runs that were checked here (a slower one runs a prefix of them).
set(ROCHE_FUZZ_RUNS 20000 CACHE STRING "Inputs per libFuzzer run")
# The mutation driver's cap, for the same reason (the shape readers reach it in ~10 s here).
set(ROCHE_FUZZ_MUTATION_RUNS 200000 CACHE STRING "Inputs per mutation-driver run")
# The sanitized build of scripts/test-sanitized compiles no FE solver (its cost): the checkpoint
# target then takes the stepper file's reader as a source and leaves the FE load-path files'
# check to the normal build.
option(ROCHE_FUZZ_WITHOUT_SOLVER "Fuzz the checkpoints without linking roche_solver" OFF)

add_library(roche_fuzz_oracle STATIC fuzz_oracle.cc shape_oracle.cc)
target_link_libraries(roche_fuzz_oracle PUBLIC roche_mesh)
if(ROCHE_FUZZ_ENGINE STREQUAL "libfuzzer")
  # An object library: libFuzzer refers to LLVMFuzzerInitialize weakly, which would not pull
  # it out of a static archive.
  add_library(roche_fuzz_engine OBJECT libfuzzer_seeds.cc)
  target_link_options(roche_fuzz_engine INTERFACE -fsanitize=fuzzer)
else()
  add_library(roche_fuzz_engine STATIC mutation_driver.cc)
endif()
target_link_libraries(roche_fuzz_engine PUBLIC roche_base)

set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# roche_add_fuzz_target(<name> [SOURCES <more sources...>] LIBS <libraries...>): fuzz_<name>
# from fuzz_<name>.cc, and the
# CTest test fuzz.<name> (label "fuzz").
function(roche_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cc ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE roche_fuzz_oracle ${ARG_LIBS} roche_fuzz_engine)
  roche_use_dealii(fuzz_${name})
  set(_seeds ${_corpus}/${name})
  set(_artifacts ${_work}/${name}/artifacts)
  if(ROCHE_FUZZ_ENGINE STREQUAL "libfuzzer")
    # The first folder is libFuzzer's working corpus (emptied first; built-in seeds go there);
    # the committed corpus is only read.
    set(_generated ${_work}/${name}/corpus)
    add_test(NAME fuzz.${name}
             COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" \"$2\" && exec \"$0\" -seed=1 -runs=${ROCHE_FUZZ_RUNS} -max_total_time=${ROCHE_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=3000 -max_len=65536 -print_final_stats=1 -artifact_prefix=\"$2/\" \"$1\" \"$3\""
                     $<TARGET_FILE:fuzz_${name}> ${_generated} ${_artifacts} ${_seeds})
  else()
    add_test(NAME fuzz.${name}
             COMMAND fuzz_${name} --seconds ${ROCHE_FUZZ_SECONDS} --runs ${ROCHE_FUZZ_MUTATION_RUNS}
                     --seed 1 --timeout 10
                     --artifacts ${_artifacts} ${_seeds})
  endif()
  # The seed pass alone is the regression test of every input that once failed.
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT 300)
endfunction()

roche_add_fuzz_target(obj)
roche_add_fuzz_target(gzip LIBS ZLIB::ZLIB)
roche_add_fuzz_target(stl)
roche_add_fuzz_target(ply)
roche_add_fuzz_target(vertex_facet)
roche_add_fuzz_target(prm LIBS roche_app_whole)
roche_add_fuzz_target(pile LIBS roche_dem)
if(ROCHE_FUZZ_WITHOUT_SOLVER)
  roche_add_fuzz_target(checkpoint SOURCES ${PROJECT_SOURCE_DIR}/solver/stepper_checkpoint.cc
                        LIBS roche_dem roche_mesh ZLIB::ZLIB)
  target_compile_definitions(fuzz_checkpoint PRIVATE ROCHE_FUZZ_WITHOUT_SOLVER=1)
else()
  roche_add_fuzz_target(checkpoint LIBS roche_solver roche_dem ZLIB::ZLIB MPI::MPI_CXX)
endif()

# Two inputs the fuzzers found that `roche` reported as internal errors (exit 3) instead of bad
# input (exit 2, "roche: error: ..."): a value holding '{' (deal.II then skips the pattern
# check and the section's get_double or std::stod threw) and a value that is not UTF-8 (the JSON of the
# parameters, read to locate the error, would not parse).
if(TARGET roche)
  roche_add_cli_test(fuzz_brace_value
                     EXPECT_ERROR "^roche: error: .*regression-brace-value\\.prm:2: Body/Density \\(kg m-3\\) = '186.C1' is not allowed"
                     ARGS analytic tests/fuzz/corpus/prm/regression-brace-value.prm)
  roche_add_cli_test(fuzz_non_utf8_value
                     EXPECT_ERROR "^roche: error: .*x0e2deimos\\.obj\\.gz: no such file"
                     ARGS analytic tests/fuzz/corpus/prm/regression-non-utf8-path.prm)
  set_tests_properties(cli.fuzz_brace_value cli.fuzz_non_utf8_value PROPERTIES LABELS "cli;fuzz")
endif()
