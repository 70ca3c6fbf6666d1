# DEM cross-check tests: contact physics against closed forms, gravity tree against direct
# summation, rubble-pile construction and a small stripping run (whole folder: a few minutes).
roche_add_gtest(test_dem
  SOURCES test_contact.cc test_gravity.cc test_orbit_frame.cc test_rubble_pile.cc test_neighbours.cc
          test_determinism.cc test_pile_io.cc test_checkpoint.cc
  LIBS roche_dem
  LABELS dem)

# `roche dem --resume` end to end on a tiny pile: stopped at the orbit limit and resumed, killed
# after a checkpoint and resumed, both equal to an uninterrupted run (check_dem_resume.py); and
# --resume without a checkpoint fails with one line.
add_test(NAME cli.dem_resume
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_dem_resume.py
                 $<TARGET_FILE:roche> ${PROJECT_BINARY_DIR}/tests/dem-output/resume
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.dem_resume PROPERTIES LABELS "cli;dem" TIMEOUT 300)
roche_add_cli_test(dem_error_resume_without_checkpoint EXPECT_ERROR "--resume: no checkpoint"
                   ARGS dem --resume cases/phobos-dem/phobos-dem.prm)
