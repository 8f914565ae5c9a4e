# cfear::datasets — recorded radar inputs behind one RadarSource interface, and the datasets'
# ground-truth files. Used by `cfear replay`, the fake radar and the daemon's file input.
find_package(PNG REQUIRED)

add_library(cfear_datasets
  src/stamps.cpp
  src/parse_double.cpp
  src/png_image.cpp
  src/navtech_png.cpp
  src/numbered_files.cpp
  src/oxford_source.cpp
  src/boreas_source.cpp
  src/polar_png_source.cpp
  src/mulran_ray_source.cpp
  src/oxford_ground_truth.cpp
  src/boreas_mulran_ground_truth.cpp
)
add_library(cfear::datasets ALIAS cfear_datasets)
target_include_directories(cfear_datasets PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_datasets PUBLIC cfear::core Eigen3::Eigen PRIVATE PNG::PNG)
cfear_warnings(cfear_datasets)
