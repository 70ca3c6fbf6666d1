# The app's own logic without the CLI: the Distance-tolerance rule (app/accuracy_target.*). The
# app's sources are linked straight into the roche executable, so the test compiles the file it
# checks.
roche_add_gtest(test_app
  SOURCES test_accuracy_target.cc ${PROJECT_SOURCE_DIR}/app/accuracy_target.cc
  LIBS roche_base roche_mesh roche_solver
  DEALII
  LABELS app)
target_include_directories(test_app PRIVATE ${PROJECT_SOURCE_DIR})
