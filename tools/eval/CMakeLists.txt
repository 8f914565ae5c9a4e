# cfear::eval — trajectory accuracy: pose file I/O (KITTI, TUM and the datasets' ground truth),
# time association, the KITTI odometry metric, RPE, ATE, and SVG plots. Used by `cfear eval`.
add_library(cfear_eval
  src/pose_io.cpp
  src/associate.cpp
  src/kitti_metric.cpp
  src/trajectory_errors.cpp
  src/evaluation.cpp
  src/report.cpp
  src/svg.cpp
  src/plot_axes.cpp
  src/plots.cpp
)
add_library(cfear::eval ALIAS cfear_eval)
target_include_directories(cfear_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_eval PUBLIC cfear::datasets Eigen3::Eigen)
cfear_warnings(cfear_eval)
