cmake_minimum_required(VERSION 3.16)
project(fcm_tet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(CGAL REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)  # not CGAL's FindOpenMesh module

# Geometry library: everything but the command line, so tests or bindings can link it.
add_library(fcm_mesher STATIC
  src/command_line.cpp
  src/medit_io.cpp
  src/psc.cpp
  src/psc_validation.cpp
  src/input_angles.cpp
  src/aabb_domain.cpp
  src/surface_grid.cpp
  src/protecting_balls.cpp
  src/restricted_delaunay.cpp
  src/initialization.cpp
  src/criteria.cpp
  src/background_sizes.cpp
  src/steiner_points.cpp
  src/independent_set.cpp
  src/refinement.cpp
  src/volume_extraction.cpp
  src/boundary_conformity.cpp
  src/flips.cpp
  src/quality.cpp
  src/second_order_check.cpp
  src/vertex_relocation.cpp
  src/nodt.cpp
  src/locking.cpp
  src/sliver_perturbation.cpp
  src/mesh_generation.cpp
)
target_include_directories(fcm_mesher PUBLIC include PRIVATE src)
target_compile_definitions(fcm_mesher PUBLIC FCM_VERSION="${PROJECT_VERSION}"
                           PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK _USE_MATH_DEFINES)
target_link_libraries(fcm_mesher PRIVATE CGAL::CGAL OpenMeshCore)
# CGAL is header-heavy: parse its headers once for all translation units.
target_precompile_headers(fcm_mesher PRIVATE src/geometry_types.h)

add_executable(fcm-tet src/main.cpp)
target_link_libraries(fcm-tet PRIVATE fcm_mesher)

enable_testing()
add_subdirectory(tests)
add_subdirectory(aniso)

# libFuzzer target for the reader + PSC validation (fuzz/README section); clang only, off by default.
option(FCM_BUILD_FUZZER "Build the libFuzzer target fuzz_medit_reader (clang)" OFF)
if(FCM_BUILD_FUZZER)
  add_subdirectory(fuzz)
endif()
