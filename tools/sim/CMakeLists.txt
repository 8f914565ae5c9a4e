# cfear::sim — the Navtech radar simulator behind `cfear sim`, the accuracy suite and the
# fake radar. Needs the scan conventions (core headers) and the RadarSource interface.
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_library(cfear_sim
  src/command.cpp
  src/ground_truth.cpp
  src/oxford_writer.cpp
  src/path.cpp
  src/render_scans.cpp
  src/renderer.cpp
  src/scan_stats.cpp
  src/sensor_model.cpp
  src/sequence.cpp
  src/trajectory.cpp
  src/world.cpp
  src/world_grid.cpp
  src/world_index.cpp
  src/world_road.cpp
  src/world_traffic.cpp
)
add_library(cfear::sim ALIAS cfear_sim)
target_include_directories(cfear_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/drivers/datasets/include>)
target_link_libraries(cfear_sim PUBLIC CLI11::CLI11 PRIVATE PNG::PNG Threads::Threads)
cfear_warnings(cfear_sim)

add_executable(cfear-sim src/main.cpp)
target_link_libraries(cfear-sim PRIVATE cfear_sim)
cfear_warnings(cfear-sim)
