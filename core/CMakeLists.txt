# cfear::core — the CFEAR estimator. Depends on Eigen only: no I/O, threads, clocks or logging.
add_library(cfear_core
  src/config.cpp
  src/filter.cpp
  src/input_check.cpp
  src/keyframes.cpp
  src/motion.cpp
  src/odometry.cpp
  src/registration.cpp
  src/result.cpp
  src/spatial_grid.cpp
  src/surface_points.cpp
)
add_library(cfear::core ALIAS cfear_core)
target_include_directories(cfear_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_core PUBLIC Eigen3::Eigen)
cfear_warnings(cfear_core)
