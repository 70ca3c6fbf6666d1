# DEM cross-check tests: contact physics against closed forms, gravity tree against direct
# summation, rubble-pile construction and a small stripping run (whole folder: a few minutes).
roche_add_gtest(test_dem
  SOURCES test_contact.cc test_gravity.cc test_orbit_frame.cc test_rubble_pile.cc test_neighbours.cc
          test_determinism.cc test_pile_io.cc
  LIBS roche_dem
  LABELS dem)
