# fcm-aniso: the anisotropic star-set mesher (Boissonnat, Wormser, Yvinec 2011), built from the
# parent project (add_subdirectory(aniso)) or on its own (cmake -S native/aniso). It shares the
# MEDIT reader/writer and the PSC validation of fcm_mesher through the public headers only.
project(fcm_aniso VERSION 0.1.0 LANGUAGES CXX)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(NOT TARGET fcm_mesher)
  message(FATAL_ERROR "native/aniso is built from native/ (cmake -S native -B native/build)")
endif()

add_executable(fcm-aniso
  src/main.cpp
  src/metric.cpp
  src/metric_field.cpp
  src/domain.cpp
  src/star.cpp
  src/star_set.cpp
  src/initial_sampling.cpp
  src/pick_valid.cpp
  src/refinement.cpp
  src/merged_mesh.cpp
  src/cavity_fill.cpp
  src/cavity_front.cpp
  src/cell_overlap.cpp
  src/metric_smoothing.cpp
  src/metric_flips.cpp
  src/metric_collapse.cpp
)
target_compile_definitions(fcm-aniso PRIVATE FCM_ANISO_VERSION="${PROJECT_VERSION}"
                           CGAL_DISABLE_ROUNDING_MATH_CHECK)
target_link_libraries(fcm-aniso PRIVATE fcm_mesher CGAL::CGAL Eigen3::Eigen)

add_subdirectory(tests)
