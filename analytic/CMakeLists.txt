# roche_analytic: closed-form Roche limits and Holsapple volume-averaged limits (paper Sect. 2).
add_library(roche_analytic STATIC
  shape_integrals.cc
  roche_limits.cc
  holsapple.cc
  admissible_field_bound.cc
  root_search.cc
  analytic_map.cc
  ellipsoid_potential.cc
  elastic_ellipsoid.cc
  elastic_first_yield.cc)
target_link_libraries(roche_analytic PUBLIC roche_base Boost::headers OpenMP::OpenMP_CXX
                      PRIVATE Eigen3::Eigen)
target_compile_options(roche_analytic PRIVATE -Wall -Wextra)
