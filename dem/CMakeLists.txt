# roche_dem: soft-sphere DEM cross-check (docs/theory.md#dem). Independent of the FEM and its
# materials; uses mesh/ (the body's surface, for carving) only. Only dem_parameters.cc sees
# deal.II (the ParameterHandler of the `DEM` case section).
add_library(roche_dem STATIC
  particles.cc
  spatial_order.cc
  contact_model.cc
  broad_search.cc
  contact_list.cc
  gravity_direct.cc
  gravity_tree.cc
  gravity_group_walk.cc
  orbit_frame.cc
  integrator.cc
  step_profile.cc
  time_step.cc
  size_distribution.cc
  rubble_pile.cc
  pile_io.cc
  diagnostics.cc
  orbital_elements.cc
  orbit_protocol.cc
  checkpoint.cc
  dem_parameters.cc)
target_link_libraries(roche_dem PUBLIC roche_base roche_mesh roche_loads roche_analytic
                                       Eigen3::Eigen OpenMP::OpenMP_CXX)
# -fno-math-errno: sqrt never sets errno here (arguments are never negative), and without the
# errno branch the compiler inlines it and can vectorise the tree walk's sums (results are
# bit-for-bit the same: IEEE square roots are exact either way).
target_compile_options(roche_dem PRIVATE -Wall -Wextra -fno-math-errno)
roche_use_dealii(roche_dem)
