# Roche: tidal failure of irregular rubble-pile satellites (deal.II + PETSc + gmsh).
cmake_minimum_required(VERSION 3.16)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
deal_ii_initialize_cached_variables()

project(roche VERSION 0.1.0 LANGUAGES CXX C)

# Stop early, with one message, if deal.II lacks what the solver needs.
set(_roche_missing "")
foreach(_feature MPI PETSC HDF5 GMSH)
  if(NOT DEAL_II_WITH_${_feature})
    list(APPEND _roche_missing ${_feature})
  endif()
endforeach()
if(_roche_missing)
  message(FATAL_ERROR "Roche needs deal.II built with MPI, PETSc, HDF5 and gmsh; this deal.II "
                      "(${DEAL_II_PATH}) lacks: ${_roche_missing}. On Debian 12 run scripts/setup.")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# JSON for every file Roche writes or reads (Debian: nlohmann-json3-dev).
find_package(nlohmann_json 3.10 REQUIRED)
# Plots use Debian's python3 (python3-matplotlib, -numpy, -h5py), not whatever python3 is first
# on PATH.
find_program(ROCHE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ROCHE_PYTHON)
  set(ROCHE_PYTHON ${Python3_EXECUTABLE})
endif()

# gmsh C++ API (libgmsh-dev ships a header and a shared library, no CMake config).
find_path(GMSH_INCLUDE_DIR gmsh.h PATHS /usr/include)
find_library(GMSH_LIBRARY NAMES gmsh PATHS /usr/lib/x86_64-linux-gnu)
if(NOT GMSH_INCLUDE_DIR OR NOT GMSH_LIBRARY)
  message(FATAL_ERROR "Roche needs the gmsh C++ API (Debian package libgmsh-dev); run scripts/setup.")
endif()
add_library(roche_gmsh INTERFACE)
target_include_directories(roche_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(roche_gmsh INTERFACE ${GMSH_LIBRARY})

# HDF5 through deal.II (same flavour, parallel); the target below is for modules that write HDF5
# without deal.II.
find_package(HDF5 COMPONENTS C)

include(cmake/roche_helpers.cmake)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)

# Modules in dependency order (docs/developing.md#dependency-direction). Each holds one library target roche_<module>.
foreach(_module base analytic materials mesh loads solver dem)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
add_subdirectory(app)
add_subdirectory(tests)
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
